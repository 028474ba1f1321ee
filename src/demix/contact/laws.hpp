// The registry of the contact laws a scenario can choose by name
// (contact.model). A law is one header and its .cpp (paper_law, hertz_mindlin,
// hooke) defining a type with
//   kName, kDoc           its name in scenario files and a one-line summary
//   Settings              its scenario keys, with their description (describe())
//   pair(), wall()        the force of a particle-particle and a particle-wall
//                         contact (laws whose parameters differ against a wall
//                         keep two parameter sets)
//   set_up(settings, context, derived)   the law for a scenario (law_setup.hpp)
//   kDampingName, normal_damping(), set_normal_damping()
//                         its normal damping, which the scenario calibrates for
//                         the run's integrator and dt (scenario/step_calibration.hpp)
// and one entry here, in ContactLaw. Everything else (the reader, the JSON
// echo, the key tables of docs/scenario.md, validate, the force pass) follows
// from this list. The engine's pair loop is a template on the law: one loop,
// no virtual call per contact; the variant is visited once per step.
#pragma once

#include <cstddef>
#include <string_view>
#include <utility>
#include <variant>

#include "demix/contact/hertz_mindlin.hpp"
#include "demix/contact/hooke.hpp"
#include "demix/contact/law_setup.hpp"
#include "demix/contact/paper_law.hpp"

namespace demix::contact {

/// Every law, in the order the documentation lists them; the first is the
/// default of contact.model.
using ContactLaw = std::variant<PaperLaw, HertzMindlinLaw, HookeLaw>;

namespace detail {
template <class V>
struct SettingsOf;
template <class... L>
struct SettingsOf<std::variant<L...>> {
  using type = std::variant<typename L::Settings...>;
};
}  // namespace detail

/// A scenario's choice of law with its keys: the Settings of the law of the
/// same index in ContactLaw.
using LawSettings = detail::SettingsOf<ContactLaw>::type;

/// Calls f.template operator()<Law, index>() for every law, in order.
template <class F>
void for_each_law(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::variant_alternative_t<I, ContactLaw>, I>(), ...);
  }
  (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
}

/// The name of the law of index i of ContactLaw.
inline const char* law_name(std::size_t index) {
  const char* name = "";
  for_each_law([&]<class Law, std::size_t I>() {
    if (I == index) name = Law::kName;
  });
  return name;
}
inline const char* law_name(const ContactLaw& law) {
  return law_name(law.index());
}
inline const char* law_name(const LawSettings& settings) {
  return law_name(settings.index());
}

/// The law for a scenario's settings; fills what it implies into `derived`.
/// Throws InputError when the law cannot be set up (e.g. hooke overdamped).
inline ContactLaw set_up_law(const LawSettings& settings, const LawContext& context,
                             LawDerived& derived) {
  ContactLaw law;
  for_each_law([&]<class Law, std::size_t I>() {
    if (I == settings.index()) law = Law::set_up(std::get<I>(settings), context, derived);
  });
  return law;
}

}  // namespace demix::contact
