// WallSet: every wall of a simulation. The box's planes and the rectangles of
// each rigid body are flattened into elements the contact loop can walk: the
// planes first, then the rectangles of each body in body order. Elements of
// one body are contiguous and share a group id; each plane is a group of its
// own. A body may instead be a triangle mesh (geometry/mesh.hpp), whose
// contacts are found by the mesh contact rule (geometry/mesh_contact.hpp)
// from candidate triangles, and numbered by their contact regions.
//
// Planes never move; bodies move by their prescribed motion, evaluated
// exactly at the current time: a pose (rotation and translation) and a
// velocity field (a twist). Shapes are stored in the body frame. A body that
// does not rotate is only translated, by the exact code of translations
// (x + offset), so that its contacts are those it had before rotations
// existed, bit for bit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "demix/geometry/mesh.hpp"
#include "demix/geometry/motion.hpp"
#include "demix/geometry/rectangle.hpp"

namespace demix {

/// A body's triangle mesh as its file gave it, with what reading it found.
struct BodyMesh {
  std::string file;   ///< the path it was read from
  TriangleMesh mesh;  ///< body frame (the file's coordinates, scaled and offset), m
  MeshReport report;
  bool binary = false;
  bool closed_solid = false;  ///< closed and wound outward: random placement keeps out of it
  /// The reading's warnings and the domain check's, one line each.
  std::vector<std::string> warnings;
};

/// The scenario's `mesh` of a body: its file and how file units become metres.
struct MeshSource {
  std::string file;  ///< resolved path; empty: the body has no mesh
  double scale = 1.0;
  Vec3 offset;                                ///< m
  double smooth_angle = kDefaultSmoothAngle;  ///< rad (MeshOptions::smooth_angle)
};

/// A rigid body made of rectangles or of a triangle mesh, moved by a
/// prescribed motion.
struct Body {
  std::string name;
  std::vector<Rectangle> rectangles;  ///< at zero displacement (body frame)
  MeshSource mesh;
  std::shared_ptr<const BodyMesh> shape;  ///< the mesh, once read (scenario reading)
  Motion motion;

  bool has_mesh() const { return shape != nullptr; }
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

  // ---- mesh bodies ----
  // A wall list holds, besides element numbers k < size(), the contact
  // regions of the mesh bodies: body b's region key is id key_base(b) + key.
  // Triangles of all meshes are numbered one after the other:
  // triangle_base(b) + t.
  const TriangleMesh* mesh(int b) const {
    return bodies_[std::size_t(b)].shape ? &bodies_[std::size_t(b)].shape->mesh : nullptr;
  }
  /// The bodies that are meshes, ascending.
  const std::vector<int>& mesh_bodies() const { return mesh_bodies_; }
  std::uint32_t key_base(int b) const { return key_base_[std::size_t(b)]; }
  std::uint32_t triangle_base(int b) const { return triangle_base_[std::size_t(b)]; }
  /// Every id a wall list may hold is below this.
  std::size_t id_count() const { return id_count_; }
  /// Triangles of all meshes.
  std::size_t triangle_count() const { return triangle_count_; }
  /// The mesh body that triangle g (numbered over all meshes) belongs to.
  int body_of_triangle(std::uint32_t g) const;

  // ---- motion ----
  /// Places the bodies at time t (s) of their motion; frozen bodies stay at
  /// their pose at t = 0, at rest (used while the bed settles).
  void set_time(double t, bool frozen);
  const Vec3& body_offset(int b) const { return offset_[b]; }
  const Vec3& body_velocity(int b) const { return velocity_[b]; }
  const Pose& body_pose(int b) const { return pose_[std::size_t(b)]; }
  const Twist& body_twist(int b) const { return twist_[std::size_t(b)]; }
  /// The rotation angle of a rotating body (rad), 0 for the others.
  double body_angle(int b) const { return angle_[std::size_t(b)]; }
  bool body_rotates(int b) const {
    return bodies_[std::size_t(b)].motion.type == Motion::Type::kRotate;
  }
  /// The pose of rotating body b at rotation angle a (rad), the very pose
  /// set_time gives at a time of that angle.
  Pose pose_at_angle(int b, double a) const;
  /// The body's bounding box in its own frame (rectangles and mesh), m.
  const BoundingBox& body_box(int b) const { return box_[std::size_t(b)]; }

  /// Closest point of element k to p at the current time.
  ///
  /// Every path returns a temporary (copy elision guaranteed): a named
  /// result returned from some paths but not others was built on the stack
  /// and then copied, and the copy's 64-byte load of the 8- and 16-byte
  /// stores just made stalled on store-to-load forwarding (half the time
  /// of the wall rows, measured with perf).
  WallHit closest(std::size_t k, const Vec3& p) const {
    const Element& e = elements_[k];
    if (e.body < 0) return closest_on_plane(e.plane, p);
    if (pose_[std::size_t(e.body)].rotated) return closest_rotated(e, p);
    return closest_on_rectangle(e, p);
  }

 private:
  static WallHit closest_on_plane(const Plane& plane, const Vec3& p) {
    WallHit h;
    h.distance = dot(p - plane.point, plane.normal);
    h.normal = plane.normal;
    h.point = p - h.distance * h.normal;
    return h;
  }
  /// closest() of a rectangle of a body that does not rotate.
  WallHit closest_on_rectangle(const Element& e, const Vec3& p) const {
    const ClosestPoint c = e.rect.closest(p, offset_[e.body]);
    WallHit h;
    h.point = c.point;
    h.feature = c.feature;
    h.velocity = velocity_[e.body];
    const Vec3 d = p - c.point;
    h.distance = norm(d);
    // A centre exactly on the plate: push it out along the plate's normal.
    h.normal = h.distance > 0.0 ? d * (1.0 / h.distance) : e.rect.normal;
    return h;
  }
  /// closest() of a rectangle of a rotated body: p mapped into the body
  /// frame, the closest point mapped back, the velocity of that point.
  WallHit closest_rotated(const Element& e, const Vec3& p) const;

  std::vector<Element> elements_;
  std::vector<Body> bodies_;
  std::size_t plane_count_ = 0;
  std::vector<Vec3> offset_, velocity_;
  std::vector<Pose> pose_;
  std::vector<Twist> twist_;
  std::vector<double> angle_;
  std::vector<BoundingBox> box_;
  std::vector<int> mesh_bodies_;
  std::vector<std::uint32_t> key_base_, triangle_base_;
  std::size_t id_count_ = 0, triangle_count_ = 0;
};

}  // namespace demix
