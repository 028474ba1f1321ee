// The centre-of-mass segregation index on constructed states: layered beds
// (S_y = 1, or -1 upside down), an ordered mixture (0), random labels (0 on
// average), a middle class that lies between the two.
#include "demix/analysis/segregation_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

constexpr double kH = 0.3;  // bed height, m

struct Bed {
  std::vector<Vec3> x;
  std::vector<double> r;
  /// n centres of radius `radius` evenly in the layer y in [lo, hi] (the
  /// midpoints of n equal steps), on a symmetric x-z pattern about the box's
  /// axis, so that every layer's centre of mass is (0.1, (lo + hi) / 2, 0.1).
  void layer(std::size_t n, double radius, double lo, double hi) {
    for (std::size_t k = 0; k < n; ++k) {
      const double s = (k % 4 < 2 ? 0.05 : -0.05), t = (k % 2 ? 0.05 : -0.05);
      x.push_back({0.1 + s, lo + (hi - lo) * (double(k) + 0.5) / double(n), 0.1 + t});
      r.push_back(radius);
    }
  }
};

// Volumes: 800 small spheres of 5 mm and 100 large of 10 mm: the same mass
// (800 * 125 = 100 * 1000), f_small = f_large = 1/2.
constexpr double kSmall = 0.005, kLarge = 0.01;
const SizeClasses kClasses = SizeClasses::species(kSmall, kLarge);

TEST(SegregationIndex, LayeredBedIsOneAndUpsideDownMinusOne) {
  Bed bed;
  bed.layer(800, kSmall, 0.0, 0.15);  // small: the bottom half of the mass
  bed.layer(100, kLarge, 0.15, 0.3);  // large: the top half
  const ComSegregation s = com_segregation(bed.x, bed.r, kClasses, kH);
  EXPECT_NEAR(s.length, 0.15, 1e-15);  // H (1 - (1/2 + 1/2) / 2)
  EXPECT_NEAR(s.com_small.y, 0.075, 1e-12);
  EXPECT_NEAR(s.com_large.y, 0.225, 1e-12);
  EXPECT_NEAR(s.s_y, 1.0, 1e-12);
  EXPECT_NEAR(s.s_com, 1.0, 1e-12);  // the centres differ only in y

  Bed flipped;
  flipped.layer(800, kSmall, 0.15, 0.3);
  flipped.layer(100, kLarge, 0.0, 0.15);
  const ComSegregation f = com_segregation(flipped.x, flipped.r, kClasses, kH);
  EXPECT_NEAR(f.s_y, -1.0, 1e-12);
  EXPECT_NEAR(f.s_com, 1.0, 1e-12);
}

TEST(SegregationIndex, AMiddleClassSitsBetweenTheLayers) {
  // 5, 7 and 10 mm, about a third of the mass each, in three layers whose
  // thicknesses are their shares of the mass: the middle class lengthens
  // nothing but the bed, and the layered bed is still 1.
  const double r7 = 0.007, m7 = r7 * r7 * r7, m5 = 125e-9, m10 = 1e-6;
  const std::size_t n5 = 800, n7 = 292, n10 = 100;  // n7 m7 ~ n10 m10
  const double total = n5 * m5 + n7 * m7 + n10 * m10;
  const double lo = kH * n5 * m5 / total, hi = kH * (n5 * m5 + n7 * m7) / total;
  Bed exact;
  exact.layer(n5, kSmall, 0.0, lo);
  exact.layer(n7, r7, lo, hi);
  exact.layer(n10, kLarge, hi, kH);
  const SizeClasses c = SizeClasses::species(kSmall, kLarge);
  const ComSegregation s = com_segregation(exact.x, exact.r, c, kH);
  EXPECT_NEAR(s.s_y, 1.0, 1e-12);
  EXPECT_NEAR(s.length, kH * (1 - 0.5 * (n5 * m5 + n10 * m10) / total), 1e-15);
}

TEST(SegregationIndex, OrderedMixtureIsZero) {
  // Both classes spread evenly over the whole height: the same centre.
  Bed bed;
  bed.layer(800, kSmall, 0.0, kH);
  bed.layer(100, kLarge, 0.0, kH);
  const ComSegregation s = com_segregation(bed.x, bed.r, kClasses, kH);
  EXPECT_NEAR(s.s_y, 0.0, 1e-12);
  EXPECT_NEAR(s.s_com, 0.0, 1e-12);
}

TEST(SegregationIndex, RandomLabelsAverageToZero) {
  // 900 centres at random in the bed; 800 labels small, 100 large, drawn at
  // random 300 times: S_y has mean 0 (within 4 standard errors) and S_com is
  // small: the distance of two random means, ~0.1 of a layered bed's.
  Rng rng(17);
  std::vector<Vec3> x;
  for (int i = 0; i < 900; ++i)
    x.push_back({rng.uniform(0, 0.2), rng.uniform(0, kH), rng.uniform(0, 0.2)});
  double sum = 0.0, sum2 = 0.0, com = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> r(900, kSmall);
    for (int k = 0; k < 100;) {
      const std::size_t i = rng.below(900);
      if (r[i] == kSmall) r[i] = kLarge, ++k;
    }
    const ComSegregation s = com_segregation(x, r, kClasses, kH);
    sum += s.s_y;
    sum2 += s.s_y * s.s_y;
    com += s.s_com;
  }
  const double mean = sum / 300, sd = std::sqrt(sum2 / 300 - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * sd / std::sqrt(300.0));
  EXPECT_LT(com / 300, 0.15);
  EXPECT_GT(com / 300, 0.0);
}

TEST(SegregationIndex, UndefinedWithoutTwoClassesOrBed) {
  Bed bed;
  bed.layer(10, kSmall, 0.0, 0.1);
  EXPECT_TRUE(std::isnan(com_segregation(bed.x, bed.r, kClasses, kH).s_y));  // no large
  bed.layer(10, kLarge, 0.1, 0.2);
  EXPECT_TRUE(std::isnan(com_segregation(bed.x, bed.r, SizeClasses::none(), kH).s_y));
  EXPECT_TRUE(std::isnan(com_segregation(bed.x, bed.r, kClasses, std::nan("")).s_com));
  EXPECT_TRUE(std::isfinite(com_segregation(bed.x, bed.r, kClasses, kH).s_com));
  EXPECT_THROW(com_segregation(bed.x, std::vector<double>(3, kSmall), kClasses, kH),
               std::invalid_argument);
}

}  // namespace
}  // namespace demix
