#include "demix/parallel/ranks.hpp"

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

namespace demix::parallel {

Ranks::Ranks(WallSet walls, SimulationConfig config, Rebalance rebalance)
    : share_(MPI_COMM_WORLD, config.skin, config.integrator == IntegratorKind::kGear6, rebalance),
      local_(std::move(walls), std::move(config), share_) {}

Ranks::~Ranks() {
  if (share_.rank() != 0 || !serving_) return;
  // Rank 0 left in the middle of steps it promised (an error in the
  // runner): the others take them, so rank 0 takes them too, then all stop.
  try {
    for (; ahead_ > 0; --ahead_)
      step_share();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error on rank 0: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  Command quit;
  broadcast(quit);
}

void Ranks::broadcast(Command& c) {
  MPI_Bcast(&c, int(sizeof c), MPI_BYTE, 0, MPI_COMM_WORLD);
}

ForceStats Ranks::step(const StepClock& clock, std::uint64_t ahead) {
  if (ahead_ > 0) {
    // One of the steps the others take on their own, from their clock.
    if (!(clock == next_clock_) || ahead != 0)
      throw std::logic_error("internal error: the steps promised to the ranks were changed");
    --ahead_;
  } else {
    Command c{Code::kStep, clock, ahead};
    broadcast(c);
    ahead_ = ahead;
  }
  next_clock_ = clock.after();
  local_.set_clock(clock);
  step_share();
  return local_.last_forces();
}

void Ranks::step_share() {
  share_.begin_step();
  local_.step();
  share_.end_step();
}

void Ranks::require_no_steps_ahead(const char* what) const {
  if (ahead_ > 0)
    throw std::logic_error(std::string("internal error: a ") + what +
                           " while the ranks take steps on their own");
}

void Ranks::gather(Particles& p, NeighborSearch& nb) {
  require_no_steps_ahead("gather");
  Command c{Code::kGather, {}};
  broadcast(c);
  share_.gather(local_.particles(), local_.neighbors(), &p, &nb);
}

void Ranks::scatter(const Particles& p, const NeighborSearch& nb) {
  require_no_steps_ahead("scatter");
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
        for (std::uint64_t k = 0; k <= c.ahead; ++k)
          step_share();  // the clock advances with each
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
