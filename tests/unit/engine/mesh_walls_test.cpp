// Mesh bodies in the force pass: a sphere on a finely triangulated floor
// moves exactly as on an analytic plane (the contact keeps its region, its
// spring and its plane across every internal edge and vertex), and a
// rotating body pushes with its rigid-body velocity at the contact point.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../geometry/mesh_fixtures.hpp"
#include "demix/engine/simulation.hpp"
#include "engine_fixture.hpp"

namespace demix {
namespace {

constexpr double kR = 0.01;  // m

WallSet mesh_floor(int n) {
  Body floor;
  floor.name = "floor";
  auto shape = std::make_shared<BodyMesh>();
  shape->mesh = test::floor_grid(1.0, n).mesh();
  floor.shape = std::move(shape);
  return WallSet({}, {floor});
}

WallSet plane_floor() {
  return WallSet({Plane{{0, 0, 0}, {0, 1, 0}}}, {});
}

Particles one_sphere(const Vec3& v, const Vec3& w) {
  Particles p;
  p.add(1, kR, 700.0, {0.2037, kR * 0.999, 0.3011}, v, w);
  return p;
}

struct Track {
  std::vector<Vec3> x, v, w;
};

Track slide(WallSet walls, double seconds, const Vec3& v0, const Vec3& w0) {
  Simulation sim(one_sphere(v0, w0), std::move(walls), test::busy_config());
  sim.freeze_bodies(false);
  Track t;
  const int steps = int(std::lround(seconds / sim.config().dt));
  for (int k = 0; k < steps; ++k) {
    sim.step();
    if (k % 500 == 0) {
      t.x.push_back(sim.particles().x[0]);
      t.v.push_back(sim.particles().v[0]);
      t.w.push_back(sim.particles().w[0]);
    }
  }
  return t;
}

// 0.5 s of sliding, then rolling, across a floor of 2 x 100 x 100 triangles
// (edges every 1 cm, a vertex of six triangles every 1 cm): position,
// velocity and spin equal, bit for bit, to those on the plane y = 0. The
// sphere crosses some 40 internal edges and diagonals; had its spring been lost at any of
// them, friction would restart from zero and the paths would part.
TEST(MeshWalls, SlidingAcrossManyTrianglesIsExactlyThePlane) {
  const Vec3 v0{0.4, 0.0, 0.25}, w0{0.0, 3.0, 0.0};
  const Track mesh = slide(mesh_floor(100), 0.5, v0, w0);
  const Track plane = slide(plane_floor(), 0.5, v0, w0);
  ASSERT_EQ(mesh.x.size(), plane.x.size());
  for (std::size_t k = 0; k < mesh.x.size(); ++k) {
    EXPECT_EQ(mesh.x[k], plane.x[k]) << "sample " << k;
    EXPECT_EQ(mesh.v[k], plane.v[k]) << "sample " << k;
    EXPECT_EQ(mesh.w[k], plane.w[k]) << "sample " << k;
  }
  // And the plane's physics: it slid, decelerating at mu g, then rolled at
  // 5/7 of its speed (no initial spin about the rolling axis helps: w0 is
  // about y, which the floor's friction does not change).
  const double mu = 0.5, g = 9.81, speed0 = norm(v0);
  const double t_roll = 2.0 / 7.0 * speed0 / (mu * g);
  const Vec3 vend = plane.v.back();
  EXPECT_NEAR(norm(Vec3{vend.x, 0, vend.z}), 5.0 / 7.0 * speed0, 0.01 * speed0);
  // At 0.01 s (sample 1 at 500 steps of 2e-5 s) it is still sliding.
  ASSERT_LT(0.01, t_roll);
  const Vec3 v1 = plane.v[1];
  EXPECT_NEAR(norm(Vec3{v1.x, 0, v1.z}), speed0 - mu * g * 0.01, 0.02 * mu * g * 0.01 + 1e-3);
}

// A turntable: a floor mesh rotating about the vertical axis through its
// centre. A sphere resting on it at distance d from the axis is pushed by
// friction along the wall's velocity there, omega x (x - c), which a
// translation's velocity field could not give (it is zero at the start).
TEST(MeshWalls, RotatingBodyPushesWithItsRigidBodyVelocity) {
  Body table;
  table.name = "table";
  auto shape = std::make_shared<BodyMesh>();
  shape->mesh = test::floor_grid(1.0, 20).mesh();
  table.shape = std::move(shape);
  table.motion.type = Motion::Type::kRotate;
  table.motion.axis = {0, 1, 0};
  table.motion.center = {0.5, 0, 0.5};
  table.motion.angular_velocity = 2.0;
  Particles p;
  p.add(1, kR, 700.0, {0.7, kR * 0.999, 0.5}, {}, {});
  Simulation sim(std::move(p), WallSet({}, {table}), test::busy_config());
  sim.freeze_bodies(false);
  for (int k = 0; k < 200; ++k)
    sim.step();
  // The wall at (0.7, 0, 0.5) moves at omega y x (0.2, 0, 0) = (0, 0, -0.4):
  // the sphere is dragged along -z, not along x.
  const Vec3 v = sim.particles().v[0];
  EXPECT_LT(v.z, -1e-3);
  EXPECT_LT(std::abs(v.x), 0.05 * std::abs(v.z));
}

}  // namespace
}  // namespace demix
