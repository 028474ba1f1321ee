#include "demix/geometry/walls.hpp"

namespace demix {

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
  offset_.assign(bodies_.size(), Vec3{});
  velocity_.assign(bodies_.size(), Vec3{});
  set_time(0.0, true);
}

void WallSet::set_time(double t, bool frozen) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Motion& m = bodies_[b].motion;
    offset_[b] = m.offset(frozen ? 0.0 : t);
    velocity_[b] = frozen ? Vec3{} : m.velocity(t);
  }
}

}  // namespace demix
