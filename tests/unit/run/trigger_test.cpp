// Triggers: the schedules on which a run's observers fire (run/trigger.hpp).
#include <gtest/gtest.h>

#include <csignal>
#include <vector>

#include "demix/run/stop_signal.hpp"
#include "demix/run/trigger.hpp"

namespace demix {
namespace {

/// The steps 0..last of a phase at which `t` fires (the last one flagged).
std::vector<std::uint64_t> fired(Trigger t, std::uint64_t last) {
  std::vector<std::uint64_t> f;
  for (std::uint64_t k = 0; k <= last; ++k)
    if (t({k, k == last})) f.push_back(k);
  return f;
}

using Steps = std::vector<std::uint64_t>;

TEST(Trigger, PeriodicFiresAtMultiplesFromTheStart) {
  EXPECT_EQ(fired(Trigger::periodic(4), 10), (Steps{0, 4, 8}));
  EXPECT_EQ(fired(Trigger::periodic(1), 3), (Steps{0, 1, 2, 3}));
  EXPECT_EQ(fired(Trigger::periodic(0), 10), Steps{});  // 0: never
}

TEST(Trigger, OnFiresAtItsStepsInAnyOrderOnce) {
  EXPECT_EQ(fired(Trigger::on({7, 0, 3, 3, 12}), 10), (Steps{0, 3, 7}));
  // Asked from a later step on (a resumed phase): the earlier ones are passed.
  Trigger t = Trigger::on({2, 5, 9});
  EXPECT_FALSE(t({6, false}));
  EXPECT_FALSE(t({8, false}));
  EXPECT_TRUE(t({9, false}));
  EXPECT_FALSE(t({10, false}));
}

TEST(Trigger, StartLastAndCombinations) {
  EXPECT_EQ(fired(Trigger::start(), 5), Steps{0});
  EXPECT_EQ(fired(Trigger::last(), 5), Steps{5});
  EXPECT_EQ(fired(Trigger::always(), 2), (Steps{0, 1, 2}));
  EXPECT_EQ(fired(Trigger::never(), 2), Steps{});
  // A sample schedule: every 4 steps and the last.
  EXPECT_EQ(fired(Trigger::periodic(4) | Trigger::last(), 10), (Steps{0, 4, 8, 10}));
  // A checkpoint schedule: the start and every 4 steps, never the last.
  EXPECT_EQ(fired((Trigger::start() | Trigger::periodic(4)) & !Trigger::last(), 8), (Steps{0, 4}));
  EXPECT_EQ(fired(Trigger::periodic(2) & Trigger::periodic(3), 12), (Steps{0, 6, 12}));
}

TEST(Trigger, WallClockFiresFirstThenOncePerInterval) {
  Trigger rarely = Trigger::wall_clock(1e6);  // once in 11 days
  EXPECT_EQ(fired(std::move(rarely), 100), Steps{0});
  Trigger often = Trigger::wall_clock(0.0);
  EXPECT_EQ(fired(std::move(often), 3), (Steps{0, 1, 2, 3}));
}

TEST(Trigger, StopRequestedFollowsTheSignal) {
  const StopSignalScope scope;  // handlers installed, no request yet
  Trigger t = Trigger::stop_requested() & !Trigger::last();
  EXPECT_FALSE(t({1, false}));
  std::raise(SIGTERM);  // recorded by the handler (once: it is reset after)
  EXPECT_EQ(stop_signal(), SIGTERM);
  EXPECT_TRUE(t({2, false}));
  EXPECT_FALSE(t({3, true}));  // never at a phase's last step
}

/// The first step from s on at which t fires among steps 0..last (the last
/// one flagged), kNotScheduled if none.
std::uint64_t first_firing(const Trigger& t, std::uint64_t s, std::uint64_t last) {
  Trigger copy = t;  // asking changes an `on` trigger's position
  for (std::uint64_t k = s; k <= last; ++k)
    if (copy({k, k == last})) return k;
  return Trigger::kNotScheduled;
}

TEST(Trigger, NextFromIsTheNextStepOfASchedule) {
  const std::uint64_t last = 40, horizon = 100;
  // Pure schedules: exactly the next step at which they fire.
  for (const Trigger& t :
       {Trigger::periodic(4), Trigger::on({7, 0, 3, 3, 12}), Trigger::start(), Trigger::always(),
        Trigger::never(), Trigger::periodic(6) | Trigger::on({5, 31})})
    for (std::uint64_t s = 0; s < last; ++s) {
      const std::uint64_t next = t.next_from(s);
      EXPECT_EQ(next <= horizon ? next : Trigger::kNotScheduled, first_firing(t, s, horizon))
          << "from step " << s;
    }
  // Both, a negation or the last step: a lower bound, never after a firing.
  for (const Trigger& t : {(Trigger::start() | Trigger::periodic(8)) & !Trigger::last(),
                           Trigger::periodic(5) | Trigger::last(), !Trigger::periodic(3),
                           Trigger::periodic(2) & Trigger::periodic(3)})
    for (std::uint64_t s = 0; s <= last; ++s)
      EXPECT_LE(t.next_from(s), first_firing(t, s, last)) << "from step " << s;
  // A checkpoint's schedule runs to its next period, not step by step.
  EXPECT_EQ(((Trigger::start() | Trigger::periodic(8)) & !Trigger::last()).next_from(1), 8u);
  // The world's conditions are no schedule: asked at the ends of runs.
  EXPECT_EQ(Trigger::wall_clock(0.0).next_from(3), Trigger::kNotScheduled);
  EXPECT_EQ(Trigger::stop_requested().next_from(3), Trigger::kNotScheduled);
  EXPECT_EQ(Trigger::last().next_from(3), Trigger::kNotScheduled);
  // An `on` trigger asked up to a step looks from there.
  Trigger on = Trigger::on({2, 5, 9});
  EXPECT_FALSE(on({6, false}));
  EXPECT_EQ(on.next_from(7), 9u);
  EXPECT_EQ(on.next_from(10), Trigger::kNotScheduled);
}

TEST(Trigger, StepsInSimulatedTime) {
  EXPECT_EQ(steps_in(0.05, 1e-3), 50u);
  EXPECT_EQ(steps_in(0.0504, 1e-3), 50u);  // rounded
  EXPECT_EQ(steps_in(1e-5, 1e-3), 1u);     // at least one
}

}  // namespace
}  // namespace demix
