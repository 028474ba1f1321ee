// ThreadTuner against a model machine: the time a step takes depends on the
// thread count and on a load that comes and goes. The tuner must settle on
// the fastest count, follow a change of load, and spend little time probing.
#include "demix/run/thread_tuner.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace demix {
namespace {

/// Steps a model machine for `seconds` of wall time; seconds_per_step(threads,
/// wall) is the machine. Returns the wall time spent at each thread count.
struct Trace {
  std::vector<double> time_at;  ///< by count - 1
  std::uint64_t steps = 0;
  double wall = 0;
};

Trace drive(ThreadTuner& tuner, double seconds,
            const std::function<double(int, double)>& seconds_per_step, Trace tr = {}) {
  tr.time_at.resize(4, 0.0);
  const double end = tr.wall + seconds;
  while (tr.wall < end) {
    const int t = tuner.threads();
    const double dt = seconds_per_step(t, tr.wall);
    tr.wall += dt;
    tr.time_at[std::size_t(t - 1)] += dt;
    ++tr.steps;
    tuner.update(tr.steps, tr.wall);
  }
  return tr;
}

// A quiet machine: two threads 1.8x faster. The tuner stays at two, and the
// probes of one thread take under 2 % of the time after the first minute.
TEST(ThreadTuner, QuietMachineKeepsAllThreads) {
  ThreadTuner tuner(2);
  const auto quiet = [](int t, double) { return t == 2 ? 60e-6 : 108e-6; };
  Trace tr = drive(tuner, 60.0, quiet);
  EXPECT_EQ(tuner.threads(), 2);
  EXPECT_EQ(tuner.switches(), 0);
  const double probing_before = tr.time_at[0];
  tr = drive(tuner, 300.0, quiet, tr);
  EXPECT_LT((tr.time_at[0] - probing_before) / 300.0, 0.02);
  EXPECT_NEAR(tuner.rates()[1], 1.0 / 60e-6, 1.0);
}

// A busy machine (another process on a core): two threads 8x slower than one.
// The tuner goes to one thread within a second, and the whole run is at most
// 3 % slower than one thread would have been.
TEST(ThreadTuner, BusyMachineGoesToOneThread) {
  ThreadTuner tuner(2);
  const auto busy = [](int t, double) { return t == 2 ? 8 * 100e-6 : 100e-6; };
  const Trace tr = drive(tuner, 120.0, busy);
  EXPECT_EQ(tuner.threads(), 1);
  EXPECT_EQ(tuner.switches(), 1);
  const double one_thread_steps = 120.0 / 100e-6;
  EXPECT_GT(double(tr.steps), 0.97 * one_thread_steps);
}

// A short run on a busy machine (two threads 8x slower): the probes of two
// threads give up after their early window, so that even a 5 s run loses
// under 2 % to them (a whole window of 0.25 s per probe lost 9 %: the
// default ran 1.16x slower than --threads 1 in bench/run-loaded).
TEST(ThreadTuner, ShortBusyRunLosesLittleToProbes) {
  ThreadTuner tuner(2);
  const auto busy = [](int t, double) { return t == 2 ? 8 * 100e-6 : 100e-6; };
  const Trace tr = drive(tuner, 5.0, busy);
  EXPECT_EQ(tuner.threads(), 1);
  EXPECT_GT(double(tr.steps), 0.98 * 5.0 / 100e-6);
  EXPECT_LT(tr.time_at[1], 0.1) << "wall s spent on two threads";
}

// The load comes at t = 100 s and goes at t = 200 s: the tuner follows it
// both ways, the first at once (the rate drops), the second within the
// longest probe interval.
TEST(ThreadTuner, FollowsALoadThatComesAndGoes) {
  ThreadTuner::Options o;
  ThreadTuner tuner(2, o);
  const auto loaded = [](double wall) { return wall >= 100.0 && wall < 200.0; };
  const auto machine = [&](int t, double wall) {
    if (loaded(wall)) return t == 2 ? 50 * 100e-6 : 100e-6;
    return t == 2 ? 55e-6 : 100e-6;
  };
  Trace tr = drive(tuner, 100.0, machine);
  EXPECT_EQ(tuner.threads(), 2);
  tr = drive(tuner, 5.0, machine, tr);
  EXPECT_EQ(tuner.threads(), 1) << "the drop of the rate is seen at once";
  tr = drive(tuner, 95.0, machine, tr);
  EXPECT_EQ(tuner.threads(), 1);
  tr = drive(tuner, o.max_interval + 2 * o.window + 1.0, machine, tr);
  EXPECT_EQ(tuner.threads(), 2) << "the load went away";
  EXPECT_EQ(tuner.switches(), 2);
}

// A small margin keeps the count when the two are equally fast (noise).
TEST(ThreadTuner, EqualRatesDoNotFlap) {
  ThreadTuner tuner(2);
  const auto same = [](int, double) { return 100e-6; };
  drive(tuner, 200.0, same);
  EXPECT_EQ(tuner.switches(), 0);
  EXPECT_EQ(tuner.threads(), 2);
}

// Only a probe that can lose wants every step: not the first window, which
// measures one thread with no rate yet to lose against (its steps may go in
// runs, which are faster), but the probe of two threads after it, and not
// the exploitation that follows.
TEST(ThreadTuner, OnlyAProbeThatCanLoseWantsEveryStep) {
  ThreadTuner::Options o;
  ThreadTuner tuner(2, o);
  std::uint64_t steps = 0;
  double wall = 0.0;
  tuner.update(steps, wall);  // the run's start
  for (; tuner.threads() == 1 && wall < 1.0; wall += 1e-3) {
    EXPECT_FALSE(tuner.wants_every_step()) << "the first window, at " << wall << " s";
    tuner.update(steps += 10, wall + 1e-3);
  }
  ASSERT_EQ(tuner.threads(), 2) << "the first window ends after " << o.window << " s";
  EXPECT_GE(wall, o.window);
  EXPECT_TRUE(tuner.wants_every_step()) << "two threads probed against one's rate";
  for (int k = 0; k < 1000 && tuner.wants_every_step(); ++k)
    tuner.update(steps += 1, wall += 1e-3);  // two threads 10x slower: a losing probe
  EXPECT_EQ(tuner.threads(), 1);
  EXPECT_FALSE(tuner.wants_every_step()) << "exploiting one thread";
  EXPECT_LT(wall, o.window + 2 * o.early_window + 0.01) << "the losing probe ended early";
}

// One core: nothing to choose.
TEST(ThreadTuner, OneThreadIsFixed) {
  ThreadTuner tuner(1);
  EXPECT_EQ(tuner.update(10, 1.0), 1);
  EXPECT_EQ(tuner.update(1000, 100.0), 1);
}

}  // namespace
}  // namespace demix
