// A settled bed for benchmarks: the peers' scenario (bench/paper_peers.toml)
// after its 2 s of settling (bench/data/settled_peers.csv), optionally tiled
// side by side in x and z to make a larger bed of the same depth.
#pragma once

#include <string>

#include "demix/engine/simulation.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix::bench {

/// The folder holding paper_peers.toml and data/ (set by CMake).
std::string bench_dir();

/// The peers' scenario with its box and bar widened to tiles_x x tiles_z
/// copies of the 0.2 m x 0.2 m floor (same height).
Scenario peers_scenario(int tiles_x = 1, int tiles_z = 1);

/// The settled 1600-sphere bed, tiled: copy (a, b) is mirrored in x when a is
/// odd and in z when b is odd, so that neighbouring copies meet at their wall
/// layers as in a mirror (no deep overlaps). Ids stay unique.
Particles settled_bed(int tiles_x = 1, int tiles_z = 1);

/// A simulation of the tiled bed with the scenario's law and time step; the
/// bar moves (production), the clock starts at t = 0.
Simulation settled_simulation(int tiles_x = 1, int tiles_z = 1);

}  // namespace demix::bench
