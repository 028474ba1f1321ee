// The engine's results do not depend on the number of OpenMP threads: the
// same state, bit for bit, after many steps (with list rebuilds, moving bar,
// wall and pair contacts) at 1, 2 and 3 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <xmmintrin.h>

#include <cstring>

#include "demix/io/particle_csv.hpp"
#include "engine_fixture.hpp"

namespace demix {
namespace {

struct Final {
  std::string csv;  // what particles_final.csv would hold
  std::vector<Vec3> pair_springs, wall_springs;
  std::uint64_t rebuilds = 0;
  ForceStats stats;
};

Final run(int threads, IntegratorKind integrator, int steps) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Simulation sim(test::busy_particles(), test::busy_walls(), test::busy_config(integrator));
  sim.freeze_bodies(false);
  for (int k = 0; k < steps; ++k)
    sim.step();
  omp_set_num_threads(saved);
  Final f;
  f.csv = particle_csv(sim.particles());
  f.pair_springs = sim.neighbors().pairs.spring;
  f.wall_springs = sim.neighbors().walls.spring;
  f.rebuilds = sim.neighbors().rebuilds();
  f.stats = sim.last_forces();
  return f;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_identical_across_threads(IntegratorKind integrator) {
  const Final one = run(1, integrator, 400);
  EXPECT_GT(one.rebuilds, 2u) << "the test should rebuild the lists several times";
  EXPECT_GT(one.stats.pair_contacts, 500u);
  EXPECT_GT(one.stats.wall_contacts, 30u);
  for (int threads : {2, 3}) {
    const Final other = run(threads, integrator, 400);
    EXPECT_EQ(other.csv, one.csv) << threads << " threads";
    EXPECT_TRUE(same_bits(other.pair_springs, one.pair_springs)) << threads << " threads";
    EXPECT_TRUE(same_bits(other.wall_springs, one.wall_springs)) << threads << " threads";
    EXPECT_EQ(other.rebuilds, one.rebuilds);
    EXPECT_EQ(other.stats.pair_contacts, one.stats.pair_contacts);
    EXPECT_EQ(other.stats.max_relative_overlap, one.stats.max_relative_overlap);
  }
}

TEST(Determinism, Gear6SameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(IntegratorKind::kGear6);
}

TEST(Determinism, VerletSameBitsForOneTwoThreeThreads) {
  expect_identical_across_threads(IntegratorKind::kVerlet);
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
