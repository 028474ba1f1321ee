// Segregation measures of Džiugys et al. (2005): the mean height of small,
// large and all particles (Eq. 10), the packed-bed height H_PB and the
// normalised heights <Y> = <y> / H_PB (Eq. 11). y is vertical. See
// docs/analysis.md.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

struct SegregationParams {
  /// The box spans [0, box_x] x [0, box_z] in the horizontal plane, m.
  double box_x = 0.2, box_z = 0.2;
  /// The radius range of the study (given, not taken from the sample), m.
  double r_min = 0.005, r_max = 0.015;
  /// "Small": r in [r_min, r_min + f (r_max - r_min)]; "large": r in
  /// [r_max - f (r_max - r_min), r_max]. The paper's f = 0.2.
  double class_fraction = 0.2;
  /// Columns of the bed-height grid along x and z; 0: round(L / (2 r_max)).
  int columns_x = 0, columns_z = 0;
};

struct SegregationResult {
  double y_small = 0.0, y_large = 0.0, y_all = 0.0;  ///< <y>, Eq. 10, m (NaN: class empty)
  double h_pb = 0.0;                                 ///< bed height H_PB, m (NaN: no particles)
  double Y_small = 0.0, Y_large = 0.0, Y_all = 0.0;  ///< <Y> = <y> / H_PB, Eq. 11
  std::size_t n_small = 0, n_large = 0, n_all = 0;
  int columns_x = 0, columns_z = 0;  ///< the column grid used
  int columns_occupied = 0;          ///< columns holding at least one centre
};

/// Computes the segregation measures. Owns a small reusable column buffer and no
/// state that a checkpoint needs.
///
/// H_PB: the x-z plane is cut into columns_x x columns_z equal columns; in each
/// column that holds particle centres the highest particle top (y + r) is taken,
/// and H_PB is their mean. A centre outside [0, box_x] x [0, box_z] (a sphere
/// pressed slightly into a wall) counts in the nearest edge column.
///
/// Class bounds are inclusive, with a slack of 1e-12 (r_max - r_min) so that a
/// radius written as exactly 0.007 m falls in [0.005, 0.007] despite the
/// rounding of 0.005 + 0.2 * 0.01.
class SegregationMeter {
 public:
  /// Throws std::invalid_argument for a non-positive box or an empty or
  /// inverted radius range.
  explicit SegregationMeter(const SegregationParams& params);

  /// Positions and radii of the same length (else std::invalid_argument).
  SegregationResult measure(std::span<const Vec3> x, std::span<const double> radius);

  const SegregationParams& params() const { return params_; }
  /// The columns used along x and along z.
  int columns_x() const { return nx_; }
  int columns_z() const { return nz_; }

  /// Class tests (public so that other measures and the tests agree with them).
  bool is_small(double r) const { return r >= params_.r_min - slack_ && r <= small_hi_ + slack_; }
  bool is_large(double r) const { return r >= large_lo_ - slack_ && r <= params_.r_max + slack_; }

 private:
  SegregationParams params_;
  int nx_ = 1, nz_ = 1;
  double small_hi_ = 0.0, large_lo_ = 0.0, slack_ = 0.0;
  std::vector<double> column_top_;  ///< highest top per column; -inf: empty
};

}  // namespace demix
