// Tests of the time-averaged velocity fields (Fig. 4).
#include "demix/analysis/velocity_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

const Vec3 kBox{0.2, 0.4, 0.2};

TEST(VelocityField, GridOfTheBox) {
  const VelocityFieldAccumulator acc(kBox, 0.01);
  EXPECT_EQ(acc.n[0], 20u);  // 0.2 / 0.01 = 20.000000000000004 is still 20 cells
  EXPECT_EQ(acc.n[1], 40u);
  EXPECT_EQ(acc.n[2], 20u);
  EXPECT_EQ(acc.field(FieldPlane::kXY).n_a, 20u);
  EXPECT_EQ(acc.field(FieldPlane::kXY).n_b, 40u);
  EXPECT_EQ(acc.field(FieldPlane::kXZ).n_b, 20u);
  EXPECT_EQ(acc.field(FieldPlane::kYZ).n_a, 40u);
  EXPECT_EQ(VelocityFieldAccumulator({0.205, 0.4, 0.2}, 0.01).n[0], 21u);  // last cell cut
  EXPECT_DOUBLE_EQ(acc.cell_centre(3), 0.035);
  EXPECT_THROW(VelocityFieldAccumulator({0.2, 0, 0.2}, 0.01), std::invalid_argument);
  EXPECT_THROW(VelocityFieldAccumulator(kBox, 0.0), std::invalid_argument);
}

TEST(VelocityField, LinearFlowAveragesToItsValueAtTheCellCentre) {
  // A linear flow v = s A (x - c), c the box centre: a solid-body rotation about
  // z plus a shear v_z ~ x and a shear v_x ~ z (so each plane sees two nonzero
  // components). Every cell (i, j, k) of the 20 x 40 x 20 grid holds two
  // particles at its centre +- d (|d_k| <= 0.004 m < half a cell), in each of
  // two samples with s = 1 and s = 3. So in a plane cell the particles' mean
  // position is the cell centre in the plane and c in the transverse direction
  // (the 20 or 40 transverse cell centres are symmetric about c), and the mean
  // velocity is 2 A (centre - c), the transverse term dropping out.
  // Round-off: sums of at most 160 terms: ~1e-13 of the largest speed; a wrong
  // cell changes a mean by ~0.01 |A| ~ 1e-3 of it.
  const double w = 0.5, g = 0.3, e = -0.2;  // 1/s
  auto flow = [&](const Vec3& p, double s) {
    const Vec3 d = p - kBox * 0.5;
    return Vec3{-w * d.y + e * d.z, w * d.x, g * d.x} * s;
  };
  VelocityFieldAccumulator acc(kBox, 0.01);
  Rng rng(5);
  for (const double s : {1.0, 3.0}) {
    std::vector<Vec3> x, v;
    for (std::size_t i = 0; i < 20; ++i)
      for (std::size_t j = 0; j < 40; ++j)
        for (std::size_t k = 0; k < 20; ++k) {
          const Vec3 centre{acc.cell_centre(i), acc.cell_centre(j), acc.cell_centre(k)};
          const Vec3 d{rng.uniform(-0.004, 0.004), rng.uniform(-0.004, 0.004),
                       rng.uniform(-0.004, 0.004)};
          for (const Vec3& p : {centre + d, centre - d}) {
            x.push_back(p);
            v.push_back(flow(p, s));
          }
        }
    acc.add(x, v);
  }
  EXPECT_EQ(acc.samples, 2u);
  const double vmax = 2 * (w * 0.2 + std::abs(e) * 0.1);
  const double tol = 1e-12 * vmax;
  for (const FieldPlane plane : {FieldPlane::kXY, FieldPlane::kXZ, FieldPlane::kYZ}) {
    const auto ax = plane_axes(plane);
    const int transverse = 3 - ax[0] - ax[1];
    const PlaneField& f = acc.field(plane);
    for (std::size_t a = 0; a < f.n_a; ++a)
      for (std::size_t b = 0; b < f.n_b; ++b) {
        Vec3 at = kBox * 0.5;  // transverse coordinate: the box centre
        at[ax[0]] = acc.cell_centre(a);
        at[ax[1]] = acc.cell_centre(b);
        const Vec3 expected = flow(at, 2);
        const auto m = f.mean(a, b);
        EXPECT_NEAR(m[0], expected[ax[0]], tol);
        EXPECT_NEAR(m[1], expected[ax[1]], tol);
        // 2 samples x 2 particles x the transverse cells.
        EXPECT_EQ(f.count[f.index(a, b)], 4 * acc.n[transverse]);
      }
  }
}

