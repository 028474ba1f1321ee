// The packing of the bed: the coordination number (mean contacts per
// particle) and the solid fraction in a control volume inside the bed. See
// docs/analysis.md ("Coordination number", "Solid fraction"). Read-only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "demix/core/vec3.hpp"

namespace demix {

/// Mean contacts per particle, from the contact counts of a force pass.
struct Coordination {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double pp = kNaN;  ///< Z_pp = 2 (particle-particle contacts) / N: each contact has two ends
  double pw = kNaN;  ///< Z_pw = (particle-wall contacts) / N: planes and bodies
};

/// Z_pp and Z_pw of N particles; NaN without particles.
Coordination coordination(std::size_t particles, std::uint64_t pair_contacts,
                          std::uint64_t wall_contacts);

/// An axis-aligned box [lo, hi], m. Empty when hi <= lo along an axis.
struct AxisBox {
  Vec3 lo{}, hi{};
  bool empty() const { return !(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z); }
  double volume() const { return empty() ? 0.0 : (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z); }
};

/// The volume of the sphere (centre c, radius r) inside the box b, m³: the
/// sphere's volume times the fraction of it between the box's faces along
/// each axis (each fraction exact, from the volume of a spherical cap).
/// Exact for a sphere that only the faces normal to one axis cut, and for one
/// centred on an edge or corner of the box; for other spheres that cross an
/// edge within 1 % of the sphere's volume, a corner within 2.3 %.
double sphere_volume_in_box(const Vec3& c, double r, const AxisBox& b);

/// Σ_i (volume of sphere i in v) / |v|; NaN for an empty v.
double solid_fraction(std::span<const Vec3> x, std::span<const double> radius, const AxisBox& v);

/// The control volume of the bed's solid fraction in the box [0, box]:
/// [layer, box.x − layer] × [floor + layer, bed_height − layer] × [layer,
/// box.z − layer]: the bed below its height H_PB and above `floor` (the top
/// of the bodies inside the bed; 0: the box's floor), a layer of `layer` m
/// (the largest radius) away from every wall, the bodies and the free
/// surface. Empty (a solid fraction of NaN) when the bed is too thin.
AxisBox bed_control_volume(const Vec3& box, double bed_height, double floor, double layer);

}  // namespace demix
