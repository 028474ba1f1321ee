// The engine's results do not depend on the number of OpenMP threads: the
// same state, bit for bit, after many steps (with list rebuilds, pair and
// wall contacts, and a bar that moves into the spheres) at 1, 2 and 3
// threads, and with the count changing between steps, for every contact law
// and both integrators, with the edge corrections of the integrator (as a run
// has them).
#include <gtest/gtest.h>
#include <omp.h>

#include <xmmintrin.h>

#include <cstring>

#include "demix/io/particle_csv.hpp"
#include "engine_fixture.hpp"

namespace demix {
namespace {

/// The clock starts 8 mm into the bar's travel (at 0.5 m/s), 2.5 mm from the
/// nearest spheres: the bar then pushes into them for most of the run
/// (400 steps of 2e-5 s, 4 mm of travel).
constexpr double kBarStart = 0.016;  // s
constexpr int kSteps = 400;

struct Final {
  std::string csv;  // what particles_final.csv would hold
  std::vector<Vec3> pair_springs, wall_springs;
  std::uint64_t rebuilds = 0;
  ForceStats stats;
  /// Contacts with the moving bar, summed over the steps.
  std::uint64_t body_contacts = 0;
};

std::uint64_t body_contacts(const Simulation& sim) {
  const Particles& p = sim.particles();
  std::uint64_t count = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for_each_wall_entry(p, i, sim.neighbors().walls, sim.walls(),
                        [&](std::uint32_t k, const WallHit&, double, bool accepted) {
                          const int el = int(sim.neighbors().walls.element[k]);
                          count += accepted && sim.walls().element(std::size_t(el)).body >= 0;
                        });
  return count;
}

/// The run with `threads_at(k)` threads for step k (the count may change
/// between any two steps, as the runner's thread tuner does).
template <class ThreadsAt>
Final run_with(const ThreadsAt& threads_at, const SimulationConfig& config) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads_at(-1));
  Simulation sim(test::busy_particles(), test::busy_walls(), config);
  sim.freeze_bodies(false);
  sim.reset_clock(kBarStart);
  Final f;
  for (int k = 0; k < kSteps; ++k) {
    omp_set_num_threads(threads_at(k));
    sim.step();
    f.body_contacts += body_contacts(sim);
  }
  omp_set_num_threads(saved);
  f.csv = particle_csv(sim.particles());
  f.pair_springs = sim.neighbors().pairs.spring;
  f.wall_springs = sim.neighbors().walls.spring;
  f.rebuilds = sim.neighbors().rebuilds();
  f.stats = sim.last_forces();
  return f;
}

Final run(int threads, const SimulationConfig& config) {
  return run_with([threads](int) { return threads; }, config);
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_identical_across_threads(IntegratorKind integrator, const contact::ContactLaw& law) {
  const SimulationConfig config = test::busy_config(integrator, law);
  const Final one = run(1, config);
  EXPECT_GT(one.rebuilds, 2u) << "the test should rebuild the lists several times";
  EXPECT_GT(one.stats.pair_contacts, 400u);
  EXPECT_GT(one.stats.wall_contacts, 30u);
  EXPECT_GT(one.body_contacts, 1000u) << "the bar should push into the spheres";
  EXPECT_LT(one.stats.max_relative_overlap, 0.1) << "a sane state, not a blow-up";
  // 2 and 3 threads throughout; 0: the count changing every 7 steps
  // (2, 3, 1, 2, ...), across rebuilds.
  for (int threads : {2, 3, 0}) {
    const Final other = threads ? run(threads, config)
                                : run_with([](int k) { return 1 + (k / 7 + 1) % 3; }, config);
    EXPECT_EQ(other.csv, one.csv) << threads << " threads";
    EXPECT_TRUE(same_bits(other.pair_springs, one.pair_springs)) << threads << " threads";
    EXPECT_TRUE(same_bits(other.wall_springs, one.wall_springs)) << threads << " threads";
    EXPECT_EQ(other.rebuilds, one.rebuilds);
    EXPECT_EQ(other.body_contacts, one.body_contacts);
    EXPECT_EQ(other.stats.pair_contacts, one.stats.pair_contacts);
    EXPECT_EQ(other.stats.wall_contacts, one.stats.wall_contacts);
    EXPECT_EQ(other.stats.max_relative_overlap, one.stats.max_relative_overlap);
  }
}

TEST(Determinism, Gear6PaperSameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(IntegratorKind::kGear6,
                                  test::paper_law(test::sampling_of(IntegratorKind::kGear6)));
}

TEST(Determinism, VerletPaperSameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(IntegratorKind::kVerlet,
                                  test::paper_law(test::sampling_of(IntegratorKind::kVerlet)));
}

TEST(Determinism, Gear6HookeSameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(IntegratorKind::kGear6,
                                  test::hooke_law(test::sampling_of(IntegratorKind::kGear6)));
}

TEST(Determinism, VerletHookeSameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(IntegratorKind::kVerlet,
                                  test::hooke_law(test::sampling_of(IntegratorKind::kVerlet)));
}

TEST(Determinism, Gear6HertzMindlinSameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(
      IntegratorKind::kGear6, test::hertz_mindlin_law(test::sampling_of(IntegratorKind::kGear6)));
}

TEST(Determinism, VerletHertzMindlinSameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(
      IntegratorKind::kVerlet, test::hertz_mindlin_law(test::sampling_of(IntegratorKind::kVerlet)));
}

#if defined(__x86_64__)
TEST(Determinism, StepLeavesTheFloatingPointModeAlone) {
  // The control bits (rounding, masks, flush-to-zero, denormals-are-zero),
  // not the sticky exception flags that any inexact operation raises.
  const unsigned control = ~0x3Fu;
  const unsigned before = _mm_getcsr() & control;
  Simulation sim(test::busy_particles(), test::busy_walls(), test::busy_config());
  for (int k = 0; k < 3; ++k)
    sim.step();
  EXPECT_EQ(_mm_getcsr() & control, before);
}
#endif

}  // namespace
}  // namespace demix
