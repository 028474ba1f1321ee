#include "demix/analysis/mixing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace demix {

namespace {

// The cell edge is R_V (1 + kCellMargin), so that |x_j - x_i| <= R_V always
// puts j within one cell of i although the cell index is computed in floating
// point: the index (x - lo) * n / L carries a relative error of about 2 eps,
// i.e. 2 eps n in cells, and kCellMargin covers it while n <= kMaxCellsPerAxis
// (2 * 2.2e-16 * 2^19 = 2.3e-10 < 1e-9).
constexpr double kCellMargin = 1e-9;
constexpr double kMaxCellsPerAxis = 524288.0;  // 2^19
// Below this many particles the loop runs on one thread (the result is the
// same either way; it only saves the thread start-up).
constexpr std::ptrdiff_t kParallelMin = 4096;

}  // namespace

MixingMeter::MixingMeter(double r_v) : r_v_(r_v) {
  if (!(r_v > 0.0) || !std::isfinite(r_v))
    throw std::invalid_argument(
        "MixingMeter: the averaging radius R_V must be positive and "
        "finite, got " +
        std::to_string(r_v));
}

void MixingMeter::build_cells(std::span<const Vec3> x) {
  const std::size_t n = x.size();
  Vec3 lo = x[0], hi = x[0];
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_finite(x[i]))
      throw std::invalid_argument("MixingMeter: particle " + std::to_string(i) +
                                  " has a non-finite position");
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[i][k]);
      hi[k] = std::max(hi[k], x[i][k]);
    }
  }
  lo_ = lo;

  // Cells of edge >= h along each axis; enlarge h until there are at most
  // about 4N cells (a sparse bounding box must not cost memory beyond O(N)).
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  const Vec3 ext = hi - lo;
  if (!is_finite(ext))
    throw std::invalid_argument("MixingMeter: the particles span more than the largest double");
  double h = r_v_ * (1.0 + kCellMargin);
  double cells[3];
  for (;;) {
    double product = 1.0;
    for (int k = 0; k < 3; ++k) {
      cells[k] = std::min(std::max(1.0, std::floor(ext[k] / h)), kMaxCellsPerAxis);
      product *= cells[k];
    }
    if (product <= max_cells) break;
    h *= std::cbrt(product / max_cells) * (1.0 + 1e-6);
  }
  std::size_t total = 1;
  for (int k = 0; k < 3; ++k) {
    n_[k] = static_cast<std::size_t>(cells[k]);
    // Cell edge ext / n >= h: floor(ext / h) <= ext / h. A single cell takes
    // every particle (also for an extent so small that n / ext would overflow).
    inv_h_[k] = cells[k] > 1.0 ? cells[k] / ext[k] : 0.0;
    total *= n_[k];
  }

  // Counting sort of the particles by cell, stable (input order within a cell).
  cell_of_.resize(n);
  cell_start_.assign(total + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c[3];
    for (int k = 0; k < 3; ++k) {
      // (x - lo) >= 0, so the conversion truncates towards -inf as floor does.
      c[k] = std::min(static_cast<std::size_t>((x[i][k] - lo[k]) * inv_h_[k]), n_[k] - 1);
    }
    const auto cell = static_cast<std::uint32_t>(c[0] + n_[0] * (c[1] + n_[1] * c[2]));
    cell_of_[i] = cell;
    ++cell_start_[cell + 1];
  }
  for (std::size_t c = 0; c < total; ++c)
    cell_start_[c + 1] += cell_start_[c];
  sorted_index_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    sorted_index_[cell_start_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  // Each cell_start_[c] now holds the end of cell c: shift back by one cell.
  for (std::size_t c = total; c-- > 1;)
    cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
}

