// The "small" and "large" particles of Džiugys et al. (2005), Eq. 10, for any
// size distribution: the paper's lowest and highest 20 % of the radius range
// for a distribution of radii, the smallest and largest species for a mixture
// of a few discrete radii (binary, ternary, ...), no classes at all for equal
// spheres. See docs/analysis.md ("Small and large").
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string_view>

namespace demix {

/// The two classes of Eq. 10 and how they were chosen. Bounds are inclusive
/// and in m; a class that does not exist has NaN bounds (nothing is in it).
struct SizeClasses {
  enum class Rule {
    kNone,           ///< no classes (one radius, or no particles)
    kSpecies,        ///< the smallest and the largest radius present, exactly
    kRangeFraction,  ///< the lowest / highest fraction f of [r_min, r_max]
  };
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Rule rule = Rule::kNone;
  double small_min = kNaN, small_max = kNaN;  ///< "small": r in [small_min, small_max], m
  double large_min = kNaN, large_max = kNaN;  ///< "large": r in [large_min, large_max], m
  /// Added to both ends of each class: 1e-12 (r_max - r_min) for kRangeFraction,
  /// so that a radius written as exactly 0.007 m falls in [0.005, 0.007]
  /// despite the rounding of 0.005 + 0.2 * 0.01; 0 otherwise.
  double slack = 0.0;

  bool defined() const { return rule != Rule::kNone; }
  bool is_small(double r) const { return r >= small_min - slack && r <= small_max + slack; }
  bool is_large(double r) const { return r >= large_min - slack && r <= large_max + slack; }
  /// "none", "species" or "range_fraction" (as written in summary.json).
  std::string_view rule_name() const;

  /// No classes: is_small and is_large are false for every radius.
  static SizeClasses none();
  /// "Small" is exactly r_small, "large" exactly r_large (0 < r_small < r_large).
  static SizeClasses species(double r_small, double r_large);
  /// "Small": [r_min, r_min + f (r_max - r_min)]; "large": [r_max - f (r_max -
  /// r_min), r_max]. Needs 0 < r_min < r_max and f in (0, 0.5].
  static SizeClasses range_fraction(double r_min, double r_max, double fraction);
};

/// The classes of a run whose particles have these radii (at t = 0; radii do
/// not change), by the rule of docs/analysis.md:
///  - one distinct radius (equal spheres, a single particle) or none: no classes;
///  - 2 .. max_species distinct radii (a binary, ternary, ... mixture): the
///    species present, small = the smallest radius, large = the largest;
///  - more: the paper's rule, range_fraction(r_min, r_max, fraction), with
///    [r_min, r_max] the radius range of the study (of the distribution, or of
///    the particles read from a file).
/// Radii are distinct when they differ as doubles (the particles of one
/// species carry the same number). Throws std::invalid_argument for a radius
/// that is not positive and finite, a fraction outside (0, 0.5], max_species <
/// 2, or, when the paper's rule applies, a range that is not 0 < r_min < r_max.
SizeClasses choose_size_classes(std::span<const double> radius, double r_min, double r_max,
                                double fraction, std::size_t max_species);

/// Number of distinct values among the radii (finite numbers).
std::size_t distinct_radii(std::span<const double> radius);

}  // namespace demix
