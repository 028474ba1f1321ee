// The contact laws a scenario can choose by name. Each is a small value type
// with the law's parameters and two calls, for particle-particle and for
// particle-wall contacts (laws whose parameters differ against a wall keep two
// parameter sets). The engine's pair loop is a template on the law: one loop,
// no virtual call per contact; the variant is visited once per step.
#pragma once

#include <variant>

#include "demix/contact/hertz_mindlin.hpp"
#include "demix/contact/hooke.hpp"
#include "demix/contact/paper_law.hpp"

namespace demix::contact {

struct PaperLaw {
  static constexpr const char* kName = "paper";
  PaperParams params;

  ContactForce pair(const ContactState& s, Vec3& spring) const {
    return paper_force(params, s, spring);
  }
  ContactForce wall(const ContactState& s, Vec3& spring) const {
    return paper_force(params, s, spring);
  }
};

/// Hertz-Mindlin: walls are rigid, so a wall contact has its own moduli.
struct HertzMindlinLaw {
  static constexpr const char* kName = "hertz_mindlin";
  HertzMindlinParams pair_params;  ///< two spheres of the material
  HertzMindlinParams wall_params;  ///< a sphere on a rigid wall

  ContactForce pair(const ContactState& s, Vec3& spring) const {
    return hertz_mindlin_force(pair_params, s, spring);
  }
  ContactForce wall(const ContactState& s, Vec3& spring) const {
    return hertz_mindlin_force(wall_params, s, spring);
  }
};

/// LAMMPS's gran/hooke/history; the same coefficients for walls, as
/// fix wall/gran takes them in the peers' input (../shared/peers/lammps).
struct HookeLaw {
  static constexpr const char* kName = "hooke";
  HookeParams params;

  ContactForce pair(const ContactState& s, Vec3& spring) const {
    return hooke_force(params, s, spring);
  }
  ContactForce wall(const ContactState& s, Vec3& spring) const {
    return hooke_force(params, s, spring);
  }
};

using ContactLaw = std::variant<PaperLaw, HertzMindlinLaw, HookeLaw>;

/// The name of the law held.
inline const char* law_name(const ContactLaw& law) {
  return std::visit([](const auto& l) { return l.kName; }, law);
}

}  // namespace demix::contact
