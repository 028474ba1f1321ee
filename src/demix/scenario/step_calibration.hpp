// The reference collision as the run integrates it: two equal spheres
// head-on, with the run's contact law, integrator and time step, the first
// touch at several positions within a step. Used to calibrate a law's
// normal damping for the integrator and dt the run uses
// (calibrate_for_step), so that the mean rebound is the continuous law's.
// Generic over the laws: each names its normal damping (kDampingName,
// normal_damping(), set_normal_damping()) and describes its reference
// collision in its set-up (LawDerived::reference_collision).
#pragma once

#include "demix/contact/laws.hpp"
#include "demix/integrate/integrators.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

using contact::ReferenceCollision;

/// Rebound e of the collision under `law`, integrated with `integrator` at
/// time step dt (s), averaged over `phases` positions of the first touch in
/// a step ((k + 0.5)/phases, k = 0 .. phases-1). The velocities are taken
/// once the contact has been over for 10 steps (Gear-6's corrector still
/// moves them for a few steps after the last contact force). The force is the
/// law's pair() of the state the engine's pair kernel forms
/// (engine/forces.cpp); no spin, no friction arises. NaN if a collision does
/// not end within 100000 steps. c.contact_time is not used.
double simulated_restitution(const contact::ContactLaw& law, IntegratorKind integrator, double dt,
                             const ReferenceCollision& c, int phases);

/// Calibrates d.law's normal damping (gamma_n of paper and hooke, zeta_n of
/// hertz_mindlin) for the run's integrator and d.dt: the reference collision
/// (d.reference_collision), integrated as the run integrates it at 16
/// positions of the first touch in a step, rebounds on average with
/// d.restitution, the continuous law's e. Adds the value run to
/// d.law_values (the law's damping name + "_run": "gamma_n_run",
/// "zeta_n_run"); the law's own values, damping_rate and restitution stay
/// the continuous law's. Nothing for an undamped law or above 2000 steps per
/// collision. Needs d.dt (derive() calls it once dt is chosen).
void calibrate_for_step(const Scenario& sc, Derived& d);

}  // namespace demix
