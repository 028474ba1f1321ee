#include "demix/analysis/segregation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace demix {

namespace {

int auto_columns(double length, double r_max) {
  return std::max(1, static_cast<int>(std::lround(length / (2.0 * r_max))));
}

/// Column of coordinate c in [0, length] cut into n columns, edge columns
/// taking whatever lies outside.
int column_of(double c, double length, int n) {
  const double k = std::floor(c / length * n);
  if (!(k >= 0.0)) return 0;  // also NaN
  return k >= n ? n - 1 : static_cast<int>(k);
}

}  // namespace

SegregationMeter::SegregationMeter(const SegregationParams& params) : params_(params) {
  const auto& p = params_;
  if (!(p.box_x > 0.0) || !(p.box_z > 0.0) || !std::isfinite(p.box_x) || !std::isfinite(p.box_z))
    throw std::invalid_argument("SegregationMeter: the box sizes in x and z must be positive");
  if (!(p.r_max > 0.0) || !std::isfinite(p.r_max))
    throw std::invalid_argument("SegregationMeter: r_max must be positive, got " +
                                std::to_string(p.r_max));
  if (p.columns_x < 0 || p.columns_z < 0)
    throw std::invalid_argument("SegregationMeter: column counts must be >= 0");
  nx_ = p.columns_x > 0 ? p.columns_x : auto_columns(p.box_x, p.r_max);
  nz_ = p.columns_z > 0 ? p.columns_z : auto_columns(p.box_z, p.r_max);
  column_top_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_), 0.0);
}

SegregationResult SegregationMeter::measure(std::span<const Vec3> x,
                                            std::span<const double> radius) {
  if (x.size() != radius.size())
    throw std::invalid_argument("SegregationMeter: " + std::to_string(x.size()) +
                                " positions but " + std::to_string(radius.size()) + " radii");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kEmpty = -std::numeric_limits<double>::infinity();
  std::fill(column_top_.begin(), column_top_.end(), kEmpty);

  SegregationResult r;
  r.columns_x = nx_;
  r.columns_z = nz_;
  double sum_small = 0.0, sum_large = 0.0, sum_all = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double y = x[i].y, ri = radius[i];
    sum_all += y;
    if (is_small(ri)) {
      sum_small += y;
      ++r.n_small;
    }
    if (is_large(ri)) {
      sum_large += y;
      ++r.n_large;
    }
    const int cx = column_of(x[i].x, params_.box_x, nx_);
    const int cz = column_of(x[i].z, params_.box_z, nz_);
    double& top = column_top_[static_cast<std::size_t>(cx) + static_cast<std::size_t>(nx_) * cz];
    top = std::max(top, y + ri);
  }
  r.n_all = x.size();
  auto mean = [&](double sum, std::size_t n) {
    return n > 0 ? sum / static_cast<double>(n) : kNaN;
  };
  r.y_small = mean(sum_small, r.n_small);
  r.y_large = mean(sum_large, r.n_large);
  r.y_all = mean(sum_all, r.n_all);

  double sum_top = 0.0;
  for (const double top : column_top_) {
    if (top == kEmpty) continue;
    sum_top += top;
    ++r.columns_occupied;
  }
  r.h_pb = mean(sum_top, static_cast<std::size_t>(r.columns_occupied));
  r.Y_small = r.y_small / r.h_pb;
  r.Y_large = r.y_large / r.h_pb;
  r.Y_all = r.y_all / r.h_pb;
  return r;
}

}  // namespace demix
