#include "demix/analysis/size_classes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace demix {

std::string_view SizeClasses::rule_name() const {
  switch (rule) {
    case Rule::kSpecies:
      return "species";
    case Rule::kRangeFraction:
      return "range_fraction";
    default:
      return "none";
  }
}

SizeClasses SizeClasses::none() {
  return SizeClasses{};
}

SizeClasses SizeClasses::species(double r_small, double r_large) {
  if (!(r_small > 0.0) || !(r_large > r_small) || !std::isfinite(r_large))
    throw std::invalid_argument("SizeClasses: species need 0 < r_small < r_large, got " +
                                std::to_string(r_small) + " and " + std::to_string(r_large));
  SizeClasses c;
  c.rule = Rule::kSpecies;
  c.small_min = c.small_max = r_small;
  c.large_min = c.large_max = r_large;
  return c;
}

SizeClasses SizeClasses::range_fraction(double r_min, double r_max, double fraction) {
  if (!(r_min > 0.0) || !(r_max > r_min) || !std::isfinite(r_max))
    throw std::invalid_argument("SizeClasses: need 0 < r_min < r_max, got r_min = " +
                                std::to_string(r_min) + ", r_max = " + std::to_string(r_max));
  if (!(fraction > 0.0) || !(fraction <= 0.5))
    throw std::invalid_argument("SizeClasses: the class fraction must be in (0, 0.5]");
  const double range = r_max - r_min;
  SizeClasses c;
  c.rule = Rule::kRangeFraction;
  c.small_min = r_min;
  c.small_max = r_min + fraction * range;
  c.large_min = r_max - fraction * range;
  c.large_max = r_max;
  c.slack = 1e-12 * range;
  return c;
}

std::size_t distinct_radii(std::span<const double> radius) {
  std::vector<double> r(radius.begin(), radius.end());
  std::sort(r.begin(), r.end());
  return std::size_t(std::unique(r.begin(), r.end()) - r.begin());
}

SizeClasses choose_size_classes(std::span<const double> radius, double r_min, double r_max,
                                double fraction, std::size_t max_species) {
  if (!(fraction > 0.0) || !(fraction <= 0.5))
    throw std::invalid_argument("SizeClasses: the class fraction must be in (0, 0.5]");
  if (max_species < 2) throw std::invalid_argument("SizeClasses: max_species must be at least 2");
  for (const double r : radius)
    if (!(r > 0.0) || !std::isfinite(r))
      throw std::invalid_argument("SizeClasses: a radius is not positive and finite: " +
                                  std::to_string(r));
  const std::size_t distinct = distinct_radii(radius);
  if (distinct < 2) return SizeClasses::none();
  if (distinct <= max_species) {
    const auto [lo, hi] = std::minmax_element(radius.begin(), radius.end());
    return SizeClasses::species(*lo, *hi);
  }
  return SizeClasses::range_fraction(r_min, r_max, fraction);
}

}  // namespace demix
