#include "demix/analysis/radial_segregation.hpp"

#include <stdexcept>
#include <string>

namespace demix {

RadialSegregation radial_segregation(std::span<const Vec3> x, std::span<const double> radius,
                                     const SizeClasses& classes, const Axis& axis) {
  if (x.size() != radius.size())
    throw std::invalid_argument("radial_segregation: " + std::to_string(x.size()) +
                                " positions but " + std::to_string(radius.size()) + " radii");
  double sum_all = 0.0, sum_small = 0.0, sum_large = 0.0;
  std::size_t n_small = 0, n_large = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 d = x[i] - axis.point;
    const double dist = norm(d - axis.direction * dot(d, axis.direction));
    sum_all += dist;
    if (!classes.defined()) continue;
    if (classes.is_small(radius[i])) sum_small += dist, ++n_small;
    if (classes.is_large(radius[i])) sum_large += dist, ++n_large;
  }
  RadialSegregation s;
  if (!x.empty()) s.r_all = sum_all / double(x.size());
  if (n_small > 0) s.r_small = sum_small / double(n_small);
  if (n_large > 0) s.r_large = sum_large / double(n_large);
  return s;
}

}  // namespace demix
