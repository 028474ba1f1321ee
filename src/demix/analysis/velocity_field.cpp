#include "demix/analysis/velocity_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace demix {

std::array<double, 2> PlaneField::mean(std::size_t a, std::size_t b) const {
  const std::size_t k = index(a, b);
  if (count[k] == 0) return {0.0, 0.0};
  const double c = static_cast<double>(count[k]);
  return {sum_a[k] / c, sum_b[k] / c};
}

VelocityFieldAccumulator::VelocityFieldAccumulator(const Vec3& box_size, double cell_size)
    : box(box_size), cell(cell_size) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("VelocityFieldAccumulator: the cell size must be positive");
  for (int k = 0; k < 3; ++k) {
    if (!(box[k] > 0.0) || !std::isfinite(box[k]))
      throw std::invalid_argument("VelocityFieldAccumulator: the box size must be positive");
    // ceil, forgiving the rounding of an exact multiple (0.2 / 0.01 = 20.000000000000004).
    const double cells = std::ceil(box[k] / cell - 1e-9);
    if (cells > 1e6)
      throw std::invalid_argument("VelocityFieldAccumulator: more than 1e6 cells along an axis (" +
                                  std::to_string(cells) + ")");
    n[k] = static_cast<std::size_t>(std::max(1.0, cells));
  }
  for (int p = 0; p < 3; ++p) {
    const auto axes = plane_axes(static_cast<FieldPlane>(p));
    PlaneField& f = plane[p];
    f.n_a = n[axes[0]];
    f.n_b = n[axes[1]];
    f.sum_a.assign(f.n_a * f.n_b, 0.0);
    f.sum_b.assign(f.n_a * f.n_b, 0.0);
    f.count.assign(f.n_a * f.n_b, 0);
  }
}

void VelocityFieldAccumulator::add(std::span<const Vec3> x, std::span<const Vec3> v) {
  if (x.size() != v.size())
    throw std::invalid_argument("VelocityFieldAccumulator: " + std::to_string(x.size()) +
                                " positions but " + std::to_string(v.size()) + " velocities");
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::size_t c[3];
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const double xk = x[i][k];
      if (!(xk >= 0.0 && xk <= box[k])) {  // also NaN
        inside = false;
        break;
      }
      c[k] = std::min(static_cast<std::size_t>(xk / cell), n[k] - 1);
    }
    if (!inside) continue;
    for (int p = 0; p < 3; ++p) {
      const auto axes = plane_axes(static_cast<FieldPlane>(p));
      PlaneField& f = plane[p];
      const std::size_t k = f.index(c[axes[0]], c[axes[1]]);
      f.sum_a[k] += v[i][axes[0]];
      f.sum_b[k] += v[i][axes[1]];
      ++f.count[k];
    }
  }
  ++samples;
}

}  // namespace demix
