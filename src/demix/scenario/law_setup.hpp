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

/// Calibrates the law's normal damping (gamma_n of paper and hooke, zeta_n of
/// hertz_mindlin) for the run's integrator and d.dt: the reference collision
/// (two spheres of the reference radius, head-on), integrated as the run
/// integrates it at 16 positions of the first touch in a step, rebounds on
/// average with d.restitution, the continuous law's e. Adds the value run
/// to d.law_values ("gamma_n_run", "zeta_n_run"); d.gamma_n, damping_rate
/// and restitution stay the continuous law's. Nothing for an undamped law or
/// above 2000 steps per collision. Needs d.dt (derive() calls it last).
void calibrate_law_for_step(const Scenario& sc, Derived& d);

/// What a user can change to lower the damping rate of this scenario's law.
std::string damping_remedy(const Scenario& sc);

}  // namespace demix
