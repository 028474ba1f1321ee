// Time-averaged velocity fields in the x-y, x-z and y-z planes (Džiugys et al.
// 2005, Fig. 4), over the transverse direction and over all samples, in three
// conventions (docs/analysis.md, "Velocity fields"):
//  - conditional: the mean of the in-plane velocity components of every
//    particle whose centre fell in the cell, Σ v / (particle-samples): the
//    mean velocity of the particles that were there (MODEL.md's);
//  - coarse-grained: the time-averaged momentum density over the time-averaged
//    mass density, Σ m v / Σ m over all samples (MercuryCG's; empty samples
//    add nothing to either sum, so this is the mass-weighted conditional mean);
//  - time mean: the mean over all samples of the cell's velocity at each
//    sample (the mean of its particles' velocities then), an empty cell
//    counting as at rest: the Eulerian time average of the velocity field.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

enum class FieldPlane { kXY = 0, kXZ = 1, kYZ = 2 };

/// The two axes (0 = x, 1 = y, 2 = z) spanning a plane, in order.
constexpr std::array<int, 2> plane_axes(FieldPlane p) {
  switch (p) {
    case FieldPlane::kXY:
      return {0, 1};
    case FieldPlane::kXZ:
      return {0, 2};
    default:
      return {1, 2};
  }
}

/// Sums of one plane. Cell (a, b) is element a + n_a * b, a along the plane's
/// first axis, b along its second. Plain data, for checkpoints.
struct PlaneField {
  std::size_t n_a = 0, n_b = 0;
  std::vector<double> sum_a, sum_b;  ///< Σ of the in-plane velocity components, m/s
  std::vector<std::uint64_t> count;  ///< particle-samples in the cell
  /// Σ m v of the in-plane components, in units of the weights (m³ m/s for
  /// the weight r³), and Σ m.
  std::vector<double> msum_a, msum_b, mass;
  /// Σ over samples of the cell's mean in-plane velocity at that sample
  /// (nothing for a sample in which the cell is empty), m/s.
  std::vector<double> tsum_a, tsum_b;
  std::vector<std::uint64_t> occupied;  ///< samples in which the cell held a centre

  std::size_t index(std::size_t a, std::size_t b) const { return a + n_a * b; }
  /// Conditional mean in-plane velocity of a cell, m/s; {0, 0} for an empty cell.
  std::array<double, 2> mean(std::size_t a, std::size_t b) const;
  /// Coarse-grained velocity Σ m v / Σ m, m/s; {0, 0} for an empty cell.
  std::array<double, 2> coarse_grained(std::size_t a, std::size_t b) const;
  /// Time mean over `samples` samples, an empty cell at rest, m/s; {0, 0}
  /// without samples.
  std::array<double, 2> time_mean(std::size_t a, std::size_t b, std::uint64_t samples) const;
};

/// Accumulates the three plane fields over samples. The box is
/// [0, box.x] x [0, box.y] x [0, box.z]; cells are cubes of edge `cell` from the
/// origin, n = ceil(L / cell) along each axis (the last one cut by the wall if L
/// is not a multiple). A particle whose centre is outside the box is ignored in
/// all three planes. Serial and in input order: deterministic.
///
/// Plain data: a checkpoint saves and restores the members as they are.
struct VelocityFieldAccumulator {
  Vec3 box{};
  double cell = 0.01;               ///< m
  std::array<std::size_t, 3> n{};   ///< cells along x, y, z
  std::array<PlaneField, 3> plane;  ///< indexed by FieldPlane
  std::uint64_t samples = 0;

  VelocityFieldAccumulator() = default;
  /// Throws std::invalid_argument for a non-positive box or cell.
  explicit VelocityFieldAccumulator(const Vec3& box_size, double cell_size = 0.01);

  /// Adds one sample (positions in m, velocities in m/s, same length). The
  /// coarse-grained field weighs each particle by radius³ (its mass for one
  /// density); without radii every particle weighs 1.
  void add(std::span<const Vec3> x, std::span<const Vec3> v, std::span<const double> radius = {});

  const PlaneField& field(FieldPlane p) const { return plane[static_cast<int>(p)]; }
  /// Centre of cell k along any axis, m (cells start at the origin).
  double cell_centre(std::size_t k) const { return (static_cast<double>(k) + 0.5) * cell; }
};

}  // namespace demix
