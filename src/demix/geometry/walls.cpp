#include "demix/geometry/walls.hpp"

#include <algorithm>

namespace demix {

namespace {

/// The bounding box of a body's shapes in its frame (a point box at the
/// origin for a body without any).
BoundingBox shape_box(const Body& body) {
  bool any = false;
  BoundingBox box;
  const auto add = [&](const Vec3& x) {
    if (!any) box = {x, x}, any = true;
    box.lo = {std::min(box.lo.x, x.x), std::min(box.lo.y, x.y), std::min(box.lo.z, x.z)};
    box.hi = {std::max(box.hi.x, x.x), std::max(box.hi.y, x.y), std::max(box.hi.z, x.z)};
  };
  for (const Rectangle& r : body.rectangles)
    for (const Vec3& c : {r.origin, r.origin + r.u, r.origin + r.v, r.origin + r.u + r.v})
      add(c);
  if (body.shape) {
    add(body.shape->mesh.bounds().lo);
    add(body.shape->mesh.bounds().hi);
  }
  return box;
}

}  // namespace

WallSet::WallSet(std::vector<Plane> planes, std::vector<Body> bodies)
    : bodies_(std::move(bodies)), plane_count_(planes.size()) {
  int group = 0;
  for (const Plane& p : planes) {
    Element e;
    e.group = group++;
    e.plane = p;
    elements_.push_back(e);
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    for (const Rectangle& r : bodies_[b].rectangles) {
      Element e;
      e.group = group;
      e.body = static_cast<int>(b);
      e.rect = RectangleShape::from(r);
      elements_.push_back(e);
    }
    ++group;
  }
  // Mesh ids after the elements, body by body.
  id_count_ = elements_.size();
  key_base_.assign(bodies_.size(), 0);
  triangle_base_.assign(bodies_.size(), 0);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    box_.push_back(shape_box(bodies_[b]));
    key_base_[b] = std::uint32_t(id_count_);
    triangle_base_[b] = std::uint32_t(triangle_count_);
    if (!bodies_[b].shape) continue;
    mesh_bodies_.push_back(int(b));
    id_count_ += bodies_[b].shape->mesh.key_count();
    triangle_count_ += bodies_[b].shape->mesh.triangle_count();
  }
  offset_.assign(bodies_.size(), Vec3{});
  velocity_.assign(bodies_.size(), Vec3{});
  pose_.assign(bodies_.size(), Pose{});
  twist_.assign(bodies_.size(), Twist{});
  angle_.assign(bodies_.size(), 0.0);
  set_time(0.0, true);
}

int WallSet::body_of_triangle(std::uint32_t g) const {
  // The last mesh body whose first triangle is at or below g.
  int found = mesh_bodies_.empty() ? -1 : mesh_bodies_.front();
  for (int b : mesh_bodies_)
    if (triangle_base_[std::size_t(b)] <= g) found = b;
  return found;
}

void WallSet::set_time(double t, bool frozen) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Motion& m = bodies_[b].motion;
    const double at = frozen ? 0.0 : t;
    pose_[b] = m.pose(at);
    angle_[b] = m.angle(at);
    twist_[b] = frozen ? Twist{} : m.twist(t);
    offset_[b] = m.offset(at);
    velocity_[b] = frozen ? Vec3{} : m.velocity(t);
  }
}

Pose WallSet::pose_at_angle(int b, double a) const {
  const Motion& m = bodies_[std::size_t(b)].motion;
  Pose p;
  p.rotated = true;
  p.rotation = Mat3::rotation(m.axis, a);
  p.pivot = m.center;
  return p;
}

WallHit WallSet::closest_rotated(const Element& e, const Vec3& p) const {
  const Pose& pose = pose_[std::size_t(e.body)];
  const ClosestPoint c = e.rect.closest(pose.to_body(p), Vec3{});
  WallHit h;
  h.point = pose.to_world(c.point);
  h.feature = c.feature;
  h.velocity = twist_[std::size_t(e.body)].at(h.point);
  const Vec3 d = p - h.point;
  h.distance = norm(d);
  h.normal = h.distance > 0.0 ? d * (1.0 / h.distance) : pose.direction_to_world(e.rect.normal);
  return h;
}

}  // namespace demix
