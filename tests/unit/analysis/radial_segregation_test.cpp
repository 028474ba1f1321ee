// The radial segregation measure on constructed drums: a core of small
// spheres inside a ring of large ones, a tilted axis, equal spheres (no
// classes: only the mean over all), no particles.
#include "demix/analysis/radial_segregation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace demix {
namespace {

constexpr double kSmall = 0.003, kLarge = 0.006;
const SizeClasses kClasses = SizeClasses::species(kSmall, kLarge);

/// n centres on the circle of radius d about the axis (point p, direction
/// a; u, v unit vectors spanning the plane normal to a), at heights along a
/// from -0.02 to 0.02 m.
void ring(std::vector<Vec3>& x, std::vector<double>& r, const Vec3& p, const Vec3& a, const Vec3& u,
          const Vec3& v, double d, std::size_t n, double radius) {
  for (std::size_t k = 0; k < n; ++k) {
    const double phi = 2.0 * std::numbers::pi * double(k) / double(n);
    const double h = -0.02 + 0.04 * double(k) / double(n);
    x.push_back(p + u * (d * std::cos(phi)) + v * (d * std::sin(phi)) + a * h);
    r.push_back(radius);
  }
}

TEST(RadialSegregation, CoreOfSmallInARingOfLarge) {
  std::vector<Vec3> x;
  std::vector<double> r;
  const Vec3 p{0.11, 0.11, 0.0}, a{0, 0, 1};
  ring(x, r, p, a, {1, 0, 0}, {0, 1, 0}, 0.02, 30, kSmall);  // the core
  ring(x, r, p, a, {1, 0, 0}, {0, 1, 0}, 0.08, 10, kLarge);  // the ring
  const RadialSegregation s = radial_segregation(x, r, kClasses, Axis{p, a});
  EXPECT_NEAR(s.r_small, 0.02, 1e-15);
  EXPECT_NEAR(s.r_large, 0.08, 1e-15);
  EXPECT_NEAR(s.r_all, (30 * 0.02 + 10 * 0.08) / 40.0, 1e-15);  // a number mean
}

TEST(RadialSegregation, DistanceIsPerpendicularToATiltedAxis) {
  std::vector<Vec3> x;
  std::vector<double> r;
  const double c = 1.0 / std::sqrt(2.0);
  const Vec3 p{0.1, 0.2, 0.3}, a{c, c, 0}, u{c, -c, 0}, v{0, 0, 1};
  ring(x, r, p, a, u, v, 0.05, 12, kSmall);
  ring(x, r, p, a, u, v, 0.07, 12, kLarge);
  const RadialSegregation s = radial_segregation(x, r, kClasses, Axis{p, a});
  EXPECT_NEAR(s.r_small, 0.05, 1e-15);
  EXPECT_NEAR(s.r_large, 0.07, 1e-15);
}

TEST(RadialSegregation, EqualSpheresHaveOnlyTheMeanAndNoneHaveNothing) {
  std::vector<Vec3> x;
  std::vector<double> r;
  ring(x, r, {}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, 0.04, 8, 0.005);
  const RadialSegregation s = radial_segregation(x, r, SizeClasses{}, Axis{{}, {0, 0, 1}});
  EXPECT_TRUE(std::isnan(s.r_small));
  EXPECT_TRUE(std::isnan(s.r_large));
  EXPECT_NEAR(s.r_all, 0.04, 1e-15);
  const RadialSegregation none = radial_segregation({}, {}, kClasses, Axis{{}, {0, 0, 1}});
  EXPECT_TRUE(std::isnan(none.r_all));
  EXPECT_TRUE(std::isnan(none.r_small));
  EXPECT_THROW(radial_segregation(x, std::vector<double>(3, 0.005), kClasses, Axis{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace demix
