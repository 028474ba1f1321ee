// Rectangles (closest point on face, edge, corner), planes, and body motions.
#include <gtest/gtest.h>

#include <cmath>

#include "demix/geometry/motion.hpp"
#include "demix/geometry/rectangle.hpp"
#include "demix/geometry/walls.hpp"

namespace demix {
namespace {

// The paper's bar front face: x = 0.05, y in [0, 0.05], z in [0, 0.2].
const RectangleShape kFront = RectangleShape::from({{0.05, 0, 0}, {0, 0.05, 0}, {0, 0, 0.2}});

TEST(Rectangle, FaceContact) {
  const auto c = kFront.closest({0.06, 0.02, 0.1}, {});
  EXPECT_EQ(c.feature, Feature::kFace);
  EXPECT_NEAR(c.point.x, 0.05, 1e-15);
  EXPECT_NEAR(c.point.y, 0.02, 1e-15);
  EXPECT_NEAR(c.point.z, 0.1, 1e-15);
}

TEST(Rectangle, EdgeContact) {
  // Beyond the top edge (y > 0.05): the closest point lies on that edge.
  const auto c = kFront.closest({0.06, 0.07, 0.1}, {});
  EXPECT_EQ(c.feature, Feature::kEdge);
  EXPECT_NEAR(c.point.x, 0.05, 1e-15);
  EXPECT_NEAR(c.point.y, 0.05, 1e-15);
  EXPECT_NEAR(c.point.z, 0.1, 1e-15);
}

TEST(Rectangle, CornerContact) {
  const auto c = kFront.closest({0.06, 0.07, 0.25}, {});
  EXPECT_EQ(c.feature, Feature::kCorner);
  EXPECT_NEAR(c.point.y, 0.05, 1e-15);
  EXPECT_NEAR(c.point.z, 0.2, 1e-15);
}

TEST(Rectangle, DisplacedByItsBody) {
  const auto c = kFront.closest({0.16, 0.02, 0.1}, {0.1, 0, 0});
  EXPECT_EQ(c.feature, Feature::kFace);
  EXPECT_NEAR(c.point.x, 0.15, 1e-15);
}

TEST(WallSet, PlaneDistanceIsSignedAndBodiesMove) {
  Body bar;
  bar.name = "bar";
  bar.rectangles = {{{0.05, 0, 0}, {0, 0.05, 0}, {0, 0, 0.2}}};
  bar.motion.type = Motion::Type::kTriangle;
  bar.motion.speed = 0.01;
  bar.motion.travel = 0.1;
  WallSet w({Plane{{0, 0, 0}, {0, 1, 0}}}, {bar});
  EXPECT_NEAR(w.closest(0, {0.1, 0.01, 0.1}).distance, 0.01, 1e-15);
  EXPECT_NEAR(w.closest(0, {0.1, -0.002, 0.1}).distance, -0.002, 1e-15);
  w.set_time(5.0, false);
  const WallHit h = w.closest(1, {0.2, 0.02, 0.1});
  EXPECT_NEAR(h.point.x, 0.1, 1e-15);
  EXPECT_NEAR(h.velocity.x, 0.01, 1e-15);
  EXPECT_NEAR(h.normal.x, 1.0, 1e-15);
  w.set_time(5.0, true);  // frozen: at its start, at rest
  EXPECT_NEAR(w.closest(1, {0.2, 0.02, 0.1}).point.x, 0.05, 1e-15);
  EXPECT_EQ(w.closest(1, {0.2, 0.02, 0.1}).velocity.x, 0.0);
}

TEST(Motion, TriangleIsThePapersBarMotion) {
  Motion m;
  m.type = Motion::Type::kTriangle;
  m.speed = 0.01;
  m.travel = 0.1;
  EXPECT_NEAR(m.displacement(0.0), 0.0, 1e-15);
  EXPECT_NEAR(m.displacement(5.0), 0.05, 1e-15);
  EXPECT_NEAR(m.displacement(10.0), 0.1, 1e-15);  // right-most
  EXPECT_NEAR(m.displacement(15.0), 0.05, 1e-15);
  EXPECT_NEAR(m.displacement(190.0), 0.1, 1e-12);  // Fig. 2 c
  EXPECT_NEAR(m.displacement(200.0), 0.0, 1e-12);  // Fig. 2 d
  EXPECT_EQ(m.speed_at(3.0), 0.01);
  EXPECT_EQ(m.speed_at(13.0), -0.01);
}

TEST(Motion, SineVelocityIsTheExactDerivative) {
  Motion m;
  m.type = Motion::Type::kSine;
  m.amplitude = 0.02;
  m.frequency = 1.5;
  m.phase = 0.3;
  for (double t : {0.0, 0.1, 0.77, 2.0}) {
    const double h = 1e-6;
    const double fd = (m.displacement(t + h) - m.displacement(t - h)) / (2 * h);
    EXPECT_NEAR(m.speed_at(t), fd, 1e-8);
  }
}

}  // namespace
}  // namespace demix
