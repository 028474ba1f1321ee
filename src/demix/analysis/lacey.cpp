#include "demix/analysis/lacey.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace demix {

namespace {

constexpr double kAutoParticles = 16.0;     // particles per cell of the "auto" edge
constexpr double kAutoSolidFraction = 0.6;  // of a packed bed
constexpr double kMaxCells = 1e8;

/// Cell of coordinate c along an axis of n cells of edge h, the outside
/// counted in the nearest.
std::size_t cell_of(double c, double h, std::size_t n) {
  const double k = std::floor(c / h);
  if (!(k >= 0.0)) return 0;  // also NaN
  return k >= double(n) ? n - 1 : std::size_t(k);
}

}  // namespace

double auto_lacey_cell(std::span<const double> radius) {
  if (radius.empty()) throw std::invalid_argument("auto_lacey_cell: no particles");
  double sum = 0.0;
  for (const double r : radius)
    sum += r * r * r;
  const double mean_volume = 4.0 / 3.0 * std::numbers::pi * sum / double(radius.size());
  return std::cbrt(kAutoParticles * mean_volume / kAutoSolidFraction);
}

LaceyMeter::LaceyMeter(const Vec3& box, double cell, std::size_t min_particles)
    : box_(box), min_particles_(min_particles) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("LaceyMeter: the cell edge must be positive, got " +
                                std::to_string(cell));
  if (min_particles == 0)
    throw std::invalid_argument("LaceyMeter: the minimum occupancy must be at least 1");
  double total = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (!(box[k] > 0.0) || !std::isfinite(box[k]))
      throw std::invalid_argument("LaceyMeter: the box size must be positive");
    const double cells = std::max(1.0, std::round(box[k] / cell));
    total *= cells;
    if (total > kMaxCells)
      throw std::invalid_argument("LaceyMeter: more than 1e8 cells (cell edge " +
                                  std::to_string(cell) + " m)");
    n_[std::size_t(k)] = std::size_t(cells);
    h_[k] = box[k] / cells;
  }
  all_.assign(n_[0] * n_[1] * n_[2], 0);
  small_.assign(all_.size(), 0);
}

LaceyResult LaceyMeter::measure(std::span<const Vec3> x, std::span<const double> radius,
                                const SizeClasses& classes) {
  if (x.size() != radius.size())
    throw std::invalid_argument("LaceyMeter: " + std::to_string(x.size()) + " positions but " +
                                std::to_string(radius.size()) + " radii");
  LaceyResult r;
  if (!classes.defined()) return r;
  std::fill(all_.begin(), all_.end(), 0);
  std::fill(small_.begin(), small_.end(), 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t c =
        cell_of(x[i].x, h_.x, n_[0]) +
        n_[0] * (cell_of(x[i].y, h_.y, n_[1]) + n_[1] * cell_of(x[i].z, h_.z, n_[2]));
    ++all_[c];
    small_[c] += classes.is_small(radius[i]);
  }
  std::uint64_t n = 0, s = 0;
  for (std::size_t c = 0; c < all_.size(); ++c) {
    if (all_[c] < min_particles_) continue;
    ++r.cells;
    n += all_[c];
    s += small_[c];
  }
  r.particles = std::size_t(n);
  if (r.cells < 2 || s == 0 || s == n || n == r.cells) return r;
  const double dn = double(n);
  r.p = double(s) / dn;
  // σ² = Σ (n_k / N) (s_k / n_k − p)² = Σ (s_k − p n_k)² / (n_k N), in cell order.
  double sum = 0.0;
  for (std::size_t c = 0; c < all_.size(); ++c) {
    if (all_[c] < min_particles_) continue;
    const double d = double(small_[c]) - r.p * double(all_[c]);
    sum += d * d / double(all_[c]);
  }
  r.sigma2 = sum / dn;
  r.sigma0_2 = r.p * (1.0 - r.p);
  r.sigma_r2 = r.sigma0_2 * double(r.cells - 1) / (dn - 1.0);
  r.m = (r.sigma0_2 - r.sigma2) / (r.sigma0_2 - r.sigma_r2);
  return r;
}

}  // namespace demix
