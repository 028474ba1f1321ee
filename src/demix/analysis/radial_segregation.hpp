// Radial segregation in a rotating drum: the mean distance of the particle
// centres from the drum's axis, for the "small" class, the "large" class and
// all particles (docs/analysis.md, "Radial segregation"). In a drum the
// small particles gather in a core near the axis (Dury & Ristow 1997), so
// R_small < R_large once the bed segregates.
//
//   R_c = (1 / N_c) Σ_{i in c} |(x_i − p) − ((x_i − p) · a) a|
//
// for the axis through p along the unit vector a. Read-only over the
// particle arrays.
#pragma once

#include <limits>
#include <span>

#include "demix/analysis/size_classes.hpp"
#include "demix/core/vec3.hpp"

namespace demix {

/// A straight line: a point and a unit direction.
struct Axis {
  Vec3 point;      ///< m
  Vec3 direction;  ///< unit vector
};

struct RadialSegregation {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double r_small = kNaN;  ///< mean distance of the small class from the axis, m; NaN if empty
  double r_large = kNaN;  ///< the same for the large class
  double r_all = kNaN;    ///< the same for every particle; NaN without particles
};

/// The measure for particles at x with these radii (same length, else
/// std::invalid_argument); classes undefined (one radius): only r_all.
RadialSegregation radial_segregation(std::span<const Vec3> x, std::span<const double> radius,
                                     const SizeClasses& classes, const Axis& axis);

}  // namespace demix
