#include "demix/engine/simulation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "demix/core/team.hpp"
#include "demix/engine/detail/force_kernels.hpp"
#include "demix/engine/flush_denormals.hpp"

namespace demix {

Simulation::Simulation(Particles particles, WallSet walls, SimulationConfig config)
    : particles_(std::move(particles)),
      walls_(std::move(walls)),
      config_(std::move(config)),
      integrator_(make_integrator(config_.integrator, config_.dt)),
      neighbors_(config_.skin) {
  workspace_.large_bed_particles = config_.large_bed_particles;
  std::visit([this](const auto& integrator) { start_with(integrator); }, integrator_);
}

Simulation::Simulation(WallSet walls, SimulationConfig config, RankDomain& domain)
    : walls_(std::move(walls)),
      config_(std::move(config)),
      integrator_(make_integrator(config_.integrator, config_.dt)),
      neighbors_(config_.skin),
      domain_(&domain) {
  workspace_.large_bed_particles = config_.large_bed_particles;
}

void Simulation::attach(RemoteRanks* ranks) {
  ranks_ = ranks;
  dirty_ = ranks != nullptr;
  // The ranks run the force passes from now on: this whole system's buffers
  // (a reaction slot per pair entry, the particle records) go.
  if (ranks) workspace_.release();
}

void Simulation::set_clock(const StepClock& c) {
  steps_ = c.steps;
  steps_since_origin_ = c.steps_since_origin;
  time_origin_ = c.time_origin;
  frozen_ = c.frozen;
  place_bodies();
}

void Simulation::sync() const {
  if (!ranks_ || !stale_) return;
  stale_ = false;
  auto& self = const_cast<Simulation&>(*this);
  ranks_->gather(self.particles_, self.neighbors_);
}

template <class I>
void Simulation::start_with(const I& integrator) {
  integrator.prepare(particles_);
  place_bodies();
  rebuild_if_needed(neighbors_.max_displacement(particles_));
  forces_and_correct(NoCorrection{});
  integrator.start(particles_, ParticleRange{0, particles_.size()});
}

Simulation::Advanced Simulation::advance(std::uint64_t steps, double overlap_limit) {
  Advanced done;
  do {
    // The last step of the call leaves the state corrected for its reader;
    // the ranks and a rank's share step one step at a time.
    Lookahead next{overlap_limit};
    const bool ahead = done.steps + 1 < steps && !ranks_ && !domain_ && particles_.size() > 0;
    if (ranks_)
      step_ranks();
    else
      std::visit([&](const auto& integrator) { step_with(integrator, ahead ? &next : nullptr); },
                 integrator_);
    ++done.steps;
    done.max_relative_overlap = std::max(done.max_relative_overlap, stats_.max_relative_overlap);
  } while (done.steps < steps && !(stats_.max_relative_overlap > overlap_limit));
  // A step predicts the next only if its overlaps pass the limit and it is
  // not the call's last: the state is corrected here.
  assert(!predicted_moved_);
  return done;
}

void Simulation::step_ranks() {
  if (std::exchange(dirty_, false)) ranks_->scatter(particles(), neighbors());
  stats_ = ranks_->step(clock());
  stale_ = true;
  ++steps_;
  ++steps_since_origin_;
  place_bodies();
}

template <class I>
void Simulation::step_with(const I& integrator, Lookahead* next) {
  // The step before predicted this one if it could (advance()).
  const double moved =
      predicted_moved_ ? *std::exchange(predicted_moved_, std::nullopt) : predict(integrator);
  ++steps_;
  ++steps_since_origin_;
  place_bodies();
  rebuild_if_needed(domain_ ? domain_->refresh_ghosts(particles_, moved) : moved);
  forces_and_correct(integrator, next);
  if (next && next->predicted) predicted_moved_ = next->moved;
}

template <class I>
double Simulation::predict(const I& integrator) {
  // The force pass's blocks, so that each thread finds its particles in its
  // own cache in every loop of the step.
  constexpr std::size_t kChunk = kParticlesPerBlock;
  const std::size_t n = particles_.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  // The displacement since the last list build is measured in the same
  // pass, while the positions are in cache.
  double max_d2 = n || (domain_ && neighbors_.built()) ? 0.0 : INFINITY;
  // So are the force pass's particle records, which saves that pass a loop
  // and its barrier. Not in a rank's share: its ghosts change after this.
  // A list rebuild before the forces frees the records (rebuild_if_needed),
  // and the force pass then fills them itself.
  const ParticleRecords records =
      domain_ ? ParticleRecords{} : force_records(config_.law, workspace_, n);
  // One synchronisation: the loop's own barrier is left out (nowait), the
  // region's end waits for every thread and combines the reduction.
  const auto pass = [&](double& d2) {
    const FlushDenormals ftz;
#pragma omp for schedule(static) nowait
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t b = c * kChunk, e = std::min(n, b + kChunk);
      integrator.predict(particles_, ParticleRange{b, e});
      d2 = std::max(d2, neighbors_.max_displacement2(particles_, b, e,
                                                     domain_ ? domain_->owned().data() : nullptr));
      if (records.place)
        detail::fill_records(particles_, records, std::uint32_t(b), std::uint32_t(e));
    }
  };
  if (alone()) {
    pass(max_d2);
  } else {
#pragma omp parallel reduction(max : max_d2)
    pass(max_d2);
  }
  workspace_.records_current = records.place != nullptr;
  return std::sqrt(max_d2);
}

