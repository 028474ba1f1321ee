#include "demix/parallel/ranks.hpp"

#include <cstdio>
#include <exception>

namespace demix::parallel {

Ranks::Ranks(WallSet walls, SimulationConfig config, Rebalance rebalance)
    : share_(MPI_COMM_WORLD, config.skin, config.integrator == IntegratorKind::kGear6, rebalance),
      local_(std::move(walls), std::move(config), share_) {}

Ranks::~Ranks() {
  if (share_.rank() != 0 || !serving_) return;
  Command quit;
  broadcast(quit);
}

void Ranks::broadcast(Command& c) {
  MPI_Bcast(&c, int(sizeof c), MPI_BYTE, 0, MPI_COMM_WORLD);
}

ForceStats Ranks::step(const StepClock& clock) {
  Command c{Code::kStep, clock};
  broadcast(c);
  local_.set_clock(clock);
  step_share();
  return local_.last_forces();
}

void Ranks::step_share() {
  share_.begin_step();
  local_.step();
  share_.end_step();
}

void Ranks::gather(Particles& p, NeighborSearch& nb) {
  Command c{Code::kGather, {}};
  broadcast(c);
  share_.gather(local_.particles(), local_.neighbors(), &p, &nb);
}

void Ranks::scatter(const Particles& p, const NeighborSearch& nb) {
  Command c{Code::kScatter, {}};
  broadcast(c);
  share_.scatter(&p, &nb, local_.particles(), local_.neighbors());
}

void Ranks::serve() {
  try {
    follow();
  } catch (const std::exception& e) {
    // Rank 0 would wait for this rank forever: the whole run stops.
    std::fprintf(stderr, "error on rank %d: %s\n", share_.rank(), e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

void Ranks::follow() {
  for (;;) {
    Command c;
    broadcast(c);
    switch (c.code) {
      case Code::kStep:
        local_.set_clock(c.clock);
        step_share();
        break;
      case Code::kGather:
        share_.gather(local_.particles(), local_.neighbors(), nullptr, nullptr);
        break;
      case Code::kScatter:
        share_.scatter(nullptr, nullptr, local_.particles(), local_.neighbors());
        break;
      case Code::kQuit:
        serving_ = false;
        return;
    }
  }
}

}  // namespace demix::parallel
