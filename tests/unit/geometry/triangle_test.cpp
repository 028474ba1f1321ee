// Closest point of a triangle (Ericson 5.1.5): the region of every feature,
// and the distance against a brute-force minimum over the triangle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "demix/core/rng.hpp"
#include "demix/geometry/triangle.hpp"

namespace demix {
namespace {

const Vec3 A{0, 0, 0}, B{1, 0, 0}, C{0, 1, 0};

TEST(Triangle, EachFeatureHasItsRegion) {
  struct Case {
    Vec3 p;
    TriFeature f;
    int index;
    Vec3 q;
  };
  const Case cases[] = {
      {{0.2, 0.2, 0.5}, TriFeature::kFace, 0, {0.2, 0.2, 0}},
      {{-1, -1, 0.3}, TriFeature::kVertex, 0, A},
      {{2, -0.5, -0.1}, TriFeature::kVertex, 1, B},
      {{-0.5, 2, 0.0}, TriFeature::kVertex, 2, C},
      {{0.5, -1, 0.2}, TriFeature::kEdge, 0, {0.5, 0, 0}},     // ab
      {{1, 1, 0.7}, TriFeature::kEdge, 1, {0.5, 0.5, 0}},      // bc
      {{-2, 0.25, -0.4}, TriFeature::kEdge, 2, {0, 0.25, 0}},  // ca
  };
  for (const Case& c : cases) {
    const TriangleClosest r = closest_on_triangle(c.p, A, B, C);
    EXPECT_EQ(r.feature, c.f) << c.p.x << " " << c.p.y << " " << c.p.z;
    EXPECT_EQ(int(r.index), c.index);
    EXPECT_NEAR(norm(r.point - c.q), 0.0, 1e-15);
  }
}

TEST(Triangle, MatchesBruteForceMinimum) {
  // A general triangle. Every point of it lies within h = (longest edge) / n
  // of a point of the n x n barycentric lattice, and the lattice point near
  // the true closest point q is off it sideways (p - q is normal to the
  // face, or to the edge, of q), so the lattice minimum exceeds the true
  // distance d by at most h^2 / (2 d).
  const Vec3 a{0.1, -0.3, 0.2}, b{1.2, 0.4, -0.1}, c{-0.2, 0.9, 0.5};
  Rng rng(7);
  for (int k = 0; k < 50; ++k) {
    const Vec3 p{rng.uniform(-1.5, 2.0), rng.uniform(-1.5, 2.0), rng.uniform(-1.5, 2.0)};
    const TriangleClosest r = closest_on_triangle(p, a, b, c);
    double best = INFINITY;
    const int n = 400;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        best = std::min(best, norm(p - q));
      }
    if (best < 0.2) continue;
    const double h = std::max({norm(b - a), norm(c - b), norm(a - c)}) / n;
    EXPECT_LE(norm(p - r.point), best + 1e-12);
    EXPECT_NEAR(norm(p - r.point), best, h * h / (2 * best));
    // On the triangle: barycentric weights in [0, 1] (to round-off).
    const Vec3 n0 = cross(b - a, c - a);
    const double wa = dot(cross(b - r.point, c - r.point), n0) / norm2(n0);
    const double wb = dot(cross(c - r.point, a - r.point), n0) / norm2(n0);
    EXPECT_GE(wa, -1e-15);
    EXPECT_GE(wb, -1e-15);
    EXPECT_LE(wa + wb, 1 + 1e-15);
  }
}

}  // namespace
}  // namespace demix