void Simulation::reset_clock(double t) {
  time_origin_ = t;
  steps_since_origin_ = 0;
  place_bodies();
}

void Simulation::freeze_bodies(bool frozen) {
  frozen_ = frozen;
  place_bodies();
}

void Simulation::restore_clock(std::uint64_t steps, double time_origin,
                               std::uint64_t steps_since_origin) {
  steps_ = steps;
  time_origin_ = time_origin;
  steps_since_origin_ = steps_since_origin;
  place_bodies();
}

void Simulation::place_bodies() {
  walls_.set_time(time(), frozen_);
}

void Simulation::rebuild_if_needed(double moved) {
  if (!neighbors_.needs_rebuild(moved, walls_)) return;
  // The force pass's buffers are rebuilt after the lists: freed first, so
  // that the peaks of memory of the two do not add.
  workspace_.release();
  if (domain_)
    domain_->rebuild(particles_, neighbors_, walls_);
  else
    neighbors_.rebuild(particles_, walls_);
}

template <class C>
void Simulation::forces_and_correct(const C& corrector, Lookahead* next) {
  workspace_.counted_rows = domain_ ? domain_->owned().data() : nullptr;
  stats_ = compute_forces(config_.law, particles_, neighbors_, walls_, config_.gravity, config_.dt,
                          workspace_, corrector, next);
  if (domain_) stats_ = domain_->sum_over_ranks(stats_);
}

Simulation::Memory Simulation::memory() {
  return {particles_.memory_bytes(), neighbors_.memory_bytes(), workspace_.memory_bytes()};
}

double Simulation::mean_relative_overlap() const {
  sync();
  const Particles& p = particles_;
  const PairList& pl = neighbors_.pairs;
  const WallList& wl = neighbors_.walls;
  double sum = 0.0;
  std::uint64_t count = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
      const std::uint32_t j = pl.partner[e];
      const double h = p.radius[i] + p.radius[j] - norm(p.x[i] - p.x[j]);
      if (h > 0.0) sum += h / std::min(p.radius[i], p.radius[j]), ++count;
    }
    for_each_wall_entry(p, i, wl, walls_,
                        [&](std::uint32_t, const WallHit&, double h, bool accepted) {
                          if (accepted) sum += h / p.radius[i], ++count;
                        });
  }
  return count ? sum / double(count) : 0.0;
}

}  // namespace demix
