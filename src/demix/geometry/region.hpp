// A placement region: an axis-aligned box or a finite cylinder, in which the
// random placement puts whole spheres (particles.region).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix {

struct PlacementRegion {
  enum class Kind { kNone, kBox, kCylinder };
  Kind kind = Kind::kNone;
  std::array<Vec3, 2> box{};  ///< opposite corners, lo then hi, m
  Vec3 center;                ///< the cylinder's centre (mid-length on its axis), m
  Vec3 axis{0, 0, 1};         ///< unit axis
  double radius = 0;          ///< m
  double length = 0;          ///< along the axis, m

  /// Whether the whole sphere of radius r at c lies inside the region (any
  /// sphere without a region).
  bool holds_sphere(const Vec3& c, double r) const {
    if (kind == Kind::kNone) return true;
    if (kind == Kind::kBox) {
      for (int k = 0; k < 3; ++k)
        if (c[k] - r < box[0][k] || c[k] + r > box[1][k]) return false;
      return true;
    }
    const Vec3 d = c - center;
    const double along = dot(d, axis);
    const double across = norm(d - axis * along);
    return std::abs(along) + r <= 0.5 * length && across + r <= radius;
  }

  /// The smallest axis-aligned box around the region: lo, hi (m).
  std::array<Vec3, 2> bounds() const {
    if (kind != Kind::kCylinder) return box;
    std::array<Vec3, 2> b{center, center};
    for (int k = 0; k < 3; ++k) {
      const double a = std::abs(axis[k]);
      const double e = 0.5 * length * a + radius * std::sqrt(std::max(0.0, 1.0 - a * a));
      b[0][k] -= e, b[1][k] += e;
    }
    return b;
  }
};

}  // namespace demix
