// The reference collision as the run integrates it: two equal spheres
// head-on, with the run's contact law, integrator and time step, the first
// touch at several positions within a step. Used to calibrate a law's
// normal damping for the integrator and dt the run uses (law_setup.cpp:
// calibrate_law_for_step), so that the mean rebound is the continuous law's.
#pragma once

#include "demix/contact/laws.hpp"
#include "demix/integrate/integrators.hpp"

namespace demix {

/// A head-on collision of two spheres of one size.
struct ReferenceCollision {
  double radius = 0;   ///< m
  double density = 0;  ///< kg/m^3
  double speed = 0;    ///< closing speed, m/s
};

/// Rebound e of the collision under `law`, integrated with `integrator` at
/// time step dt (s), averaged over `phases` positions of the first touch in
/// a step ((k + 0.5)/phases, k = 0 .. phases-1). The velocities are taken
/// once the contact has been over for 10 steps (Gear-6's corrector still
/// moves them for a few steps after the last contact force). The force is the
/// law's pair() of the state the engine's pair kernel forms (forces.cpp); no
/// spin, no friction arises. NaN if a collision does not end within 100000
/// steps.
double simulated_restitution(const contact::ContactLaw& law, IntegratorKind integrator, double dt,
                             const ReferenceCollision& c, int phases);

}  // namespace demix
