// Histogram of particle radii (Džiugys et al. 2005, Fig. 3). See docs/analysis.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace demix {

/// Counts of radii in `bins` equal bins over [r_min, r_max]; bin k is
/// [lo(k), lo(k+1)), the last one closed at r_max. Radii outside the range are
/// counted in `below` / `above`, not in a bin. Equal spheres (r_min = r_max):
/// a single bin [r_min, r_max] holding the radii equal to it.
struct RadiusHistogram {
  double r_min = 0.0, r_max = 0.0;  ///< m
  std::vector<std::uint64_t> counts;
  std::uint64_t below = 0, above = 0;

  /// Lower edge of bin k (k = counts.size() gives r_max), m.
  double edge(std::size_t k) const;
};

/// Throws std::invalid_argument unless 0 <= r_min <= r_max (finite) and
/// bins >= 1. With r_min = r_max the histogram has one bin, whatever `bins`.
RadiusHistogram radius_histogram(std::span<const double> radius, double r_min, double r_max,
                                 std::size_t bins = 10);

}  // namespace demix
