// The blow-up guard (run/blow_up.hpp): an overlap above simulation.max_overlap
// stops the run, also where its report had to wait (under ranks, for the
// steps they take on their own) and the contact has opened since.
#include "demix/run/blow_up.hpp"

#include <gtest/gtest.h>

#include "../engine/engine_fixture.hpp"
#include "demix/core/error.hpp"

namespace demix {
namespace {

constexpr double kR = 0.01;          // m
constexpr double kMaxOverlap = 0.3;  // of a radius
constexpr double kDt = 1e-3;         // s

/// Two spheres overlapped by 40 % of a radius, flying apart at 6 m/s: the
/// gap of 0.4 r = 4 mm opens within the first step of 1 ms.
Simulation parting_pair() {
  Particles p;
  p.add(1, kR, 700.0, {0.5, 0.5, 0.5}, {-3.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  p.add(2, kR, 700.0, {0.5 + 1.6 * kR, 0.5, 0.5}, {3.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  SimulationConfig c = test::busy_config();
  c.gravity = {0.0, 0.0, 0.0};
  c.dt = kDt;
  return Simulation(std::move(p), WallSet({}, {}), c);
}

TEST(BlowUpGuard, AnOverlapAboveTheLimitStops) {
  Simulation sim = parting_pair();
  const Derived d;
  const Checkpointer none("", nullptr, d, 0.0);
  BlowUpGuard guard(sim, kMaxOverlap, none);
  ASSERT_NEAR(sim.last_forces().max_relative_overlap, 0.4, 1e-9);
  EXPECT_THROW(guard.quick_check(), RunError);
}

TEST(BlowUpGuard, AReportThatWaitedStillStopsAfterTheContactOpened) {
  Simulation sim = parting_pair();
  const Derived d;
  const Checkpointer none("", nullptr, d, 0.0);
  BlowUpGuard guard(sim, kMaxOverlap, none);
  EXPECT_NO_THROW(guard.quick_check(false));  // the state cannot be read yet
  sim.step();
  ASSERT_EQ(sim.last_forces().max_relative_overlap, 0.0);
  // The state now is sound: a guard that did not see the overlap passes it.
  BlowUpGuard unseen(sim, kMaxOverlap, none);
  EXPECT_NO_THROW(unseen.quick_check());
  EXPECT_NO_THROW(unseen.check());
  try {
    guard.quick_check(true);
    FAIL() << "the overlap seen before the wait did not stop the run";
  } catch (const RunError& e) {
    EXPECT_EQ(e.exit_code(), kExitBlowUp);
    EXPECT_NE(std::string(e.what()).find("overlapped by 40 %"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace demix
