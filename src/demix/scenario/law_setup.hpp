// The part of the scenario set-up that depends on the contact law: each
// law's parameters from the scenario, the restitution, the time the step must
// resolve and the fastest damping rate (what derive() checks dt against).
#pragma once

#include <string>

#include "demix/scenario/scenario.hpp"

namespace demix {

/// Fills the law-specific fields of d (law, law_values, k_n ... gamma_t,
/// restitution, contact_time, time_scale and its step counts, damping_rate)
/// for sc.contact.model. Needs d.radius_min, radius_max and reference_radius.
/// Throws InputError when the law cannot be set up (e.g. hooke overdamped).
void derive_law(const Scenario& sc, Derived& d);

/// What a user can change to lower the damping rate of this scenario's law.
std::string damping_remedy(const Scenario& sc);

}  // namespace demix
