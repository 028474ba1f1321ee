// Mesh bodies in the force pass: a sphere on a finely triangulated floor
// moves exactly as on an analytic plane (the contact keeps its region, its
// spring and its plane across every internal edge and vertex), and a
// rotating body pushes with its rigid-body velocity at the contact point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
  // And the analytic physics, on the mesh: it slid, decelerating at mu g
  // along its velocity, then rolled at 5/7 of its speed (no initial spin
  // about the rolling axis helps: w0 is about y, which the floor's friction
  // does not change), with its contact point at rest.
  const double mu = 0.5, g = 9.81, speed0 = norm(v0);
  const double t_roll = 2.0 / 7.0 * speed0 / (mu * g);
  const auto speed = [](const Vec3& v) { return norm(Vec3{v.x, 0, v.z}); };
  // Samples 0 and 2 (after 1 and 1001 steps of 2e-5 s) are in the sliding
  // phase, where friction is mu N. The sphere starts pressed in (by 1e-5 m,
  // three times its overlap at rest) and bounces off the floor at first, so
  // N is not m g at every instant, but its impulse over the window is
  // m (g dt + dv_y) exactly: the speed drops by mu (g dt + dv_y).
  ASSERT_LT(0.02, t_roll);
  const double window = 1000 * 2e-5;
  const double decel = (speed(mesh.v[0]) - speed(mesh.v[2])) / window;
  const double expected = mu * (g + (mesh.v[2].y - mesh.v[0].y) / window);
  // Rolling: the speed constant, 5/7 v0, and the contact point at rest. It
  // lies between R - h and R below the centre (h the overlap): at R - h/2 its
  // velocity is below |w| h / 2.
  const double v_end = speed(mesh.v.back());
  const Vec3 x_end = mesh.x.back(), w_end = mesh.w.back();
  const double h = kR - x_end.y;
  const Vec3 slip = mesh.v.back() + cross(w_end, Vec3{0, -(kR - 0.5 * h), 0});
  std::printf(
      "deceleration %.6f m/s^2 (mu (g + dv_y/dt) %.6f, mu g %.6f), final speed %.9f m/s "
      "(5/7 v0 %.9f), contact point %.3g m/s\n",
      decel, expected, mu * g, v_end, 5.0 / 7.0 * speed0, norm(slip));
  EXPECT_NEAR(decel, expected, 1e-4 * expected);
  EXPECT_NEAR(decel, mu * g, 0.01 * mu * g);  // the bounce's share is small
  // The law's lever arm is R - h/2, which makes the rolling speed
  // 5/7 v0 (1 - 2/7 h/R) = 5/7 v0 (1 - 0.9e-4) here.
  EXPECT_NEAR(v_end, 5.0 / 7.0 * speed0, 2e-4 * speed0);
  EXPECT_EQ(speed(mesh.v[mesh.v.size() - 5]), v_end);  // rolling on, nothing slows it
  EXPECT_LT(norm(slip), 0.5 * norm(w_end) * h);
}

// Dropped from 2 cm onto a vertex of the floor shared by six triangles (and
// six edges), a sphere bounces exactly as on the plane y = 0: the whole
// path, the rebound velocity included, bit for bit. A vertex pushing once per triangle would throw
// it up at six times the force.
TEST(MeshWalls, DroppedOnASixTriangleVertexReboundsAsOnAPlane) {
  const auto drop = [](WallSet walls) {
    Particles p;
    p.add(1, kR, 700.0, {0.2, kR + 0.02, 0.3}, {}, {});  // above the vertex (0.2, 0, 0.3)
    Simulation sim(std::move(p), std::move(walls), test::busy_config());
    Track t;
    double v_in = 0, v_out = 0;
    for (int k = 0; k < 4000; ++k) {  // 0.08 s: falls 2 cm in 64 ms, bounces
      sim.step();
      const Vec3 v = sim.particles().v[0];
      v_in = std::min(v_in, v.y), v_out = std::max(v_out, v.y);
      if (k % 50 == 0) t.x.push_back(sim.particles().x[0]), t.v.push_back(v);
    }
    t.w.push_back({v_in, v_out, 0});  // impact and rebound velocities
    return t;
  };
  test::Indexed g = test::floor_grid(1.0, 100);
  std::size_t at_vertex = 0;
  for (const auto& tri : g.t)
    for (std::uint32_t i : tri)
      at_vertex += g.v[i] == Vec3{0.2, 0, 0.3};
  ASSERT_EQ(at_vertex, 6u);
  const Track mesh = drop(mesh_floor(100));
  const Track plane = drop(plane_floor());
  ASSERT_EQ(mesh.x.size(), plane.x.size());
  for (std::size_t k = 0; k < mesh.x.size(); ++k) {
    EXPECT_EQ(mesh.x[k], plane.x[k]) << "sample " << k;
    EXPECT_EQ(mesh.v[k], plane.v[k]) << "sample " << k;
  }
  const double v_in = mesh.w[0].x, v_out = mesh.w[0].y;
  std::printf("impact %.9f m/s, rebound %.9f m/s on the vertex, %.9f m/s on the plane\n", v_in,
              v_out, plane.w[0].y);
  EXPECT_EQ(v_out, plane.w[0].y);
  EXPECT_NEAR(v_in, -std::sqrt(2 * 9.81 * 0.02), 0.01);  // it fell the 2 cm
  EXPECT_GT(v_out, 0.1 * -v_in);                         // and bounced, still rising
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
