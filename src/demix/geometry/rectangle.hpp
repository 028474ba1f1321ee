// Finite rectangles (two-sided plates) and infinite planes: the wall shapes.
#pragma once

#include <algorithm>
#include <cmath>

#include "demix/core/vec3.hpp"

namespace demix {

/// Which feature of a rectangle holds the closest point.
enum class Feature : unsigned char { kFace = 0, kEdge = 1, kCorner = 2 };

/// A rectangle: corner `origin` and two perpendicular edge vectors u and v (m).
struct Rectangle {
  Vec3 origin, u, v;
};

/// Half-space wall: particles live on the side `normal` points to.
struct Plane {
  Vec3 point;   ///< a point on the plane, m
  Vec3 normal;  ///< unit normal pointing into the domain
};

struct ClosestPoint {
  Vec3 point;
  Feature feature = Feature::kFace;
};

/// A rectangle prepared for closest-point queries.
struct RectangleShape {
  Vec3 origin;            ///< at zero displacement of its body, m
  Vec3 eu, ev;            ///< unit edge directions
  double lu = 0, lv = 0;  ///< edge lengths, m
  Vec3 normal;            ///< eu x ev

  static RectangleShape from(const Rectangle& r) {
    RectangleShape s;
    s.origin = r.origin;
    s.lu = norm(r.u);
    s.lv = norm(r.v);
    s.eu = r.u * (1.0 / s.lu);
    s.ev = r.v * (1.0 / s.lv);
    s.normal = cross(s.eu, s.ev);
    return s;
  }

  /// Closest point to p of the rectangle displaced by `offset`: on the face,
  /// an edge or a corner, whichever holds it.
  ClosestPoint closest(const Vec3& p, const Vec3& offset) const {
    const Vec3 d = p - (origin + offset);
    const double a = dot(d, eu), b = dot(d, ev);
    const double ca = std::clamp(a, 0.0, lu), cb = std::clamp(b, 0.0, lv);
    const int clamped = (ca != a) + (cb != b);
    return {origin + offset + ca * eu + cb * ev, static_cast<Feature>(clamped)};
  }
};

}  // namespace demix
