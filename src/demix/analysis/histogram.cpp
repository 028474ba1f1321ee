#include "demix/analysis/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace demix {

double RadiusHistogram::edge(std::size_t k) const {
  if (k >= counts.size()) return r_max;
  return r_min + (r_max - r_min) * static_cast<double>(k) / static_cast<double>(counts.size());
}

RadiusHistogram radius_histogram(std::span<const double> radius, double r_min, double r_max,
                                 std::size_t bins) {
  if (!(r_min >= 0.0) || !(r_max >= r_min) || !std::isfinite(r_max) || bins < 1)
    throw std::invalid_argument("radius_histogram: need 0 <= r_min <= r_max and bins >= 1");
  if (r_max == r_min) bins = 1;  // equal spheres: one bin [r_min, r_max]
  RadiusHistogram h;
  h.r_min = r_min;
  h.r_max = r_max;
  h.counts.assign(bins, 0);
  const double scale = static_cast<double>(bins) / (r_max - r_min);
  for (const double r : radius) {
    if (r < r_min) {
      ++h.below;
      continue;
    }
    if (r > r_max || std::isnan(r)) {  // NaN counts as out of range
      ++h.above;
      continue;
    }
    if (bins == 1) {  // also r_min = r_max, where the scale is infinite
      ++h.counts[0];
      continue;
    }
    // First guess from the scaled offset, then settle against the edges that
    // edge() reports, so that a count and its written [r_lo, r_hi) agree.
    std::size_t k = std::min(static_cast<std::size_t>((r - r_min) * scale), bins - 1);
    while (k > 0 && r < h.edge(k))
      --k;
    while (k + 1 < bins && r >= h.edge(k + 1))
      ++k;
    ++h.counts[k];
  }
  return h;
}

}  // namespace demix
