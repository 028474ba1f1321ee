// The closest point of a triangle to a point, and which feature of the
// triangle holds it: the face, one of its edges or one of its vertices.
#pragma once

#include "demix/core/vec3.hpp"

namespace demix {

/// Which feature of a triangle holds a closest point.
enum class TriFeature : unsigned char { kFace = 0, kEdge = 1, kVertex = 2 };

/// The closest point of triangle (a, b, c) to p. Edge k joins vertex k to
/// vertex (k + 1) mod 3: edge 0 is ab, edge 1 bc, edge 2 ca. `index` is the
/// vertex or edge number (0 for the face).
struct TriangleClosest {
  Vec3 point;
  TriFeature feature = TriFeature::kFace;
  unsigned char index = 0;
};

/// Ericson, Real-Time Collision Detection (2005), section 5.1.5: the
/// Voronoi regions of the vertices, then of the edges, then the face, each
/// decided by signs of dot products of the edge vectors with p - vertex.
/// Every p falls in exactly one region (the tests are taken in order on the
/// same computed numbers), the result always lies on the triangle (a convex
/// combination with weights in [0, 1]) and no division is by a number that
/// can be zero for a triangle of non-zero area: d1 - d3 > 0 on edge ab,
/// d2 - d6 > 0 on ca, (d4 - d3) + (d5 - d6) > 0 on bc, and inside
/// va + vb + vc = |ab x ac|^2 = 4 area^2.
inline TriangleClosest closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                           const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, TriFeature::kVertex, 0};

  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, TriFeature::kVertex, 1};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, TriFeature::kEdge, 0};
  }

  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, TriFeature::kVertex, 2};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, TriFeature::kEdge, 2};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), TriFeature::kEdge, 1};
  }

  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), TriFeature::kFace, 0};
}

}  // namespace demix
