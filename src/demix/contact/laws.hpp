// The contact laws a scenario can choose by name. Each is a small value type
// with the law's parameters and two calls, for particle-particle and for
// particle-wall contacts (laws whose parameters differ against a wall keep two
// parameter sets). The engine's pair loop is a template on the law: one loop,
// no virtual call per contact; the variant is visited once per step.
#pragma once

#include <variant>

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

using ContactLaw = std::variant<PaperLaw>;

}  // namespace demix::contact
