// parallel/decomposition: Zoltan's RCB splits the points into equal counts
// (or equal weights) across the longest side, every point's owner is the subdomain whose box
// holds it, and near() finds exactly the subdomains within reach. Each rank
// runs these on its own (MPI_COMM_SELF).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "demix/parallel/decomposition.hpp"

namespace demix::parallel {
namespace {

/// A lattice of nx × ny × nz points, one per cell of side 0.1 m from the
/// origin, at the cells' centres.
std::vector<Vec3> lattice(int nx, int ny, int nz) {
  std::vector<Vec3> pts;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        pts.push_back({0.1 * (i + 0.5), 0.1 * (j + 0.5), 0.1 * (k + 0.5)});
  return pts;
}

/// The axes (0 x, 1 y, 2 z) along which subdomain `part` has a bounded side.
std::vector<int> cut_axes(const Decomposition& d, int part) {
  Vec3 lo, hi;
  d.box(part, lo, hi);
  std::vector<int> axes;
  for (int k = 0; k < 3; ++k)
    if (lo[k] > -1e300 || hi[k] < 1e300) axes.push_back(k);
  return axes;
}

/// Whether x is in the box [lo, hi] (on its sides too), or strictly inside.
bool inside(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  for (int k = 0; k < 3; ++k)
    if (x[k] < lo[k] || x[k] > hi[k]) return false;
  return true;
}
bool strictly_inside(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  for (int k = 0; k < 3; ++k)
    if (x[k] <= lo[k] || x[k] >= hi[k]) return false;
  return true;
}

TEST(Decomposition, RcbCutsTheLongestSideIntoEqualCounts) {
  // 1 × 2 × 1 m: one cut across y, at the median (between the 10th and 11th
  // planes of points), 1 000 points on each side.
  const std::vector<Vec3> pts = lattice(10, 20, 10);
  Decomposition d(MPI_COMM_SELF, 2);
  d.balance(pts);
  std::vector<int> count(2, 0);
  for (const Vec3& x : pts)
    ++count[std::size_t(d.owner(x))];
  EXPECT_EQ(count, (std::vector<int>{1000, 1000}));
  EXPECT_EQ(cut_axes(d, 0), std::vector<int>{1});
  EXPECT_EQ(cut_axes(d, 1), std::vector<int>{1});
  Vec3 lo, hi;
  d.box(0, lo, hi);
  EXPECT_GE(hi.y, 0.95);
  EXPECT_LE(hi.y, 1.05);
}

TEST(Decomposition, WeightedCutsBalanceTheWeight) {
  // The 1 × 2 × 1 m lattice, each point raised by a few µm so that no two
  // share a y (a cut through points of one y could not be told apart by
  // owner()). The points below y = 0.5 m (500) weigh 3, the others 1: half
  // the weight (1 500) lies below y = 0.5 m, and the cut moves there from
  // the median y = 1 m, within RCB's tolerance (1 %).
  std::vector<Vec3> pts = lattice(10, 20, 10);
  for (std::size_t n = 0; n < pts.size(); ++n)
    pts[n].y += 1e-6 * double(n % 100);
  std::vector<float> weights;
  for (const Vec3& x : pts)
    weights.push_back(x.y < 0.5 ? 3.0f : 1.0f);
  Decomposition d(MPI_COMM_SELF, 2);
  d.balance(pts, &weights);
  double below = 0.0;
  for (std::size_t n = 0; n < pts.size(); ++n)
    if (d.owner(pts[n]) == 0) below += weights[n];
  EXPECT_NEAR(below, 1500.0, 15.0);
  Vec3 lo, hi;
  d.box(0, lo, hi);
  EXPECT_GE(hi.y, 0.45);
  EXPECT_LE(hi.y, 0.6);
  // Without weights: the median again.
  d.balance(pts);
  std::vector<int> count(2, 0);
  for (const Vec3& x : pts)
    ++count[std::size_t(d.owner(x))];
  EXPECT_EQ(count, (std::vector<int>{1000, 1000}));
}

TEST(Decomposition, OwnersBoxesAndNearAgree) {
  // 8 subdomains of a 2 × 1 × 1 m bed, 250 points each (every cut falls
  // between planes of points); at the points and off them, each point's
  // owner's box holds it and no other box has it inside, and near() lists
  // exactly the boxes within reach of it along each axis.
  const std::vector<Vec3> pts = lattice(20, 10, 10);
  const int parts = 8;
  Decomposition d(MPI_COMM_SELF, parts);
  d.balance(pts);
  std::vector<int> count(parts, 0);
  for (const Vec3& x : pts)
    ++count[std::size_t(d.owner(x))];
  EXPECT_EQ(count, std::vector<int>(parts, 250));
  std::vector<Vec3> lo(parts), hi(parts);
  for (int r = 0; r < parts; ++r)
    d.box(r, lo[std::size_t(r)], hi[std::size_t(r)]);
  constexpr double kReach = 0.07;  // m
  std::vector<int> near;
  for (const Vec3& p : pts)
    for (const Vec3& x : {p, p + Vec3{0.031, 0.047, 0.013}}) {
      const int o = d.owner(x);
      ASSERT_TRUE(inside(x, lo[std::size_t(o)], hi[std::size_t(o)]));
      for (int r = 0; r < parts; ++r)
        if (r != o) {
          ASSERT_FALSE(strictly_inside(x, lo[std::size_t(r)], hi[std::size_t(r)]))
              << "x " << x.x << " " << x.y << " " << x.z << " owned by " << o << ", inside " << r;
        }
      d.near(x, kReach, near);
      std::sort(near.begin(), near.end());
      std::vector<int> within;
      const Vec3 r3{kReach, kReach, kReach};
      for (int r = 0; r < parts; ++r) {
        const Vec3 a = x - r3, b = x + r3;
        bool overlap = true;
        for (int k = 0; k < 3; ++k)
          overlap = overlap && a[k] <= hi[std::size_t(r)][k] && b[k] >= lo[std::size_t(r)][k];
        if (overlap) within.push_back(r);
      }
      ASSERT_EQ(near, within) << "x " << x.x << " " << x.y << " " << x.z;
    }
}

}  // namespace
}  // namespace demix::parallel
