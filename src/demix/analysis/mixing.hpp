// Mixing measures of Džiugys et al. (2005), Sect. 3: the local mean velocity
// (Eq. 4), the velocity fluctuation (Eq. 3), the time-dependent mixing
// parameters Π_x, Π_y, Π_z, Π (Eqs. 6-7) and their time averages P_B (Eqs. 8-9).
//
// Read-only over the particle arrays; units SI (m, m/s). See docs/analysis.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// One sample of the mixing parameters.
struct MixingResult {
  /// (1/N) Σ_i v'_{k,i}² for k = x, y, z: the squares of Π_x, Π_y, Π_z, m²/s².
  /// Kept exactly as summed, so that P_B (Eq. 8) averages these and not the
  /// square of a square root.
  Vec3 mean_sq{};
  double pi_x = 0.0, pi_y = 0.0, pi_z = 0.0;  ///< Eq. 6, m/s
  double pi = 0.0;                            ///< Eq. 7, m/s
  std::size_t n = 0;                          ///< particles measured
};

/// Computes Π (Eqs. 3-7) for a set of particles.
///
///   V_i = mean of v_j over all j (i included) with |x_j - x_i| <= R_V   (Eq. 4)
///   v'_i = v_i - V_i                                                   (Eq. 3)
///   Π_k = sqrt( (1/N) Σ_i v'_{k,i}² ),  Π = sqrt(Π_x² + Π_y² + Π_z²)   (Eqs. 6-7)
///
/// The R_V neighbours are found with a cell grid over the particles' bounding
/// box (cell edge >= R_V, so the neighbours of a particle lie in its own and the
/// 26 adjacent cells): O(N) for a bed of bounded density. The number of cells is
/// capped at about 4N, enlarging the cells if the bounding box is sparse (a
/// particle far away), so memory stays O(N).
///
/// Deterministic: each particle's sum runs over the cells in a fixed order and
/// within a cell in input order; the sums over particles are serial in input
/// order. The result is bit-identical for any OpenMP thread count.
///
/// The object owns reusable buffers (no allocation after the first call of a
/// given size); it holds no state that a checkpoint needs.
class MixingMeter {
 public:
  /// r_v: the averaging radius R_V, m (> 0 and finite). The paper gives no
  /// value; MODEL.md chose twice the largest radius, 0.03 m, the default of a
  /// scenario. Throws std::invalid_argument otherwise.
  explicit MixingMeter(double r_v);

  /// Π of particles at positions x with velocities v (same length). Throws
  /// std::invalid_argument if the lengths differ or a position is not finite.
  /// No particles: all zero.
  MixingResult measure(std::span<const Vec3> x, std::span<const Vec3> v);

  /// V_i of the last measure() call, in input order, m/s.
  std::span<const Vec3> local_mean_velocity() const { return local_mean_; }
  /// Number of particles (i included) within R_V of particle i, last call.
  std::span<const std::uint32_t> neighbour_count() const { return neighbour_count_; }
  /// The cell grid of the last call: cells along x, y, z.
  std::array<std::size_t, 3> grid_cells() const { return {n_[0], n_[1], n_[2]}; }

  double r_v() const { return r_v_; }

 private:
  void build_cells(std::span<const Vec3> x);

  double r_v_;
  // Grid of the last call.
  Vec3 lo_{};
  std::size_t n_[3] = {1, 1, 1};
  double inv_h_[3] = {0.0, 0.0, 0.0};
  // Reusable buffers, 36 bytes per particle (and 4 per cell): the particles'
  // positions and velocities are read where they are, through sorted_index_.
  std::vector<std::uint32_t> cell_of_;       ///< cell of particle i (input order)
  std::vector<std::uint32_t> cell_start_;    ///< first sorted slot of each cell; size cells + 1
  std::vector<std::uint32_t> sorted_index_;  ///< input index of each sorted slot
  std::vector<Vec3> local_mean_;             ///< V_i, input order
  std::vector<std::uint32_t> neighbour_count_;
};

/// P_B, Eqs. 8-9.
struct PbResult {
  double pb_x = 0.0, pb_y = 0.0, pb_z = 0.0;  ///< Eq. 8, m/s
  double pb = 0.0;                            ///< Eq. 9, m/s
};

/// Time average of Π_x², Π_y², Π_z² over the samples of the production run,
/// Eq. 8 in its left-hand form: P_B,k = sqrt( (1/(t2-t1)) ∫ Π_k(t)² dt ).
///
/// Our choice: the integral is the trapezoid rule over the sample times, with
/// t1 the first and t2 the last sample added. For equal sample intervals this is
/// the plain mean with half weight on the first and the last sample; it is exact
/// for Π_k² linear in time between samples, and for any sample spacing.
///
/// Plain data: a checkpoint saves and restores the members as they are.
struct PbAccumulator {
  std::uint64_t samples = 0;
  double t_first = 0.0;  ///< s
  double t_last = 0.0;   ///< s
  Vec3 last_mean_sq{};   ///< Π_k² of the last sample, m²/s²
  Vec3 integral{};       ///< trapezoid ∫ Π_k² dt from t_first to t_last, m²/s

  /// Adds the sample at time t (s). Times must increase strictly: throws
  /// std::invalid_argument otherwise.
  void add(double t, const MixingResult& m);

  /// P_B of the samples so far. One sample: that sample's Π. None: NaN.
  PbResult result() const;
};

}  // namespace demix
