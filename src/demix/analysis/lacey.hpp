// The Lacey mixing index M (Lacey 1954) of the "small" particles against all
// the others, from the particles' centres in sample cells that tile the box.
// See docs/analysis.md ("Lacey index"). Read-only over the particle arrays.
//
// For the counted cells k (those holding at least min_particles centres), with
// n_k particles of which s_k small, N = Σ n_k, p = Σ s_k / N:
//
//   σ²   = Σ_k (n_k / N) (s_k / n_k − p)²       occupancy-weighted variance
//   σ0²  = p (1 − p)                            every counted cell pure
//   σ_R² = p (1 − p) (N_c − 1) / (N − 1)        the expected σ² of a random
//                                               labelling of the N particles
//                                               (N_c counted cells)
//   M    = (σ0² − σ²) / (σ0² − σ_R²)            0 segregated, 1 random
//
// σ_R² is exact: for K = p N small particles spread at random over the
// counted cells (hypergeometric), E[σ²] = σ_R², so a random mixture has
// E[M] = 1 exactly; for equal cells of n particles it is Lacey's p (1 − p)/n
// with the finite-population factor (N − n)/(N − 1).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "demix/analysis/size_classes.hpp"
#include "demix/core/vec3.hpp"

namespace demix {

struct LaceyResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  /// The index; NaN when fewer than two cells are counted, when the counted
  /// cells hold no small particle or only small ones, or without classes.
  double m = kNaN;
  double p = kNaN;                       ///< fraction of small particles (counted cells)
  double sigma2 = kNaN;                  ///< σ²
  double sigma0_2 = kNaN;                ///< σ0²
  double sigma_r2 = kNaN;                ///< σ_R²
  std::size_t cells = 0, particles = 0;  ///< counted cells N_c and their particles N
};

/// The sample cells' edge for a cell edge of "auto": the cube that a bed at
/// solid fraction 0.6 fills with 16 particles of the mean volume of these
/// (a ~ (16 <V> / 0.6)^(1/3)); 0.0519 m for the paper's radii. Throws
/// std::invalid_argument without particles.
double auto_lacey_cell(std::span<const double> radius);

/// Counts the particles per cell and computes M. Owns reusable count buffers
/// and no state that a checkpoint needs.
///
/// The box [0, box.x] x [0, box.y] x [0, box.z] is tiled by n_k =
/// max(1, round(box_k / cell)) equal cells along each axis (edges box_k / n_k,
/// within a factor 1 ± 1/(2 n_k) of `cell`), so that no cell is cut by a
/// wall. A centre outside the box counts in the nearest cell.
class LaceyMeter {
 public:
  /// Throws std::invalid_argument for a box or cell that is not positive and
  /// finite, more than 1e8 cells, or min_particles = 0.
  LaceyMeter(const Vec3& box, double cell, std::size_t min_particles);

  /// M of the particles at x with these radii (same length, else
  /// std::invalid_argument); "small" by classes.is_small.
  LaceyResult measure(std::span<const Vec3> x, std::span<const double> radius,
                      const SizeClasses& classes);

  const std::array<std::size_t, 3>& cells() const { return n_; }
  /// The cells' edges along x, y, z, m.
  const Vec3& cell_size() const { return h_; }
  std::size_t min_particles() const { return min_particles_; }

 private:
  Vec3 box_;
  std::array<std::size_t, 3> n_{};
  Vec3 h_{};
  std::size_t min_particles_;
  std::vector<std::uint32_t> all_, small_;  ///< per cell
};

}  // namespace demix
