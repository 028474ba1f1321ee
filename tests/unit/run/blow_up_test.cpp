// The blow-up guard (run/blow_up.hpp): an overlap above simulation.max_overlap
// stops the run with exit code 3 and says by how much; one that opened
// before the check does not.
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
  const BlowUpGuard guard(sim, kMaxOverlap, none);
  ASSERT_NEAR(sim.last_forces().max_relative_overlap, 0.4, 1e-9);
  try {
    guard.quick_check();
    FAIL() << "an overlap of 40 % of a radius passed a limit of 30 %";
  } catch (const RunError& e) {
    EXPECT_EQ(e.exit_code(), kExitBlowUp);
    EXPECT_NE(std::string(e.what()).find("overlapped by 40 %"), std::string::npos) << e.what();
  }
  // One step later the pair has parted: the state is sound again.
  sim.step();
  ASSERT_EQ(sim.last_forces().max_relative_overlap, 0.0);
  EXPECT_NO_THROW(guard.quick_check());
  EXPECT_NO_THROW(guard.check());
}

}  // namespace
}  // namespace demix
