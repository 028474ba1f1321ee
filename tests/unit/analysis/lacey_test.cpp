// The Lacey index on constructed states: fully segregated (M = 0), a random
// labelling (E[M] = 1), an ordered mixture (every cell at the mean
// composition: M = (N - 1) / (N - N_c) > 1), and the cells it counts.
#include "demix/analysis/lacey.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

const Vec3 kBox{0.2, 0.4, 0.2};
constexpr double kSmall = 0.005, kLarge = 0.01;
const SizeClasses kClasses = SizeClasses::species(kSmall, kLarge);

/// 16 centres at random in each of the 4 x 8 x 4 cells of 0.05 m.
std::vector<Vec3> filled_cells(Rng& rng, std::size_t per_cell = 16) {
  std::vector<Vec3> x;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 4; ++i)
        for (std::size_t n = 0; n < per_cell; ++n)
          x.push_back({0.05 * (i + rng.uniform(0.01, 0.99)), 0.05 * (j + rng.uniform(0.01, 0.99)),
                       0.05 * (k + rng.uniform(0.01, 0.99))});
  return x;
}

TEST(Lacey, AutoCellHoldsSixteenParticlesAndTilesThePapersBox) {
  // The paper's uniform radii on [5, 15] mm: <r^3> = (r2^4 - r1^4) / (4 (r2 - r1)).
  std::vector<double> r;
  for (int i = 0; i < 100000; ++i)
    r.push_back(0.005 + 0.01 * (i + 0.5) / 100000);
  const double mean_r3 = (std::pow(0.015, 4) - std::pow(0.005, 4)) / (4 * 0.01);
  const double expected = std::cbrt(16 * (4.0 / 3.0 * M_PI * mean_r3) / 0.6);
  EXPECT_NEAR(auto_lacey_cell(r), expected, 1e-9 * expected);  // midpoint rule, 1e-10 relative
  EXPECT_NEAR(expected, 0.05187, 1e-5);
  const LaceyMeter m(kBox, auto_lacey_cell(r), 8);
  EXPECT_EQ(m.cells(), (std::array<std::size_t, 3>{4, 8, 4}));
  EXPECT_DOUBLE_EQ(m.cell_size().y, 0.05);
  EXPECT_THROW(auto_lacey_cell({}), std::invalid_argument);
  EXPECT_THROW(LaceyMeter(kBox, 0.0, 8), std::invalid_argument);
  EXPECT_THROW(LaceyMeter(kBox, 0.05, 0), std::invalid_argument);
  EXPECT_THROW(LaceyMeter(kBox, 1e-5, 8), std::invalid_argument);  // 8e12 cells
}

TEST(Lacey, FullySegregatedIsZero) {
  // The small spheres fill the bottom half of the cells, the large the top.
  Rng rng(3);
  const std::vector<Vec3> x = filled_cells(rng);
  std::vector<double> r;
  for (const Vec3& p : x)
    r.push_back(p.y < 0.2 ? kSmall : kLarge);
  LaceyMeter m(kBox, 0.05, 8);
  const LaceyResult l = m.measure(x, r, kClasses);
  EXPECT_EQ(l.cells, 128u);
  EXPECT_EQ(l.particles, 2048u);
  EXPECT_DOUBLE_EQ(l.p, 0.5);
  EXPECT_DOUBLE_EQ(l.sigma2, 0.25);  // every cell pure: σ² = σ0² = p (1 - p)
  EXPECT_NEAR(l.m, 0.0, 1e-14);
}

TEST(Lacey, ARandomLabellingIsOneOnAverage) {
  // 512 of the 2048 centres small (p = 1/4), chosen at random 400 times. For
  // a random labelling E[σ²] = σ_R² exactly, so E[M] = 1, within 4 standard
  // errors of the mean of 400 trials. M scatters by ~0.008 (σ² as a
  // chi-square of 127 degrees of freedom about σ_R² = σ0² / 16.1): the
  // standard error, ~4e-4, resolves a shift of M by 0.002.
  Rng rng(11);
  const std::vector<Vec3> x = filled_cells(rng);
  LaceyMeter m(kBox, 0.05, 8);
  std::vector<double> values;
  std::vector<std::size_t> order(x.size());
  for (int trial = 0; trial < 400; ++trial) {
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[rng.below(i)]);
    std::vector<double> r(x.size(), kLarge);
    for (std::size_t k = 0; k < 512; ++k)
      r[order[k]] = kSmall;
    const LaceyResult l = m.measure(x, r, kClasses);
    ASSERT_DOUBLE_EQ(l.p, 0.25);
    // σ_R² = p (1 - p) (N_c - 1) / (N - 1): Lacey's p (1 - p) / n with n = 16
    // and the finite-population factor (N - n) / (N - 1).
    ASSERT_DOUBLE_EQ(l.sigma_r2, 0.1875 / 16 * (2048 - 16) / 2047.0);
    values.push_back(l.m);
  }
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / 400;
  double var = 0.0;
  for (const double v : values)
    var += (v - mean) * (v - mean);
  const double se = std::sqrt(var / 399 / 400);
  EXPECT_GT(se, 0.0);
  EXPECT_NEAR(mean, 1.0, 4 * se) << "standard error " << se;
  EXPECT_LT(se, 6e-4);
}

