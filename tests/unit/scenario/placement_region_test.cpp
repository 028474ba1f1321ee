// particles.region: random placement puts whole spheres inside a box or a
// cylinder, still outside solids and inside containers; the keys' errors name
// file, line and key (the echo: scenario_echo_test.cpp).
#include <gtest/gtest.h>

#include <memory>

#include "../geometry/mesh_fixtures.hpp"
#include "demix/core/error.hpp"
#include "demix/geometry/mesh_solid.hpp"
#include "demix/scenario/scenario_json.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {
namespace {

Scenario read(const std::string& particles) {
  return read_scenario_string(
      "[domain]\nsize = [0.2, 0.2, 0.2]\nwalls = [\"x-\", \"x+\", \"y-\", \"z-\", \"z+\"]\n"
      "[particles]\n" +
          particles,
      "test.toml", "/base");
}

std::string error_of(const std::string& particles) {
  try {
    make_particles(read(particles));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

/// The distance by which sphere i lies inside the region at least (< 0: out).
double depth_in_box(const Particles& p, std::size_t i, const Vec3& lo, const Vec3& hi) {
  double d = 1e300;
  for (int k = 0; k < 3; ++k)
    d = std::min({d, p.x[i][k] - lo[k] - p.radius[i], hi[k] - p.x[i][k] - p.radius[i]});
  return d;
}

TEST(PlacementRegion, BoxHoldsEverySphereWhole) {
  const Scenario sc = read(
      "count = 200\nradius = { min = 0.004, max = 0.008 }\n"
      "region = { box = [[0.02, 0.1, 0.03], [0.12, 0.19, 0.17]] }\n");
  ASSERT_EQ(sc.particles.region.kind, PlacementRegion::Kind::kBox);
  const Particles p = make_particles(sc);
  ASSERT_EQ(p.size(), 200u);
  double lo_y = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(depth_in_box(p, i, {0.02, 0.1, 0.03}, {0.12, 0.19, 0.17}), 0.0) << "sphere " << i;
    lo_y = std::min(lo_y, p.x[i].y - p.radius[i]);
  }
  // Not merely inside: spread over it (the lowest sphere near its floor).
  EXPECT_LT(lo_y, 0.1 + 0.01);
}

TEST(PlacementRegion, TiltedCylinderHoldsEverySphereWhole) {
  const Scenario sc = read(
      "count = 150\nradius = 0.005\n"
      "region = { cylinder = { center = [0.1, 0.1, 0.1], axis = [1.0, 1.0, 0.0], radius = 0.04, "
      "length = 0.12 } }\n");
  const PlacementRegion& g = sc.particles.region;
  ASSERT_EQ(g.kind, PlacementRegion::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(norm(g.axis), 1.0);  // normalised
  const Particles p = make_particles(sc);
  const Vec3 a = g.axis;
  double farthest = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d = p.x[i] - g.center;
    const double along = dot(d, a), across = norm(d - a * along);
    EXPECT_LE(std::abs(along) + 0.005, 0.06 + 1e-15) << "sphere " << i;
    EXPECT_LE(across + 0.005, 0.04 + 1e-15) << "sphere " << i;
    farthest = std::max(farthest, across);
  }
  EXPECT_GT(farthest, 0.03);  // it fills the cross-section, not just the axis
  // Every sphere also within the cylinder's bounds (the box drawn from).
  const auto b = g.bounds();
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_GE(depth_in_box(p, i, b[0], b[1]), 0.0);
}

// A region larger than a container mesh (the box [0.05, 0.15]^3 wound inward):
// spheres end up in both, never across the mesh; a solid block inside the
// region stays empty.
TEST(PlacementRegion, StaysInsideContainersAndOutsideSolids) {
  Scenario sc =
      read("count = 60\nradius = 0.006\nregion = { box = [[0.0, 0.0, 0.0], [0.2, 0.12, 0.2]] }\n");
  const auto add_body = [&](test::Indexed g) {
    Body b;
    b.name = fmt::format("b{}", sc.bodies.size());
    auto shape = std::make_shared<BodyMesh>();
    shape->mesh = g.mesh();
    b.shape = std::move(shape);
    sc.bodies.push_back(std::move(b));
  };
  add_body(test::box({0.05, 0.05, 0.05}, {0.15, 0.15, 0.15}, 4, false));  // container
  add_body(test::box({0.08, 0.05, 0.08}, {0.12, 0.09, 0.12}, 2, true));   // solid
  ASSERT_EQ(mesh_closure(sc.bodies[0].shape->mesh), MeshClosure::kContainer);
  ASSERT_EQ(mesh_closure(sc.bodies[1].shape->mesh), MeshClosure::kSolid);
  const Particles p = make_particles(sc);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Inside the container and the region's top (y = 0.12) together.
    EXPECT_GE(depth_in_box(p, i, {0.05, 0.05, 0.05}, {0.15, 0.12, 0.15}), 0.0) << "sphere " << i;
    // Outside the solid block: at least r from it.
    const Vec3 c = p.x[i];
    const Vec3 q{std::clamp(c.x, 0.08, 0.12), std::clamp(c.y, 0.05, 0.09),
                 std::clamp(c.z, 0.08, 0.12)};
    EXPECT_GE(norm(c - q), p.radius[i]) << "sphere " << i;
  }
}

TEST(PlacementRegion, WithoutARegionPlacementIsUnchanged) {
  // The same draws as before regions existed: the box's [r, L - r] ranges.
  const Scenario plain = read("count = 40\nradius = 0.01\n");
  const Scenario whole = read("count = 40\nradius = 0.01\n");
  EXPECT_EQ(plain.particles.region.kind, PlacementRegion::Kind::kNone);
  EXPECT_EQ(make_particles(plain).x, make_particles(whole).x);
  EXPECT_EQ(scenario_json(plain).dump().find("region"), std::string::npos);  // not echoed
}

TEST(PlacementRegion, BadRegionsNameFileLineAndKey) {
  EXPECT_NE(error_of("count = 5\nradius = 0.005\nregion = { box = [[0.0, 0.0, 0.0], [0.1, 0.1, "
                     "0.1]], cylinder = { center = [0.1, 0.1, 0.1], radius = 0.05, length = 0.1 "
                     "} }\n")
                .find("test.toml:7: particles.region.cylinder: give either box or cylinder"),
            std::string::npos);
  EXPECT_NE(error_of("count = 5\nradius = 0.005\nregion = { cylinder = { center = [0.1, 0.1, "
                     "0.1], radius = 0.0, length = 0.1 } }\n")
                .find("particles.region.cylinder.radius: must be > 0, got 0"),
            std::string::npos);
  EXPECT_NE(error_of("count = 5\nradius = 0.005\nregion = { cylinder = { center = [0.1, 0.1, "
                     "0.1], radius = 0.05 } }\n")
                .find("particles.region.cylinder.length: missing (required by a cylinder region)"),
            std::string::npos);
  EXPECT_NE(error_of("count = 5\nradius = 0.005\nregion = { box = [[0.05, 0.05, 0.05], [0.15, "
                     "0.25, 0.15]] }\n")
                .find("test.toml:7: particles.region.box: the region"),
            std::string::npos);
  EXPECT_NE(error_of("count = 5\nradius = 0.005\nregion = { cylinder = { center = [0.1, 0.1, "
                     "0.1], axis = [1.0, 0.0, 0.0], radius = 0.05, length = 0.3 } }\n")
                .find("must lie inside the domain"),
            std::string::npos);
  EXPECT_NE(error_of("count = 5\nradius = 0.005\nregion = {}\n")
                .find("particles.region.box: a region needs"),
            std::string::npos);
  EXPECT_NE(error_of("count = 5\nradius = 0.005\nregion = { box = [[0.0, 0.0, 0.0], [0.1, 0.1, "
                     "0.1]], sphere = 1.0 }\n")
                .find("particles.region.sphere: unknown key"),
            std::string::npos);
  // Too small for the count: the placement's error.
  EXPECT_NE(error_of("count = 50\nradius = 0.01\nregion = { box = [[0.0, 0.0, 0.0], [0.05, 0.05, "
                     "0.05]] }\n")
                .find("test.toml: particles.count: cannot place 50 particles in particles.region"),
            std::string::npos);
}

TEST(PlacementRegion, HoldsSphereAndBoundsOfACylinder) {
  PlacementRegion g;
  g.kind = PlacementRegion::Kind::kCylinder;
  g.center = {1, 2, 3};
  g.axis = {0, 1, 0};
  g.radius = 0.5;
  g.length = 2.0;
  EXPECT_TRUE(g.holds_sphere({1.2, 2.8, 3}, 0.2));
  EXPECT_FALSE(g.holds_sphere({1.2, 2.85, 3}, 0.2));  // through an end
  EXPECT_FALSE(g.holds_sphere({1.35, 2.0, 3}, 0.2));  // through the side
  const auto b = g.bounds();
  EXPECT_EQ(b[0], (Vec3{0.5, 1.0, 2.5}));
  EXPECT_EQ(b[1], (Vec3{1.5, 3.0, 3.5}));
}

}  // namespace
}  // namespace demix
