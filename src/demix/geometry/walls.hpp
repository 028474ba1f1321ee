// WallSet: every wall of a simulation, flattened into elements the contact
// loop can walk: the box's planes first, then the rectangles of each rigid
// body in body order. Elements of one body are contiguous and share a group
// id; each plane is a group of its own. Planes never move; bodies move by
// their prescribed motion, evaluated exactly at the current time.
#pragma once

#include <string>
#include <vector>

#include "demix/geometry/motion.hpp"
#include "demix/geometry/rectangle.hpp"

namespace demix {

/// A rigid body made of rectangles, moved by a prescribed motion.
struct Body {
  std::string name;
  std::vector<Rectangle> rectangles;  ///< at zero displacement
  Motion motion;
};

/// The closest point of a wall element to a particle centre.
struct WallHit {
  Vec3 point;           ///< m
  Vec3 normal;          ///< unit, from the wall towards the centre
  double distance = 0;  ///< signed distance of the centre along normal, m
  Feature feature = Feature::kFace;
  Vec3 velocity;  ///< wall velocity at the point, m/s
};

class WallSet {
 public:
  WallSet() = default;
  WallSet(std::vector<Plane> planes, std::vector<Body> bodies);

  struct Element {
    int group = 0;  ///< contacts of one group are resolved together (one body)
    int body = -1;  ///< -1 for a plane
    Plane plane;
    RectangleShape rect;
  };

  std::size_t size() const { return elements_.size(); }
  const Element& element(std::size_t k) const { return elements_[k]; }
  const std::vector<Body>& bodies() const { return bodies_; }
  std::size_t plane_count() const { return plane_count_; }

  /// Places the bodies at time t (s) of their motion; frozen bodies stay at
  /// displacement(0) with zero velocity (used while the bed settles).
  void set_time(double t, bool frozen);
  const Vec3& body_offset(int b) const { return offset_[b]; }
  const Vec3& body_velocity(int b) const { return velocity_[b]; }

  /// Closest point of element k to p at the current time.
  WallHit closest(std::size_t k, const Vec3& p) const {
    const Element& e = elements_[k];
    WallHit h;
    if (e.body < 0) {
      h.distance = dot(p - e.plane.point, e.plane.normal);
      h.normal = e.plane.normal;
      h.point = p - h.distance * h.normal;
      return h;
    }
    const ClosestPoint c = e.rect.closest(p, offset_[e.body]);
    h.point = c.point;
    h.feature = c.feature;
    h.velocity = velocity_[e.body];
    const Vec3 d = p - c.point;
    h.distance = norm(d);
    // A centre exactly on the plate: push it out along the plate's normal.
    h.normal = h.distance > 0.0 ? d * (1.0 / h.distance) : e.rect.normal;
    return h;
  }

 private:
  std::vector<Element> elements_;
  std::vector<Body> bodies_;
  std::size_t plane_count_ = 0;
  std::vector<Vec3> offset_, velocity_;
};

}  // namespace demix
