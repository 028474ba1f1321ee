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

std::array<double, 2> PlaneField::coarse_grained(std::size_t a, std::size_t b) const {
  const std::size_t k = index(a, b);
  if (!(mass[k] > 0.0)) return {0.0, 0.0};
  return {msum_a[k] / mass[k], msum_b[k] / mass[k]};
}

std::array<double, 2> PlaneField::time_mean(std::size_t a, std::size_t b,
                                            std::uint64_t samples) const {
  const std::size_t k = index(a, b);
  if (samples == 0) return {0.0, 0.0};
  const double s = static_cast<double>(samples);
  return {tsum_a[k] / s, tsum_b[k] / s};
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
    const std::size_t cells = f.n_a * f.n_b;
    for (auto* v : {&f.sum_a, &f.sum_b, &f.msum_a, &f.msum_b, &f.mass, &f.tsum_a, &f.tsum_b})
      v->assign(cells, 0.0);
    f.count.assign(cells, 0);
    f.occupied.assign(cells, 0);
  }
}

void VelocityFieldAccumulator::add(std::span<const Vec3> x, std::span<const Vec3> v,
                                   std::span<const double> radius) {
  if (x.size() != v.size())
    throw std::invalid_argument("VelocityFieldAccumulator: " + std::to_string(x.size()) +
                                " positions but " + std::to_string(v.size()) + " velocities");
  if (!radius.empty() && radius.size() != x.size())
    throw std::invalid_argument("VelocityFieldAccumulator: " + std::to_string(x.size()) +
                                " positions but " + std::to_string(radius.size()) + " radii");
  // This sample's sums and counts per cell, for the time mean.
  std::array<std::vector<double>, 3> now_a, now_b;
  std::array<std::vector<std::uint32_t>, 3> now_n;
  for (int p = 0; p < 3; ++p) {
    const std::size_t cells = plane[p].count.size();
    now_a[p].assign(cells, 0.0);
    now_b[p].assign(cells, 0.0);
    now_n[p].assign(cells, 0);
  }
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
    const double m = radius.empty() ? 1.0 : radius[i] * radius[i] * radius[i];
    for (int p = 0; p < 3; ++p) {
      const auto axes = plane_axes(static_cast<FieldPlane>(p));
      PlaneField& f = plane[p];
      const std::size_t k = f.index(c[axes[0]], c[axes[1]]);
      const double va = v[i][axes[0]], vb = v[i][axes[1]];
      f.sum_a[k] += va;
      f.sum_b[k] += vb;
      ++f.count[k];
      f.msum_a[k] += m * va;
      f.msum_b[k] += m * vb;
      f.mass[k] += m;
      now_a[p][k] += va;
      now_b[p][k] += vb;
      ++now_n[p][k];
    }
  }
  for (int p = 0; p < 3; ++p) {
    PlaneField& f = plane[p];
    for (std::size_t k = 0; k < f.count.size(); ++k) {
      if (now_n[p][k] == 0) continue;
      const double c = static_cast<double>(now_n[p][k]);
      f.tsum_a[k] += now_a[p][k] / c;
      f.tsum_b[k] += now_b[p][k] / c;
      ++f.occupied[k];
    }
  }
  ++samples;
}

}  // namespace demix
