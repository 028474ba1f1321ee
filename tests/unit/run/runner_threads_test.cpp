// The default thread count (no --threads, no OMP_NUM_THREADS): the thread
// tuner's first window runs one thread from the run's first step. A run
// shorter than that window takes no step on more threads: on a busy
// machine, a first run of steps on two threads costs a time slice per step
// (bench/run-loaded).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdlib>

#include "../test_folder.hpp"
#include "demix/run/runner.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {
namespace {

class RunnerThreads : public test::FolderTest {};

TEST_F(RunnerThreads, TunedRunStartsOnOneThread) {
  if (std::getenv("OMP_NUM_THREADS") != nullptr) GTEST_SKIP() << "OMP_NUM_THREADS fixes the count";
  if (omp_get_max_threads() < 2) GTEST_SKIP() << "one core: nothing to tune";
  ScenarioSource src;
  src.name = "threads.toml";
  src.base_dir = dir_.string();
  // 20 steps of 30 spheres, a run of 16 and one of 4: the first window
  // (0.25 s of wall time) would end only if those 4 steps took that long.
  src.text = R"(
[simulation]
duration = 0.0004
dt = 2.0e-5
seed = 5
[domain]
size = [0.06, 0.12, 0.06]
[material]
youngs_modulus = 1.0e6
[particles]
count = 30
radius = { min = 0.004, max = 0.006 }
[preparation]
settle = false
[output]
sample_interval = 0.0004
)";
  const Scenario sc = src.read();
  RunOptions opt;
  opt.out_dir = (dir_ / "out").string();
  opt.quiet = true;
  const int before = omp_get_max_threads();
  const Json summary = run_scenario(sc, opt);
  omp_set_num_threads(before);
  const Json* choice = summary.find("thread_choice");
  ASSERT_NE(choice, nullptr);
  EXPECT_EQ(choice->find("tuned")->as_bool(), true);
  const Json::Array* at = choice->find("steps_at")->as_array();
  ASSERT_NE(at, nullptr);
  ASSERT_GE(at->size(), 2u);
  EXPECT_EQ((*at)[0].as_number(), 20.0) << "every step on one thread";
  for (std::size_t t = 1; t < at->size(); ++t)
    EXPECT_EQ((*at)[t].as_number(), 0.0) << "steps on " << t + 1 << " threads";
}

}  // namespace
}  // namespace demix
