#include "demix/analysis/trajectories.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "demix/core/rng.hpp"

namespace demix {

TrajectoryRecorder::TrajectoryRecorder(std::span<const std::int64_t> ids, std::size_t count,
                                       std::uint64_t seed) {
  if (count > ids.size())
    throw std::invalid_argument("TrajectoryRecorder: cannot pick " + std::to_string(count) +
                                " of " + std::to_string(ids.size()) + " particles");
  std::vector<std::int64_t> sorted(ids.begin(), ids.end());
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw std::invalid_argument("TrajectoryRecorder: particle ids repeat");
  Rng rng(seed);
  std::vector<std::uint64_t> ranks;
  while (ranks.size() < count) {
    const std::uint64_t k = rng.below(sorted.size());
    if (std::find(ranks.begin(), ranks.end(), k) == ranks.end()) ranks.push_back(k);
  }
  for (const std::uint64_t k : ranks)
    chosen.push_back(sorted[k]);
}

void TrajectoryRecorder::record(double t, std::span<const std::int64_t> ids,
                                std::span<const Vec3> x) {
  if (ids.size() != x.size())
    throw std::invalid_argument("TrajectoryRecorder: " + std::to_string(ids.size()) + " ids but " +
                                std::to_string(x.size()) + " positions");
  for (const std::int64_t id : chosen) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it != ids.end()) rows.push_back({t, id, x[static_cast<std::size_t>(it - ids.begin())]});
  }
}

}  // namespace demix