MixingResult MixingMeter::measure(std::span<const Vec3> x, std::span<const Vec3> v) {
  if (x.size() != v.size())
    throw std::invalid_argument("MixingMeter: " + std::to_string(x.size()) + " positions but " +
                                std::to_string(v.size()) + " velocities");
  if (x.size() >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("MixingMeter: too many particles");
  MixingResult result;
  result.n = x.size();
  local_mean_.resize(x.size());
  neighbour_count_.resize(x.size());
  if (x.empty()) return result;
  build_cells(x);

  const double r2 = r_v_ * r_v_;
  const std::size_t nx = n_[0], ny = n_[1], nz = n_[2];
  const auto n = static_cast<std::ptrdiff_t>(x.size());
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::ptrdiff_t s = 0; s < n; ++s) {
    const std::uint32_t i = sorted_index_[s];
    const Vec3 xi = x[i];
    const std::size_t cell = cell_of_[i];
    const std::size_t cx = cell % nx, cy = (cell / nx) % ny, cz = cell / (nx * ny);
    const std::size_t x0 = cx > 0 ? cx - 1 : 0, x1 = std::min(cx + 1, nx - 1);
    const std::size_t y0 = cy > 0 ? cy - 1 : 0, y1 = std::min(cy + 1, ny - 1);
    const std::size_t z0 = cz > 0 ? cz - 1 : 0, z1 = std::min(cz + 1, nz - 1);
    Vec3 sum{};
    std::uint32_t count = 0;
    // Fixed order: z, then y, then the cells x0..x1, which are contiguous in the
    // sorted arrays (x is the fastest cell index).
    for (std::size_t z = z0; z <= z1; ++z) {
      for (std::size_t y = y0; y <= y1; ++y) {
        const std::size_t row = nx * (y + ny * z);
        const std::uint32_t begin = cell_start_[row + x0], end = cell_start_[row + x1 + 1];
        for (std::uint32_t k = begin; k < end; ++k) {
          const std::uint32_t j = sorted_index_[k];
          if (norm2(x[j] - xi) <= r2) {
            sum += v[j];
            ++count;
          }
        }
      }
    }
    // count >= 1: particle i is its own neighbour. Divide (not multiply by the
    // reciprocal) so that equal velocities average to exactly themselves.
    const double c = count;
    local_mean_[i] = {sum.x / c, sum.y / c, sum.z / c};
    neighbour_count_[i] = count;
  }

  // Serial sum of v'_i² (Eq. 3) in input order: independent of the thread
  // count.
  Vec3 total{};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 f = v[i] - local_mean_[i];
    total += Vec3{f.x * f.x, f.y * f.y, f.z * f.z};
  }
  const double dn = static_cast<double>(x.size());
  result.mean_sq = {total.x / dn, total.y / dn, total.z / dn};
  result.pi_x = std::sqrt(result.mean_sq.x);
  result.pi_y = std::sqrt(result.mean_sq.y);
  result.pi_z = std::sqrt(result.mean_sq.z);
  result.pi = std::sqrt(result.mean_sq.x + result.mean_sq.y + result.mean_sq.z);
  return result;
}

void PbAccumulator::add(double t, const MixingResult& m) {
  if (!std::isfinite(t)) throw std::invalid_argument("PbAccumulator: sample time is not finite");
  if (samples > 0 && !(t > t_last))
    throw std::invalid_argument("PbAccumulator: sample times must increase (" + std::to_string(t) +
                                " after " + std::to_string(t_last) + ")");
  if (samples == 0)
    t_first = t;
  else
    integral += (last_mean_sq + m.mean_sq) * (0.5 * (t - t_last));
  t_last = t;
  last_mean_sq = m.mean_sq;
  ++samples;
}

PbResult PbAccumulator::result() const {
  PbResult r;
  Vec3 mean;
  if (samples == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    mean = {nan, nan, nan};
  } else if (samples == 1) {
    mean = last_mean_sq;
  } else {
    const double span = t_last - t_first;
    mean = {integral.x / span, integral.y / span, integral.z / span};
  }
  r.pb_x = std::sqrt(mean.x);
  r.pb_y = std::sqrt(mean.y);
  r.pb_z = std::sqrt(mean.z);
  r.pb = std::sqrt(mean.x + mean.y + mean.z);
  return r;
}

}  // namespace demix
