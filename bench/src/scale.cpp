// demix_bench_scale: time per particle-step and peak memory of the engine on
// the settled bed of the peers' scenario, tiled to a larger floor.
//
//   demix_bench_scale TILES_X TILES_Z STEPS [THREADS] [WARMUP] [RUN]
//
// RUN: the steps per Simulation::advance() call (default 16, the run loop's
// longest run; 1 steps one step at a time).
//
// Prints one JSON object: particles, steps, seconds, ns per particle-step,
// particle-steps/s, peak resident memory (getrusage) and that per particle.
// The state is built directly (no CSV output, no analysis): it measures the
// engine. TILES 1 1 is the paper's 1600 spheres; 5 2 gives 16 000, 10 10
// gives 160 000.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>

#include "bed.hpp"

namespace {
/// Resident memory now, bytes.
double resident_bytes() {
  std::ifstream f("/proc/self/statm");
  double pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * double(sysconf(_SC_PAGESIZE));
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    fmt::print(stderr, "usage: {} TILES_X TILES_Z STEPS [THREADS] [WARMUP] [RUN]\n", argv[0]);
    return 2;
  }
  const int tx = std::atoi(argv[1]), tz = std::atoi(argv[2]);
  const long steps = std::atol(argv[3]);
  if (argc > 4) omp_set_num_threads(std::atoi(argv[4]));
  const long warmup = argc > 5 ? std::atol(argv[5]) : 100;
  const long run = argc > 6 ? std::max(1L, std::atol(argv[6])) : 16;
  demix::Simulation sim = demix::bench::settled_simulation(tx, tz);
  const double rss_setup = resident_bytes();
  const demix::Simulation::Memory held0 = sim.memory();
  const auto advance = [&](long count) {
    for (long k = 0; k < count; k += run)
      sim.advance(std::uint64_t(std::min(run, count - k)));
  };
  advance(warmup);
  const std::uint64_t rebuilds0 = sim.neighbors().rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  advance(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const demix::Simulation::Memory held = sim.memory();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double n = double(sim.particles().size());
  const double rss = double(ru.ru_maxrss) * 1024.0;
  fmt::print(
      "{{\"particles\": {}, \"threads\": {}, \"steps\": {}, \"run\": {}, \"seconds\": {:.4f}, "
      "\"ns_per_particle_step\": {:.2f}, \"particle_steps_per_second\": {:.4g}, "
      "\"rebuilds\": {}, \"contacts\": {}, \"rss_after_setup\": {:.0f}, "
      "\"max_rss_bytes\": {:.0f}, \"rss_end\": {:.0f}, \"bytes_per_particle\": {:.1f}, "
      "\"held_per_particle\": {{\"particles\": {:.1f}, \"lists\": {:.1f}, \"force_pass\": {:.1f}, "
      "\"after_setup\": {:.1f}}}}}\n",
      sim.particles().size(), omp_get_max_threads(), steps, run, s, 1e9 * s / (n * double(steps)),
      n * double(steps) / s, sim.neighbors().rebuilds() - rebuilds0, sim.last_forces().contacts(),
      rss_setup, rss, resident_bytes(), rss / n, double(held.particles) / n, double(held.lists) / n,
      double(held.force_pass) / n, double(held0.total()) / n);
}
