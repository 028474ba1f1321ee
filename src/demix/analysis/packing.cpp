#include "demix/analysis/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace demix {

namespace {

/// The fraction of a sphere of radius r whose coordinate lies below its
/// centre's plus h: (1 + u)² (2 − u) / 4 with u = h / r clamped to [−1, 1]
/// (the volume of a cap of height r + h over 4/3 π r³).
double fraction_below(double h, double r) {
  const double u = std::clamp(h / r, -1.0, 1.0);
  return (1.0 + u) * (1.0 + u) * (2.0 - u) * 0.25;
}

}  // namespace

Coordination coordination(std::size_t particles, std::uint64_t pair_contacts,
                          std::uint64_t wall_contacts) {
  Coordination z;
  if (particles == 0) return z;
  const double n = double(particles);
  z.pp = 2.0 * double(pair_contacts) / n;
  z.pw = double(wall_contacts) / n;
  return z;
}

double sphere_volume_in_box(const Vec3& c, double r, const AxisBox& b) {
  double f = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (c[k] - r >= b.lo[k] && c[k] + r <= b.hi[k]) continue;  // the usual case: inside
    f *= fraction_below(b.hi[k] - c[k], r) - fraction_below(b.lo[k] - c[k], r);
  }
  return f * (4.0 / 3.0) * std::numbers::pi * r * r * r;
}

double solid_fraction(std::span<const Vec3> x, std::span<const double> radius, const AxisBox& v) {
  if (x.size() != radius.size())
    throw std::invalid_argument("solid_fraction: " + std::to_string(x.size()) + " positions but " +
                                std::to_string(radius.size()) + " radii");
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double solid = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3& c = x[i];
    const double r = radius[i];
    if (c.x + r <= v.lo.x || c.x - r >= v.hi.x || c.y + r <= v.lo.y || c.y - r >= v.hi.y ||
        c.z + r <= v.lo.z || c.z - r >= v.hi.z)
      continue;
    solid += sphere_volume_in_box(c, r, v);
  }
  return solid / v.volume();
}

AxisBox bed_control_volume(const Vec3& box, double bed_height, double floor, double layer) {
  AxisBox v;
  v.lo = {layer, std::max(floor, 0.0) + layer, layer};
  v.hi = {box.x - layer, bed_height - layer, box.z - layer};
  return v;
}

}  // namespace demix
