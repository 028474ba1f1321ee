// Time integrators. Each is a type with the same four members, each over a
// range of particles (src/demix/integrate/gear6.hpp, verlet.hpp):
//
//   prepare(p)         once: gives the particles the state the scheme keeps
//   start(p, range)    once, after the forces of the initial state
//   predict(p, range)  every step, before the forces
//   correct(p, range)  every step, after the forces of the range are final
//
// The step visits the Integrator variant once and runs the chosen type's
// members in its own loops (the corrector inside the force pass).
#pragma once

#include <variant>

#include "demix/integrate/gear6.hpp"
#include "demix/integrate/range.hpp"
#include "demix/integrate/verlet.hpp"

namespace demix {

/// The integrator a scenario asks for.
enum class IntegratorKind { kGear6, kVerlet };

/// One of the integrators, with its time step.
using Integrator = std::variant<Gear6, Verlet>;

inline Integrator make_integrator(IntegratorKind kind, double dt) {
  switch (kind) {
    case IntegratorKind::kVerlet:
      return Verlet(dt);
    case IntegratorKind::kGear6:
      break;
  }
  return Gear6(dt);
}

}  // namespace demix