TEST(VelocityField, OutsideParticlesAreIgnoredAndEmptyCellsAreZero) {
  VelocityFieldAccumulator acc(kBox, 0.01);
  const std::vector<Vec3> x = {{0.05, 0.45, 0.05},   // above the box
                               {-1e-9, 0.05, 0.05},  // just left of it
                               {0.2, 0.4, 0.2},      // on the far corner: last cell
                               {0.015, 0.025, 0.035}};
  const std::vector<Vec3> v = {{9, 9, 9}, {9, 9, 9}, {1, 2, 3}, {4, 5, 6}};
  acc.add(x, v);
  const PlaneField& xy = acc.field(FieldPlane::kXY);
  std::uint64_t total = 0;
  for (const auto c : xy.count)
    total += c;
  EXPECT_EQ(total, 2u);
  EXPECT_EQ(xy.count[xy.index(19, 39)], 1u);
  EXPECT_EQ(xy.mean(19, 39)[1], 2.0);
  EXPECT_EQ(xy.mean(1, 2)[0], 4.0);
  EXPECT_EQ(acc.field(FieldPlane::kYZ).mean(2, 3)[1], 6.0);
  EXPECT_EQ(xy.mean(5, 5)[0], 0.0);  // empty
  EXPECT_EQ(xy.mean(5, 5)[1], 0.0);
  EXPECT_THROW(acc.add(x, std::span(v).first(2)), std::invalid_argument);
}

TEST(VelocityField, TheThreeConventionsOfACellSweptByABar) {
  // One x-y cell over 4 samples: in the first two a small (r = 1) and a large
  // (r = 2) sphere move with the bar at 0.01 m/s and 0.004 m/s; in the last
  // two the bar fills the cell (no particle). The conditional mean is that
  // of the particle-samples, the coarse-grained one weighs them by r^3, the
  // time mean counts the empty samples as at rest (half the time occupied).
  VelocityFieldAccumulator acc(kBox, 0.01);
  const std::vector<Vec3> x = {{0.075, 0.045, 0.05}, {0.071, 0.041, 0.15}};
  const std::vector<Vec3> v = {{0.01, 0.0, 0.0}, {0.004, -0.002, 0.0}};
  const std::vector<double> r = {1.0, 2.0};
  for (int s = 0; s < 2; ++s)
    acc.add(x, v, r);
  for (int s = 0; s < 2; ++s)
    acc.add({}, {}, {});
  const PlaneField& f = acc.field(FieldPlane::kXY);
  const std::size_t a = 7, b = 4;
  EXPECT_EQ(f.count[f.index(a, b)], 4u);
  EXPECT_EQ(f.occupied[f.index(a, b)], 2u);
  EXPECT_DOUBLE_EQ(f.mean(a, b)[0], 0.007);
  EXPECT_DOUBLE_EQ(f.mean(a, b)[1], -0.001);
  EXPECT_DOUBLE_EQ(f.coarse_grained(a, b)[0], (0.01 + 8 * 0.004) / 9);
  EXPECT_DOUBLE_EQ(f.coarse_grained(a, b)[1], 8 * -0.002 / 9);
  EXPECT_DOUBLE_EQ(f.time_mean(a, b, acc.samples)[0], 0.007 / 2);
  EXPECT_DOUBLE_EQ(f.time_mean(a, b, acc.samples)[1], -0.001 / 2);
  // Equal weights without radii: the coarse-grained field is the conditional one.
  VelocityFieldAccumulator equal(kBox, 0.01);
  equal.add(x, v);
  EXPECT_DOUBLE_EQ(equal.field(FieldPlane::kXY).coarse_grained(a, b)[0], 0.007);
  EXPECT_THROW(acc.add(x, v, std::span(r).first(1)), std::invalid_argument);
  const PlaneField& e = acc.field(FieldPlane::kXZ);
  EXPECT_EQ(e.coarse_grained(0, 0)[0], 0.0);  // empty
  EXPECT_EQ(e.time_mean(0, 0, acc.samples)[0], 0.0);
}

}  // namespace
}  // namespace demix
