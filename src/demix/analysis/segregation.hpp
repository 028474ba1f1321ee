// Segregation measures of Džiugys et al. (2005): the mean height of small,
// large and all particles (Eq. 10), the packed-bed height H_PB and the
// normalised heights <Y> = <y> / H_PB (Eq. 11). y is vertical. See
// docs/analysis.md.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "demix/analysis/size_classes.hpp"
#include "demix/core/vec3.hpp"

namespace demix {

struct SegregationParams {
  /// The box spans [0, box_x] x [0, box_z] in the horizontal plane, m.
  double box_x = 0.2, box_z = 0.2;
  /// The largest radius of the study, m: sets the column grid of H_PB.
  double r_max = 0.015;
  /// "Small" and "large" (size_classes.hpp; a run chooses them with
  /// choose_size_classes). Default: the paper's lowest and highest 20 % of
  /// [0.005, 0.015] m.
  SizeClasses classes = SizeClasses::range_fraction(0.005, 0.015, 0.2);
  /// Columns of the bed-height grid along x and z; 0: round(L / (2 r_max)).
  int columns_x = 0, columns_z = 0;
};

struct SegregationResult {
  /// <y>, Eq. 10, m. NaN for a class that is empty or does not exist.
  double y_small = 0.0, y_large = 0.0, y_all = 0.0;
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
/// The classes are those of params.classes (bounds inclusive); with no classes
/// (equal spheres) the small and large means are NaN and the rest is measured.
class SegregationMeter {
 public:
  /// Throws std::invalid_argument for a non-positive box, a non-positive r_max
  /// or negative column counts.
  explicit SegregationMeter(const SegregationParams& params);

  /// Positions and radii of the same length (else std::invalid_argument).
  SegregationResult measure(std::span<const Vec3> x, std::span<const double> radius);

  const SegregationParams& params() const { return params_; }
  /// The columns used along x and along z.
  int columns_x() const { return nx_; }
  int columns_z() const { return nz_; }

  /// Class tests (public so that other measures and the tests agree with them).
  bool is_small(double r) const { return params_.classes.is_small(r); }
  bool is_large(double r) const { return params_.classes.is_large(r); }

 private:
  SegregationParams params_;
  int nx_ = 1, nz_ = 1;
  std::vector<double> column_top_;  ///< highest top per column; -inf: empty
};

}  // namespace demix
