// The coordination number and the solid fraction on constructed states:
// lattices (simple cubic and FCC, whose numbers are known exactly), single
// spheres cut by the control volume, a random gas, a bed too thin to measure.
#include "demix/analysis/packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "../engine/engine_fixture.hpp"
#include "demix/core/rng.hpp"

namespace demix {
namespace {

constexpr double kPi = std::numbers::pi;

double sphere(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

TEST(Coordination, IsTwiceThePairsAndTheWallContactsPerParticle) {
  const Coordination z = coordination(1000, 2500, 300);
  EXPECT_DOUBLE_EQ(z.pp, 5.0);
  EXPECT_DOUBLE_EQ(z.pw, 0.3);
  EXPECT_TRUE(std::isnan(coordination(0, 0, 0).pp));
}

TEST(Coordination, OfACompressedSimpleCubicLatticeInABox) {
  // n^3 spheres on a simple cubic lattice of spacing 2 r (1 - 1e-3), the six
  // walls of the box pressing the outer layers by the same amount: the force
  // pass sees 3 n^2 (n - 1) pair contacts (Z_pp = 6 (n - 1) / n) and 6 n^2
  // wall contacts (Z_pw = 6 / n). Counts: exact.
  const int n = 6;
  const double r = 0.01, a = 2 * r * (1 - 1e-3);
  Particles p;
  std::int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        p.add(++id, r, 700.0, Vec3{i * a, j * a, k * a} + Vec3{1, 1, 1} * (r - 1e-5));
  const double side = (n - 1) * a + 2 * (r - 1e-5);
  const std::vector<Plane> walls = {
      {{0, 0, 0}, {1, 0, 0}},     {{side, 0, 0}, {-1, 0, 0}}, {{0, 0, 0}, {0, 1, 0}},
      {{0, side, 0}, {0, -1, 0}}, {{0, 0, 0}, {0, 0, 1}},     {{0, 0, side}, {0, 0, -1}},
  };
  const Simulation sim(std::move(p), WallSet(walls, {}), test::busy_config());
  const ForceStats& f = sim.last_forces();
  EXPECT_EQ(f.pair_contacts, std::uint64_t(3 * n * n * (n - 1)));
  EXPECT_EQ(f.wall_contacts, std::uint64_t(6 * n * n));
  const Coordination z = coordination(std::size_t(n * n * n), f.pair_contacts, f.wall_contacts);
  EXPECT_DOUBLE_EQ(z.pp, 6.0 * (n - 1) / n);
  EXPECT_DOUBLE_EQ(z.pw, 6.0 / n);
}

TEST(SolidFraction, SphereCutByTheBoxIsExactForOneAxisAndAtEdgesAndCorners) {
  const AxisBox b{{0, 0, 0}, {1, 1, 1}};
  const double r = 0.1;
  EXPECT_DOUBLE_EQ(sphere_volume_in_box({0.5, 0.5, 0.5}, r, b), sphere(r));
  // Centre at height h above the face y = 0: the sphere minus a cap of height r - h.
  for (const double h : {-0.09, -0.03, 0.0, 0.04, 0.07}) {
    const double cap = kPi * (r - h) * (r - h) * (3 * r - (r - h)) / 3;
    EXPECT_NEAR(sphere_volume_in_box({0.5, h, 0.5}, r, b), sphere(r) - cap, 1e-15) << h;
  }
  // Cut by two opposite faces (a slab thinner than the sphere): both caps go.
  const AxisBox slab{{0, 0, 0}, {1, 0.1, 1}};
  const double c = 0.05, cap = kPi * 0.05 * 0.05 * (3 * r - 0.05) / 3;
  EXPECT_NEAR(sphere_volume_in_box({0.5, c, 0.5}, r, slab), sphere(r) - 2 * cap, 1e-15);
  EXPECT_NEAR(sphere_volume_in_box({0.0, 0.5, 0.0}, r, b), sphere(r) / 4, 1e-15);  // an edge
  EXPECT_NEAR(sphere_volume_in_box({1.0, 0.0, 1.0}, r, b), sphere(r) / 8, 1e-15);  // a corner
  EXPECT_EQ(sphere_volume_in_box({0.5, 1.2, 0.5}, r, b), 0.0);
}

TEST(SolidFraction, OfLatticesIsTheirPackingFraction) {
  // Simple cubic of touching spheres, the volume's faces on the planes half
  // way between lattice planes (tangent to the spheres): pi / 6.
  const double r = 0.005, a = 2 * r;
  std::vector<Vec3> x;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i)
        x.push_back({i * a, j * a, k * a});
  const std::vector<double> radius(x.size(), r);
  const AxisBox v{{1.5 * a, 2.5 * a, 0.5 * a}, {7.5 * a, 8.5 * a, 6.5 * a}};
  EXPECT_NEAR(solid_fraction(x, radius, v), kPi / 6, 1e-13);

  // FCC of touching spheres (r = a / (2 sqrt 2)), the volume a block of whole
  // unit cells from lattice points: the spheres it cuts lie on its faces,
  // edges and corners with their centres there: pi / (3 sqrt 2).
  const double c = 0.02, rf = c / (2 * std::sqrt(2.0));
  std::vector<Vec3> f;
  for (int k = -1; k < 8; ++k)
    for (int j = -1; j < 8; ++j)
      for (int i = -1; i < 8; ++i)
        for (const Vec3 b :
             {Vec3{0, 0, 0}, Vec3{0.5, 0.5, 0}, Vec3{0.5, 0, 0.5}, Vec3{0, 0.5, 0.5}})
          f.push_back((Vec3{double(i), double(j), double(k)} + b) * c);
  const std::vector<double> rf_all(f.size(), rf);
  const AxisBox cells{{c, 2 * c, 0}, {5 * c, 6 * c, 3 * c}};
  EXPECT_NEAR(solid_fraction(f, rf_all, cells), kPi / (3 * std::sqrt(2.0)), 1e-13);
}

TEST(SolidFraction, OfARandomGasIsItsMeanDensity) {
  // 20000 spheres of 1 mm at random (overlaps allowed) in a 0.1 m cube: in a
  // volume well inside, E[phi] = N V_s / L^3 = 0.0838; the spread of the
  // count in the volume (binomial) is 0.7 % of it.
  Rng rng(4);
  std::vector<Vec3> x;
  for (int i = 0; i < 20000; ++i)
    x.push_back({rng.uniform(0, 0.1), rng.uniform(0, 0.1), rng.uniform(0, 0.1)});
  const std::vector<double> r(x.size(), 0.001);
  const double expected = 20000 * sphere(0.001) / 1e-3;
  const AxisBox v{{0.01, 0.01, 0.01}, {0.09, 0.09, 0.09}};
  const double p = v.volume() / 1e-3, sd = expected * std::sqrt((1 - p) / (20000 * p));
  EXPECT_NEAR(solid_fraction(x, r, v), expected, 4 * sd) << "sd " << sd;
}

TEST(SolidFraction, ControlVolumeOfTheBed) {
  const Vec3 box{0.2, 0.4, 0.2};
  const AxisBox v = bed_control_volume(box, 0.38, 0.05, 0.015);
  EXPECT_DOUBLE_EQ(v.lo.x, 0.015);
  EXPECT_DOUBLE_EQ(v.lo.y, 0.065);
  EXPECT_DOUBLE_EQ(v.hi.y, 0.365);
  EXPECT_DOUBLE_EQ(v.hi.z, 0.185);
  EXPECT_DOUBLE_EQ(bed_control_volume(box, 0.38, -1.0, 0.015).lo.y, 0.015);  // floor >= 0
  // A bed thinner than two layers above the bodies: nothing to measure.
  const AxisBox thin = bed_control_volume(box, 0.07, 0.05, 0.015);
  EXPECT_TRUE(thin.empty());
  const std::vector<Vec3> x = {{0.1, 0.06, 0.1}};
  const std::vector<double> r = {0.01};
  EXPECT_TRUE(std::isnan(solid_fraction(x, r, thin)));
  EXPECT_TRUE(std::isnan(solid_fraction(x, r, bed_control_volume(box, std::nan(""), 0, 0.015))));
  EXPECT_THROW(solid_fraction(x, std::vector<double>(2, 0.01), v), std::invalid_argument);
}

}  // namespace
}  // namespace demix
