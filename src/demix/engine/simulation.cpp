#include "demix/engine/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "demix/engine/flush_denormals.hpp"

namespace demix {

Simulation::Simulation(Particles particles, WallSet walls, SimulationConfig config)
    : particles_(std::move(particles)),
      walls_(std::move(walls)),
      config_(std::move(config)),
      neighbors_(config_.skin) {
  const bool gear = config_.integrator == IntegratorKind::kGear6;
  particles_.set_gear_storage(gear);
  place_bodies();
  rebuild_if_needed();
  evaluate_forces();
  if (gear) {
    const std::size_t n = particles_.size();
    for (std::size_t i = 0; i < n; ++i)
      gear6::start(particles_, i, config_.dt);
  }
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

void Simulation::rebuild_if_needed() {
  if (neighbors_.needs_rebuild(particles_, walls_)) neighbors_.rebuild(particles_, walls_);
}

void Simulation::evaluate_forces(ForcesDone done) {
  stats_ = compute_forces(config_.law, particles_, neighbors_, walls_, config_.gravity, config_.dt,
                          workspace_, done);
}

namespace {

/// Particles per chunk of the predictor loop: the force pass's blocks.
constexpr std::size_t kChunk = kParticlesPerBlock;

/// The corrector, run by the force pass on each block as its forces are done.
struct Corrector {
  Particles* p;
  double dt, inv_dt;
  static void gear6(void* self, std::size_t b, std::size_t e) {
    const auto& c = *static_cast<Corrector*>(self);
    gear6::correct_range(*c.p, b, e, c.dt, c.inv_dt);
  }
  static void verlet(void* self, std::size_t b, std::size_t e) {
    const auto& c = *static_cast<Corrector*>(self);
    for (std::size_t i = b; i < e; ++i)
      verlet::second_half(*c.p, i, c.dt);
  }
};

}  // namespace

void Simulation::step() {
  const std::size_t n = particles_.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  const double dt = config_.dt, inv_dt = 1.0 / dt;
  const bool gear = config_.integrator == IntegratorKind::kGear6;

  // Predict, and measure how far the particles moved since the last list
  // build in the same pass (while the positions are in cache).
  double max_d2 = n ? 0.0 : INFINITY;
#pragma omp parallel reduction(max : max_d2)
  {
    const FlushDenormals ftz;
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t b = c * kChunk, e = std::min(n, b + kChunk);
      if (gear) {
        gear6::predict_range(particles_, b, e, dt, inv_dt);
      } else {
        for (std::size_t i = b; i < e; ++i)
          verlet::first_half(particles_, i, dt);
      }
      max_d2 = std::max(max_d2, neighbors_.max_displacement2(particles_, b, e));
    }
  }
  ++steps_;
  ++steps_since_origin_;
  place_bodies();
  if (neighbors_.needs_rebuild(std::sqrt(max_d2), walls_)) {
    // The force pass's buffers are rebuilt after the lists: freed first, so
    // that the peaks of memory of the two do not add.
    workspace_.release();
    neighbors_.rebuild(particles_, walls_);
  }
  // Forces at the predicted state, each block corrected as soon as its
  // forces are final.
  Corrector corrector{&particles_, dt, inv_dt};
  evaluate_forces({gear ? &Corrector::gear6 : &Corrector::verlet, &corrector});
}

Simulation::Memory Simulation::memory() {
  return {particles_.memory_bytes(), neighbors_.memory_bytes(), workspace_.memory_bytes()};
}

double Simulation::mean_relative_overlap() const {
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
