// The ranks of a run under mpirun. Rank 0 runs the runner over a
// whole-system Simulation to which the Ranks are attached (RemoteRanks): each
// of its steps is a command that every rank follows on its own share; what
// the runner reads (particles, lists) is gathered on rank 0 in the serial
// order, so that outputs and checkpoints are those of a serial run. The
// other ranks serve() the commands until rank 0 is done.
#pragma once

#include "demix/engine/simulation.hpp"
#include "demix/parallel/share.hpp"

namespace demix::parallel {

class Ranks final : public RemoteRanks {
 public:
  /// On every rank (MPI_COMM_WORLD), with the run's walls and configuration.
  Ranks(WallSet walls, SimulationConfig config, Rebalance rebalance);
  /// Rank 0: the others stop serving.
  ~Ranks() override;
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  // Rank 0's side of each command.
  ForceStats step(const StepClock& clock) override;
  void gather(Particles& p, NeighborSearch& nb) override;
  void scatter(const Particles& p, const NeighborSearch& nb) override;

  /// The other ranks: follow rank 0's commands until it stops.
  void serve();

  const Share& share() const { return share_; }
  Share& share() { return share_; }

 private:
  enum class Code : std::int32_t { kStep = 1, kGather, kScatter, kQuit };
  struct Command {
    Code code = Code::kQuit;
    StepClock clock;
  };
  void broadcast(Command& c);
  /// A step of this rank's share, its compute time counted for the balance.
  void step_share();
  void follow();

  Share share_;
  Simulation local_;
  bool serving_ = true;
};

}  // namespace demix::parallel
