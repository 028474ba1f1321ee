// The common period of a set-up's moving bodies and the phase-locked
// instants: one body of each motion, several bodies, static and aperiodic
// set-ups.
#include "demix/analysis/phase_lock.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace demix {
namespace {

Body body(const char* name, Motion m) {
  Body b;
  b.name = name;
  b.motion = m;
  return b;
}

Motion triangle(double speed, double travel) {
  Motion m;
  m.type = Motion::Type::kTriangle;
  m.speed = speed;
  m.travel = travel;
  return m;
}

Motion sine(double frequency) {
  Motion m;
  m.type = Motion::Type::kSine;
  m.amplitude = 0.01;
  m.frequency = frequency;
  return m;
}

Motion rotate(double omega, double spin_up = 0.0) {
  Motion m;
  m.type = Motion::Type::kRotate;
  m.angular_velocity = omega;
  m.spin_up = spin_up;
  return m;
}

TEST(PhaseLock, PeriodOfEachMotion) {
  EXPECT_DOUBLE_EQ(motion_period(triangle(0.01, 0.1)), 20.0);  // the paper's bar
  EXPECT_DOUBLE_EQ(motion_period(sine(4.0)), 0.25);
  EXPECT_DOUBLE_EQ(motion_period(rotate(-std::numbers::pi)), 2.0);
  EXPECT_EQ(motion_period(Motion{}), 0.0);
  EXPECT_EQ(motion_period(rotate(0.0)), 0.0);
  EXPECT_EQ(motion_periodic_from(rotate(1.0, 3.0)), 3.0);
  EXPECT_EQ(motion_periodic_from(triangle(0.01, 0.1)), 0.0);
}

TEST(PhaseLock, ThePapersBarEveryTwentySeconds) {
  const std::vector<Body> b = {body("wall", Motion{}), body("bar", triangle(0.01, 0.1))};
  const PhaseLock lock = find_phase_lock(b, 200.0);
  ASSERT_TRUE(lock.periodic);
  EXPECT_DOUBLE_EQ(lock.period, 20.0);
  EXPECT_EQ(lock.start, 0.0);
  const std::vector<double> t = phase_locked_times(lock, 200.0);
  ASSERT_EQ(t.size(), 11u);  // 0, 20, ..., 200: the run's end included
  EXPECT_DOUBLE_EQ(t[10], 200.0);
  // The bar is retracted at each of them.
  for (const double tk : t)
    EXPECT_NEAR(b[1].motion.displacement(tk), 0.0, 1e-12) << tk;
  EXPECT_EQ(phase_locked_times(lock, 199.9).size(), 10u);
  EXPECT_EQ(phase_locked_times(lock, 10.0).size(), 1u);  // only t = 0
}

TEST(PhaseLock, SeveralBodiesShareTheLeastCommonMultiple) {
  const std::vector<Body> twice = {body("a", sine(0.1)), body("b", triangle(0.02, 0.05))};
  const PhaseLock l1 = find_phase_lock(twice, 100.0);  // 10 s and 5 s
  ASSERT_TRUE(l1.periodic);
  EXPECT_DOUBLE_EQ(l1.period, 10.0);
  const std::vector<Body> three = {body("a", sine(0.05)), body("b", triangle(0.01, 0.15))};
  const PhaseLock l2 = find_phase_lock(three, 100.0);  // 20 s and 30 s
  ASSERT_TRUE(l2.periodic);
  EXPECT_NEAR(l2.period, 60.0, 1e-12);
  const std::vector<Body> irrational = {body("a", sine(1.0)), body("b", sine(std::sqrt(2.0)))};
  const PhaseLock l3 = find_phase_lock(irrational, 100.0);
  EXPECT_FALSE(l3.periodic);
  EXPECT_NE(l3.reason.find("no common multiple"), std::string::npos) << l3.reason;
  EXPECT_TRUE(phase_locked_times(l3, 100.0).empty());
}

TEST(PhaseLock, ARotationSpinningUpIsLockedFromItsFullSpeed) {
  const std::vector<Body> b = {body("drum", rotate(std::numbers::pi, 1.5))};  // T = 2 s
  const PhaseLock lock = find_phase_lock(b, 10.0);
  ASSERT_TRUE(lock.periodic);
  EXPECT_DOUBLE_EQ(lock.start, 1.5);
  const std::vector<double> t = phase_locked_times(lock, 10.0);
  ASSERT_EQ(t.size(), 5u);   // 1.5, 3.5, 5.5, 7.5, 9.5
  for (const double tk : t)  // the same angle, modulo 2 pi
    EXPECT_NEAR(
        std::remainder(b[0].motion.angle(tk) - b[0].motion.angle(1.5), 2 * std::numbers::pi), 0.0,
        1e-12);
  EXPECT_FALSE(find_phase_lock(b, 1.0).periodic);  // periodic only after the run
}

TEST(PhaseLock, StaticOrAperiodicSetUpsHaveNone) {
  const PhaseLock none = find_phase_lock(std::vector<Body>{}, 10.0);
  EXPECT_FALSE(none.periodic);
  EXPECT_EQ(none.reason, "no moving body");
  const PhaseLock walls = find_phase_lock(std::vector<Body>{body("plate", Motion{})}, 10.0);
  EXPECT_EQ(walls.reason, "no moving body");
  const PhaseLock still = find_phase_lock(std::vector<Body>{body("rotor", rotate(0.0))}, 10.0);
  EXPECT_FALSE(still.periodic);
  EXPECT_EQ(still.reason, "body \"rotor\" moves without a period");
  // A million periods or more in the run: no file of a million rows.
  const PhaseLock fast = find_phase_lock(std::vector<Body>{body("v", sine(1e5))}, 20.0);
  EXPECT_FALSE(fast.periodic);
  EXPECT_NE(fast.reason.find("periods"), std::string::npos) << fast.reason;
}

}  // namespace
}  // namespace demix