TEST(Lacey, AnOrderedMixtureIsAboveOne) {
  // Every cell holds exactly 4 small and 12 large: σ² = 0 and
  // M = σ0² / (σ0² - σ_R²) = (N - 1) / (N - N_c).
  Rng rng(5);
  const std::vector<Vec3> x = filled_cells(rng);
  std::vector<double> r;
  for (std::size_t i = 0; i < x.size(); ++i)
    r.push_back(i % 16 < 4 ? kSmall : kLarge);
  LaceyMeter m(kBox, 0.05, 8);
  const LaceyResult l = m.measure(x, r, kClasses);
  EXPECT_NEAR(l.sigma2, 0.0, 1e-17);
  EXPECT_NEAR(l.m, 2047.0 / (2048 - 128), 1e-13);
}

TEST(Lacey, CountsOnlyCellsWithTheMinimumOccupancy) {
  // A full bottom layer of cells (16 each, alternately pure small and pure
  // large) and 7 stray large spheres in one upper cell: with a minimum of 8
  // the stray cell is not counted, with 7 it is.
  Rng rng(9);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 4; ++i)
      for (int n = 0; n < 16; ++n) {
        x.push_back({0.05 * (i + rng.uniform(0.01, 0.99)), 0.05 * rng.uniform(0.01, 0.99),
                     0.05 * (k + rng.uniform(0.01, 0.99))});
        r.push_back((i + k) % 2 ? kSmall : kLarge);
      }
  for (int n = 0; n < 7; ++n) {
    x.push_back({0.125, 0.325, 0.075});
    r.push_back(kLarge);
  }
  LaceyMeter eight(kBox, 0.05, 8);
  const LaceyResult a = eight.measure(x, r, kClasses);
  EXPECT_EQ(a.cells, 16u);
  EXPECT_EQ(a.particles, 256u);
  EXPECT_NEAR(a.m, 0.0, 1e-14);  // the counted cells are pure
  LaceyMeter seven(kBox, 0.05, 7);
  const LaceyResult b = seven.measure(x, r, kClasses);
  EXPECT_EQ(b.cells, 17u);
  EXPECT_EQ(b.particles, 263u);
  EXPECT_NEAR(b.m, 0.0, 1e-14);  // still every counted cell pure
  EXPECT_DOUBLE_EQ(b.p, 128.0 / 263);
}

TEST(Lacey, UndefinedWithoutClassesOrSecondSpeciesOrCells) {
  Rng rng(2);
  const std::vector<Vec3> x = filled_cells(rng);
  LaceyMeter m(kBox, 0.05, 8);
  const std::vector<double> same(x.size(), kSmall);
  EXPECT_TRUE(std::isnan(m.measure(x, same, SizeClasses::none()).m));
  EXPECT_TRUE(std::isnan(m.measure(x, same, kClasses).m));  // all small
  const std::vector<double> large(x.size(), kLarge);
  EXPECT_TRUE(std::isnan(m.measure(x, large, kClasses).m));  // none small
  // One cell counted: no variance to measure.
  const std::vector<Vec3> one(20, Vec3{0.01, 0.01, 0.01});
  std::vector<double> r(20, kLarge);
  r[0] = kSmall;
  const LaceyResult l = m.measure(one, r, kClasses);
  EXPECT_EQ(l.cells, 1u);
  EXPECT_TRUE(std::isnan(l.m));
  EXPECT_THROW(m.measure(one, std::vector<double>(3, kSmall), kClasses), std::invalid_argument);
}

TEST(Lacey, CentresOutsideTheBoxCountInTheNearestCell) {
  // Two cells of 8: one pure small, one pure large, but half of each just
  // outside the walls (pressed into them) or above an open top.
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int n = 0; n < 8; ++n) {
    x.push_back({n % 2 ? -1e-4 : 0.02, 0.02, 0.02});
    r.push_back(kSmall);
    x.push_back({0.18, n % 2 ? 0.45 : 0.38, n % 2 ? 0.2001 : 0.18});
    r.push_back(kLarge);
  }
  LaceyMeter m(kBox, 0.05, 8);
  const LaceyResult l = m.measure(x, r, kClasses);
  EXPECT_EQ(l.cells, 2u);
  EXPECT_NEAR(l.m, 0.0, 1e-14);
}

}  // namespace
}  // namespace demix
