// Trajectories of a few particles chosen at random (Džiugys et al. 2005,
// Fig. 2 b). See docs/analysis.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

struct TrajectoryRow {
  double t = 0.0;  ///< s
  std::int64_t id = 0;
  Vec3 x{};  ///< m
};

/// Records the positions of `count` particles picked by id at random from a
/// seed. The pick depends only on the set of ids and the seed, not on the order
/// of the particle arrays (the engine may reorder them): the ids are sorted and
/// demix::Rng(seed).below(N) draws distinct ranks. Particles are followed by id.
///
/// Plain data: a checkpoint saves and restores the members as they are.
struct TrajectoryRecorder {
  std::vector<std::int64_t> chosen;  ///< ids, in the order drawn
  std::vector<TrajectoryRow> rows;   ///< per sample, one row per chosen id present

  TrajectoryRecorder() = default;
  /// Throws std::invalid_argument if count > ids.size() or ids repeat.
  TrajectoryRecorder(std::span<const std::int64_t> ids, std::size_t count, std::uint64_t seed);

  /// Appends a row (t, id, x) for each chosen id, in `chosen` order. An id no
  /// longer present (a particle removed by the engine) gets no row. O(N).
  void record(double t, std::span<const std::int64_t> ids, std::span<const Vec3> x);
};

}  // namespace demix
