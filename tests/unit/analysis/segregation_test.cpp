// Tests of <y>, H_PB and <Y> (Eqs. 10-11).
#include "demix/analysis/segregation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace demix {
namespace {

struct Bed {
  std::vector<Vec3> x;
  std::vector<double> r;
  void add(double x_, double y_, double z_, double r_) {
    x.push_back({x_, y_, z_});
    r.push_back(r_);
  }
};

TEST(Segregation, PaperBoxHasSevenBySevenColumns) {
  SegregationMeter m(SegregationParams{});  // 0.2 m box, r_max = 0.015 m: round(6.67) = 7
  EXPECT_EQ(m.columns_x(), 7);
  EXPECT_EQ(m.columns_z(), 7);
  SegregationParams p;
  p.box_x = 0.3;  // round(10) = 10
  p.columns_z = 3;
  SegregationMeter m2(p);
  EXPECT_EQ(m2.columns_x(), 10);
  EXPECT_EQ(m2.columns_z(), 3);
}

TEST(Segregation, LayeredPacking) {
  // The paper's box (7 x 7 columns of width w = 0.2/7 m). In every column but
  // (0, 0), which stays empty, a small sphere (r = 0.006) at y = 0.006 and a
  // large one (r = 0.014) on it at y = 0.026: top 0.040. In the 24 of those
  // columns with i + k even a medium sphere (r = 0.010, in neither class) at
  // y = 0.050: top 0.060.
  //   <y_small> = 0.006, <y_large> = 0.026,
  //   <y_all>  = (48 * 0.006 + 48 * 0.026 + 24 * 0.050) / 120 = 2.736 / 120 = 0.0228,
  //   H_PB     = (24 * 0.060 + 24 * 0.040) / 48 = 0.050 (48 occupied columns),
  //   <Y>      = 0.12, 0.52, 0.456.
  const double w = 0.2 / 7;
  Bed bed;
  for (int i = 0; i < 7; ++i)
    for (int k = 0; k < 7; ++k) {
      if (i == 0 && k == 0) continue;
      const double cx = (i + 0.5) * w, cz = (k + 0.5) * w;
      bed.add(cx, 0.006, cz, 0.006);
      bed.add(cx + 0.001, 0.026, cz - 0.001, 0.014);  // off-centre, same column
      if ((i + k) % 2 == 0) bed.add(cx - 0.002, 0.050, cz, 0.010);
    }
  SegregationMeter m(SegregationParams{});
  const SegregationResult r = m.measure(bed.x, bed.r);
  EXPECT_EQ(r.n_small, 48u);
  EXPECT_EQ(r.n_large, 48u);
  EXPECT_EQ(r.n_all, 120u);
  EXPECT_EQ(r.columns_occupied, 48);
  // Round-off: sums of at most 120 terms, relative error < 120 eps = 2.7e-14.
  const double tol = 1e-13;
  EXPECT_NEAR(r.y_small, 0.006, tol * 0.006);
  EXPECT_NEAR(r.y_large, 0.026, tol * 0.026);
  EXPECT_NEAR(r.y_all, 0.0228, tol * 0.0228);
  EXPECT_NEAR(r.h_pb, 0.050, tol * 0.050);
  EXPECT_NEAR(r.Y_small, 0.12, tol * 0.12);
  EXPECT_NEAR(r.Y_large, 0.52, tol * 0.52);
  EXPECT_NEAR(r.Y_all, 0.456, tol * 0.456);
}

TEST(Segregation, ClassBoundsAreInclusive) {
  // [0.005, 0.007] and [0.013, 0.015], bounds included (Eq. 10's r1 <= r <= r2).
  Bed bed;
  bed.add(0.1, 1.0, 0.1, 0.005);
  bed.add(0.1, 2.0, 0.1, 0.007);
  bed.add(0.1, 40.0, 0.1, 0.00701);  // neither
  bed.add(0.1, 80.0, 0.1, 0.01299);  // neither
  bed.add(0.1, 3.0, 0.1, 0.013);
  bed.add(0.1, 5.0, 0.1, 0.015);
  SegregationMeter m(SegregationParams{});
  const SegregationResult r = m.measure(bed.x, bed.r);
  EXPECT_EQ(r.n_small, 2u);
  EXPECT_EQ(r.n_large, 2u);
  EXPECT_EQ(r.y_small, 1.5);
  EXPECT_EQ(r.y_large, 4.0);
}

TEST(Segregation, CentresOutsideTheBoxCountInEdgeColumns) {
  // x = -0.001 lies in column 0, x = 0.2005 in column 6; H_PB is the mean of
  // the two tops: ((0.01 + 0.01) + (0.03 + 0.01)) / 2 = 0.03.
  Bed bed;
  bed.add(-0.001, 0.01, 0.1, 0.01);
  bed.add(0.2005, 0.03, 0.1, 0.01);
  bed.add(0.001, 0.005, 0.1, 0.01);  // below the first, same column
  SegregationMeter m(SegregationParams{});
  const SegregationResult r = m.measure(bed.x, bed.r);
  EXPECT_EQ(r.columns_occupied, 2);
  EXPECT_NEAR(r.h_pb, 0.03, 1e-17);
}

TEST(Segregation, EmptyClassesAreNaN) {
  Bed bed;
  bed.add(0.1, 0.02, 0.1, 0.010);
  SegregationMeter m(SegregationParams{});
  const SegregationResult r = m.measure(bed.x, bed.r);
  EXPECT_TRUE(std::isnan(r.y_small));
  EXPECT_TRUE(std::isnan(r.Y_large));
  EXPECT_EQ(r.y_all, 0.02);
  EXPECT_DOUBLE_EQ(r.h_pb, 0.02 + 0.010);
  const SegregationResult none = m.measure({}, {});
  EXPECT_TRUE(std::isnan(none.h_pb));
  EXPECT_EQ(none.columns_occupied, 0);
}

TEST(Segregation, EqualSpheresHaveNoClassesButABedAndAMeanHeight) {
  // One radius: no small or large particles (NaN), the rest measured as ever.
  SegregationParams p;
  p.r_max = 0.01;
  p.classes = SizeClasses::none();
  SegregationMeter m(p);  // round(0.2 / 0.02) = 10 columns
  EXPECT_EQ(m.columns_x(), 10);
  Bed bed;
  bed.add(0.01, 0.01, 0.01, 0.01);
  bed.add(0.01, 0.03, 0.01, 0.01);  // on the first: top 0.04
  bed.add(0.15, 0.01, 0.15, 0.01);  // another column: top 0.02
  const SegregationResult r = m.measure(bed.x, bed.r);
  EXPECT_EQ(r.n_small, 0u);
  EXPECT_EQ(r.n_large, 0u);
  EXPECT_TRUE(std::isnan(r.y_small) && std::isnan(r.y_large));
  EXPECT_TRUE(std::isnan(r.Y_small) && std::isnan(r.Y_large));
  EXPECT_DOUBLE_EQ(r.y_all, 0.05 / 3);
  EXPECT_EQ(r.columns_occupied, 2);
  EXPECT_DOUBLE_EQ(r.h_pb, 0.03);
  EXPECT_DOUBLE_EQ(r.Y_all, (0.05 / 3) / 0.03);
}

TEST(Segregation, SpeciesClassesTakeExactlyTheirRadius) {
  // A ternary mixture 5, 6 and 15 mm, classes by species: the 6 mm spheres
  // are in neither class (the paper's 20 % rule would call them small).
  SegregationParams p;
  p.classes = SizeClasses::species(0.005, 0.015);
  SegregationMeter m(p);
  Bed bed;
  bed.add(0.1, 1.0, 0.1, 0.005);
  bed.add(0.1, 3.0, 0.1, 0.005);
  bed.add(0.1, 50.0, 0.1, 0.006);
  bed.add(0.1, 7.0, 0.1, 0.015);
  const SegregationResult r = m.measure(bed.x, bed.r);
  EXPECT_EQ(r.n_small, 2u);
  EXPECT_EQ(r.n_large, 1u);
  EXPECT_EQ(r.y_small, 2.0);
  EXPECT_EQ(r.y_large, 7.0);
}

TEST(Segregation, BadInput) {
  SegregationParams p;
  p.r_max = 0;
  EXPECT_THROW(SegregationMeter{p}, std::invalid_argument);
  p = {};
  p.box_x = 0;
  EXPECT_THROW(SegregationMeter{p}, std::invalid_argument);
  p = {};
  p.columns_z = -1;
  EXPECT_THROW(SegregationMeter{p}, std::invalid_argument);
  SegregationMeter m(SegregationParams{});
  const std::vector<Vec3> x(2);
  const std::vector<double> r(1, 0.01);
  EXPECT_THROW(m.measure(x, r), std::invalid_argument);
}

}  // namespace
}  // namespace demix
