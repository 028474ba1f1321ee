// What a Simulation asks of a domain decomposition (parallel/ implements
// both): the hooks of one rank's share, and the link through which rank 0's
// whole-system Simulation steps the ranks.
#pragma once

#include <cstdint>
#include <vector>

#include "demix/engine/forces.hpp"
#include "demix/geometry/walls.hpp"
#include "demix/neighbor/neighbor_list.hpp"
#include "demix/particles/particles.hpp"

namespace demix {

/// One rank's share of the particles: the ones it owns, and copies (ghosts)
/// of the others' within reach of its subdomain. A Simulation over a share
/// steps all of them; only the owned ones' results are kept.
class RankDomain {
 public:
  virtual ~RankDomain() = default;
  /// The ghosts' predicted positions and velocities, from their owners;
  /// returns the largest `moved` over the ranks (the rebuild decision). If
  /// the lists are then rebuilt, the ghosts are made anew.
  virtual double refresh_ghosts(Particles& p, double moved) = 0;
  /// Migration, ghosts and the lists at a rebuild; `p` becomes the new share.
  virtual void rebuild(Particles& p, NeighborSearch& nb, const WallSet& walls) = 0;
  /// Whether the rank owns local particle i.
  virtual const std::vector<std::uint8_t>& owned() const = 0;
  /// The statistics over all ranks (on rank 0; the others keep their own).
  virtual ForceStats sum_over_ranks(const ForceStats& mine) = 0;
};

/// The clock of a step: the Simulation's before it.
struct StepClock {
  std::uint64_t steps = 0, steps_since_origin = 0;
  double time_origin = 0.0;
  bool frozen = false;
};

/// The ranks, seen from rank 0's whole-system Simulation (the runner's):
/// they step; their state is gathered when read and scattered when replaced.
class RemoteRanks {
 public:
  virtual ~RemoteRanks() = default;
  virtual ForceStats step(const StepClock& clock) = 0;
  /// The whole system, in the order a serial run holds it.
  virtual void gather(Particles& p, NeighborSearch& nb) = 0;
  virtual void scatter(const Particles& p, const NeighborSearch& nb) = 0;
};

}  // namespace demix
