// From a Scenario to the objects the engine runs: particles (random
// placement or a file), walls, the contact law and the time step.
#pragma once

#include "demix/engine/simulation.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

/// The box's wall planes for the faces the scenario makes walls.
std::vector<Plane> box_planes(const Scenario& sc);

/// Creates the particles: from the file, or `count` radii drawn uniformly
/// (seeded) and placed at random without overlap inside the box's x-z
/// extent (or wholly inside particles.region), never inside a body (the
/// bounding box of its rectangles, across a mesh, inside a closed solid mesh,
/// outside a closed container mesh), above the box if it cannot hold the
/// loose particles (no region). Particles from a file are
/// checked: centres inside the walled faces, no overlap with a wall or another
/// particle above 5 % of the (smaller) radius. Throws InputError.
Particles make_particles(const Scenario& sc);

/// Contact law, damping, contact time and time step for these particles, in
/// named steps: the size range, the law's set-up (with the edge corrections
/// of the run's integrator), the time step (a given one checked against the
/// damping and the time scale unless forced), the step counts, the normal
/// damping calibrated for the integrator and dt (step_calibration.hpp), the
/// memory estimate. Throws InputError.
Derived derive(const Scenario& sc, const Particles& p);

/// What `demix validate` and `demix run` both do before the first step: the
/// particles, what they and the scenario resolve to, and the checks of what
/// the run will need (the paper's measures among them), so that validate
/// refuses whatever run would refuse at its start. Throws InputError.
struct Prepared {
  Particles particles;
  Derived derived;
};
Prepared prepare(const Scenario& sc);

/// The contact law the scenario names, with its derived parameters.
contact::ContactLaw make_law(const Scenario& sc, const Derived& d);

SimulationConfig make_config(const Scenario& sc, const Derived& d);

WallSet make_walls(const Scenario& sc);

}  // namespace demix
