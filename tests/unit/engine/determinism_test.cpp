// The engine's results do not depend on the number of OpenMP threads: the
// same state, bit for bit, after many steps (with list rebuilds, pair and
// wall contacts, and a bar that moves into the spheres) at 1, 2 and 3
// threads, and with the count changing between steps, for every contact law
// and both integrators, with the edge corrections of the integrator (as a run
// has them); and in runs of steps (Simulation::advance) as in single steps.
#include <gtest/gtest.h>
#include <omp.h>

#include <xmmintrin.h>

#include <algorithm>
#include <cstring>
#include <vector>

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

/// What a run ends with, into f.
void end_of(const Simulation& sim, Final& f) {
  f.csv = particle_csv(sim.particles());
  f.pair_springs = sim.neighbors().pairs.spring;
  f.wall_springs = sim.neighbors().walls.spring;
  f.rebuilds = sim.neighbors().rebuilds();
  f.stats = sim.last_forces();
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
  end_of(sim, f);
  return f;
}

Final run(int threads, const SimulationConfig& config) {
  return run_with([threads](int) { return threads; }, config);
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

/// Every thread count's run (2 and 3 threads throughout; 0: the count
/// changing every 7 steps, 2, 3, 1, 2, ..., across rebuilds) gives `one`.
void expect_threads_give(const Final& one, const SimulationConfig& config) {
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

void expect_identical_across_threads(IntegratorKind integrator, const contact::ContactLaw& law) {
  const SimulationConfig config = test::busy_config(integrator, law);
  const Final one = run(1, config);
  EXPECT_GT(one.rebuilds, 2u) << "the test should rebuild the lists several times";
  EXPECT_GT(one.stats.pair_contacts, 400u);
  EXPECT_GT(one.stats.wall_contacts, 30u);
  EXPECT_GT(one.body_contacts, 1000u) << "the bar should push into the spheres";
  EXPECT_LT(one.stats.max_relative_overlap, 0.1) << "a sane state, not a blow-up";
  expect_threads_give(one, config);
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

TEST(Determinism, LargeBedPathsGiveTheSmallBedsBits) {
  // A large bed's force pass (the partners' records prefetched, blocks
  // gathered in the rows' loop), here from the first particle on, on 1, 2
  // and 3 threads: the bits of the small bed's pass on one thread.
  SimulationConfig config = test::busy_config(
      IntegratorKind::kGear6, test::paper_law(test::sampling_of(IntegratorKind::kGear6)));
  const Final small = run(1, config);
  ASSERT_GT(small.rebuilds, 2u);
  config.large_bed_particles = 0;
  const Final large = run(1, config);
  EXPECT_EQ(large.csv, small.csv);
  EXPECT_TRUE(same_bits(large.pair_springs, small.pair_springs));
  EXPECT_TRUE(same_bits(large.wall_springs, small.wall_springs));
  expect_threads_give(small, config);
}

/// The same run in runs of advance() (the next step predicted inside the
/// force pass of the one before), with the thread count changing between
/// runs; the lengths cycle through runs.
Final run_in_runs(const std::vector<std::uint64_t>& runs, const SimulationConfig& config) {
  const int saved = omp_get_max_threads();
  Simulation sim(test::busy_particles(), test::busy_walls(), config);
  sim.freeze_bodies(false);
  sim.reset_clock(kBarStart);
  Final f;
  for (std::uint64_t k = 0, r = 0; k < std::uint64_t(kSteps); ++r) {
    omp_set_num_threads(1 + int(r % 2));
    const std::uint64_t n = std::min(runs[r % runs.size()], std::uint64_t(kSteps) - k);
    const Simulation::Advanced done = sim.advance(n);
    EXPECT_EQ(done.steps, n);
    k += done.steps;
  }
  omp_set_num_threads(saved);
  end_of(sim, f);
  return f;
}

void expect_runs_identical_to_steps(IntegratorKind integrator) {
  const SimulationConfig config =
      test::busy_config(integrator, test::paper_law(test::sampling_of(integrator)));
  const Final steps = run(1, config);
  ASSERT_GT(steps.rebuilds, 2u) << "runs should span list rebuilds";
  for (const std::vector<std::uint64_t>& runs :
       {std::vector<std::uint64_t>{16}, {2}, {1, 5, 16, 3, 7}}) {
    const Final runs_of = run_in_runs(runs, config);
    EXPECT_EQ(runs_of.csv, steps.csv) << "runs of " << runs.front();
    EXPECT_TRUE(same_bits(runs_of.pair_springs, steps.pair_springs));
    EXPECT_TRUE(same_bits(runs_of.wall_springs, steps.wall_springs));
    EXPECT_EQ(runs_of.rebuilds, steps.rebuilds);
    EXPECT_EQ(runs_of.stats.max_relative_overlap, steps.stats.max_relative_overlap);
  }
}

TEST(Determinism, Gear6RunsOfStepsGiveTheBitsOfSingleSteps) {
  expect_runs_identical_to_steps(IntegratorKind::kGear6);
}

TEST(Determinism, VerletRunsOfStepsGiveTheBitsOfSingleSteps) {
  expect_runs_identical_to_steps(IntegratorKind::kVerlet);
}

TEST(Determinism, ARunStopsAfterTheFirstStepBeyondTheOverlapLimit) {
  // The limit: the deepest overlap of the steps before the first step from
  // the 20th on that goes deeper than all before it (the bar pushes in).
  const SimulationConfig config = test::busy_config();
  Simulation single(test::busy_particles(), test::busy_walls(), config);
  single.freeze_bodies(false);
  single.reset_clock(kBarStart);
  std::vector<double> overlap;
  for (int k = 0; k < kSteps; ++k) {
    single.step();
    overlap.push_back(single.last_forces().max_relative_overlap);
  }
  std::size_t first = 20;
  while (first < overlap.size() &&
         !(overlap[first] > *std::max_element(overlap.begin(), overlap.begin() + long(first))))
    ++first;
  ASSERT_LT(first, overlap.size()) << "the test wants a step deeper than all before it";
  const double limit = *std::max_element(overlap.begin(), overlap.begin() + long(first));

  Simulation runs(test::busy_particles(), test::busy_walls(), config);
  runs.freeze_bodies(false);
  runs.reset_clock(kBarStart);
  const Simulation::Advanced done = runs.advance(400, limit);
  EXPECT_EQ(done.steps, first + 1);
  EXPECT_EQ(runs.last_forces().max_relative_overlap, overlap[first]);
  EXPECT_EQ(done.max_relative_overlap,
            *std::max_element(overlap.begin(), overlap.begin() + long(first) + 1));
  // The state is that step's, corrected: the same bits as single steps.
  Simulation again(test::busy_particles(), test::busy_walls(), config);
  again.freeze_bodies(false);
  again.reset_clock(kBarStart);
  for (std::size_t k = 0; k <= first; ++k)
    again.step();
  EXPECT_EQ(particle_csv(runs.particles()), particle_csv(again.particles()));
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
