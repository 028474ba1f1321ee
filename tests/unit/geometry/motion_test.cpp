// The rotate motion: its pose against the closed form, its velocity field
// against a central difference of the pose (here only, as a check), the
// spin-up's angle; and the translations' poses bit-identical to their
// offsets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "demix/geometry/motion.hpp"

namespace demix {
namespace {

Motion drum() {
  Motion m;
  m.type = Motion::Type::kRotate;
  m.axis = {0, 0, 1};
  m.center = {0.11, 0.11, 0.0};
  m.angular_velocity = 1.5;
  return m;
}

TEST(Rotate, PoseIsTheClosedForm) {
  // A point 5 cm from the axis and 2 cm along it turns on a circle. Numbers
  // of size 0.2 m carry 2.8e-17 m of rounding, a few of them: 1e-16 m.
  const Motion m = drum();
  const Vec3 x = m.center + Vec3{0.05, 0.0, 0.02};
  for (double t : {0.0, 0.3, 1.0, 4.2, 123.4}) {
    const double a = 1.5 * t;
    const Vec3 want = m.center + Vec3{0.05 * std::cos(a), 0.05 * std::sin(a), 0.02};
    const Vec3 got = m.pose(t).to_world(x);
    EXPECT_NEAR(norm(got - want), 0.0, 1e-16) << t;
    EXPECT_NEAR(norm(m.pose(t).to_body(got) - x), 0.0, 1e-16);
    EXPECT_EQ(m.angle(t), a);
  }
}

TEST(Rotate, AnyAxisGivesARotation) {
  // R orthonormal, R k = k, turns a vector normal to k by the angle, and
  // R(a) R(b) = R(a + b): each to a few roundings of numbers of size 1.
  const Vec3 k = Vec3{1, 2, 2} * (1.0 / 3.0);
  const Mat3 R = Mat3::rotation(k, 0.7);
  for (const Vec3& u : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}})
    EXPECT_NEAR(norm(R.transposed_times(R * u) - u), 0.0, 1e-15);
  EXPECT_NEAR(norm(R * k - k), 0.0, 1e-15);
  const Vec3 u = Vec3{2, -1, 0} * (1 / std::sqrt(5.0));  // normal to k
  EXPECT_NEAR(std::acos(dot(u, R * u)), 0.7, 1e-12);
  EXPECT_NEAR(dot(cross(u, R * u), k), std::sin(0.7), 1e-15);  // right-handed
  const Mat3 A = Mat3::rotation(k, 0.3), B = Mat3::rotation(k, 0.4);
  for (const Vec3& v : {Vec3{1, 0, 0}, Vec3{0.3, -2, 1}})
    EXPECT_NEAR(norm(A * (B * v) - R * v), 0.0, 4e-15);
}

TEST(Rotate, VelocityIsTheDerivativeOfThePose) {
  // Central difference with step h: error h^2/6 |x'''| = h^2 omega^3 r / 6
  // ~ 1e-13 m/s for h = 1e-6 s, plus rounding 1e-16 m / h = 1e-10 m/s: 1e-9.
  Motion m = drum();
  m.axis = Vec3{1, 2, 2} * (1.0 / 3.0);
  m.spin_up = 2.0;
  const Vec3 body_point{0.15, 0.02, 0.07};
  for (double t : {0.5, 1.9, 2.5, 7.0}) {
    const double h = 1e-6;
    const Vec3 x = m.pose(t).to_world(body_point);
    const Vec3 fd =
        (m.pose(t + h).to_world(body_point) - m.pose(t - h).to_world(body_point)) * (0.5 / h);
    EXPECT_NEAR(norm(m.velocity_at(t, x) - fd), 0.0, 1e-9) << t;
    // v = omega x (x - c), omega along the axis.
    const Vec3 w = m.axis * m.angular_speed(t);
    EXPECT_EQ(m.velocity_at(t, x), cross(w, x - m.center));
  }
}

TEST(Rotate, SpinUpFromRestAtConstantAcceleration) {
  Motion m = drum();
  m.spin_up = 4.0;  // alpha = 1.5 / 4 rad/s^2
  EXPECT_EQ(m.angle(-1.0), 0.0);
  EXPECT_EQ(m.angular_speed(0.0), 0.0);
  EXPECT_NEAR(m.angle(2.0), 0.5 * 0.375 * 4.0, 1e-15);
  EXPECT_NEAR(m.angular_speed(2.0), 0.75, 1e-15);
  EXPECT_NEAR(m.angle(4.0), 3.0, 1e-15);  // alpha T^2 / 2 = omega T / 2
  EXPECT_EQ(m.angular_speed(4.0), 1.5);
  EXPECT_NEAR(m.angle(10.0), 3.0 + 1.5 * 6.0, 1e-14);
  // The angle is continuous where the acceleration stops, to round-off.
  EXPECT_NEAR(m.angle(4.0 - 1e-12), m.angle(4.0 + 1e-12), 1e-11);
  // Static pose at rest before the start.
  EXPECT_EQ(m.pose(0.0).to_world({0.3, 0.2, 0.1}), (Vec3{0.3, 0.2, 0.1}));
}

TEST(Motion, TranslationPosesAreTheirOffsetsBitForBit) {
  Motion tri;
  tri.type = Motion::Type::kTriangle;
  tri.speed = 0.01;
  tri.travel = 0.1;
  Motion sine;
  sine.type = Motion::Type::kSine;
  sine.direction = Vec3{1, 1, 0} * (1 / std::sqrt(2.0));
  sine.amplitude = 0.02;
  sine.frequency = 1.5;
  for (const Motion& m : {tri, sine, Motion{}})
    for (double t : {0.0, 3.3, 17.0}) {
      const Vec3 x{0.051, 0.013, 0.17};
      EXPECT_FALSE(m.pose(t).rotated);
      EXPECT_EQ(m.pose(t).to_world(x), x + m.offset(t));
      EXPECT_EQ(m.velocity_at(t, x), m.velocity(t));
    }
  EXPECT_STREQ(Motion::type_name(Motion::Type::kRotate), "rotate");
}

TEST(Motion, LargestPointDistanceBetweenPoses) {
  const Vec3 lo{0.1, 0.0, 0.0}, hi{0.12, 0.05, 0.2};
  Pose a, b;
  b.shift = {0.003, 0.004, 0};
  EXPECT_NEAR(max_pose_distance(a, b, lo, hi), 0.005, 1e-17);
  // Half a turn about the z axis through the origin: a corner at radius
  // |(0.12, 0.05)| = 0.13 moves by twice that.
  Motion m;
  m.type = Motion::Type::kRotate;
  m.angular_velocity = std::numbers::pi;
  EXPECT_NEAR(max_pose_distance(m.pose(0.0), m.pose(1.0), lo, hi), 0.26, 1e-15);
}

}  // namespace
}  // namespace demix
