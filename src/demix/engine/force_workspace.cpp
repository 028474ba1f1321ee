#include "demix/engine/force_workspace.hpp"

#include <algorithm>

#include "demix/core/free_memory.hpp"

namespace demix {

void ForceWorkspace::Block::reserve_pairs(std::size_t n) {
  if (n <= pair.capacity()) return;
  pair.reserve(n);
  pair_i.resize(pair.capacity());
  pair_j.resize(pair.capacity());
  pair_entry.resize(pair.capacity());
}

void ForceWorkspace::Block::reserve_walls(std::size_t n) {
  if (n <= wall.capacity()) return;
  wall.reserve(n);
  wall_i.resize(wall.capacity());
  wall_entry.resize(wall.capacity());
}

void ForceWorkspace::reserve_entries(std::size_t entries) {
  reaction.reserve(entries + 1);
  if (slot.size() < entries) slot.resize(std::max(entries, 2 * slot.size()));
}

ParticleRecords ForceWorkspace::records(std::size_t n) {
  constexpr std::size_t kLine = 8;                                // doubles per 64-byte line
  const std::size_t place = (4 * n + kLine - 1) / kLine * kLine;  // whole lines
  if (records_.size() < place + 8 * n + kLine) records_.resize(place + 8 * n + kLine);
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(records_.data());
  double* base = records_.data() + (kLine - a / sizeof(double) % kLine) % kLine;
  return {base, base + place};
}

std::size_t ForceWorkspace::memory_bytes() const {
  std::size_t b = reaction.bytes() + slot.capacity() * 4 + records_.capacity() * sizeof(double) +
                  gathered.capacity();
  for (const Block& k : blocks_)
    b += k.pair.bytes() + k.wall.bytes() +
         (k.pair_i.capacity() + k.pair_j.capacity() + k.pair_entry.capacity() +
          k.wall_i.capacity() + k.wall_entry.capacity()) *
             4;
  return b;
}

void ForceWorkspace::release() {
  records_current = false;
  free_memory(blocks_);
  reaction = {};
  free_memory(slot);
  free_memory(records_);
  free_memory(gathered);
}

void ForceWorkspace::LoopSplit::prepare(int threads) {
  const std::size_t t = std::size_t(threads);
  if (speed_.size() != t) speed_.assign(t, 0.0);  // a new team: measured again
  seconds_.assign(t, 0.0);
  share_.assign(t + 1, 0.0);
  const bool known = std::all_of(speed_.begin(), speed_.end(), [](double v) { return v > 0.0; });
  for (std::size_t k = 0; k < t; ++k)
    share_[k + 1] = share_[k] + (known ? speed_[k] : 1.0);
  for (double& v : share_)
    v /= share_[t];
}

std::uint32_t ForceWorkspace::LoopSplit::edge(int t, int threads) const {
  if (t <= 0 || particles == 0) return 0;
  if (t >= threads) return particles;
  const double share = std::size_t(threads) + 1 == share_.size()
                           ? share_[std::size_t(t)]
                           : double(t) / double(threads);  // not prepared for this team
  const double target = cost.back() * share;
  // The block in which the cost reaches the target, and the particle in it.
  const std::size_t b =
      std::size_t(std::upper_bound(cost.begin(), cost.end(), target) - cost.begin()) - 1;
  if (b + 1 >= cost.size()) return particles;
  const std::uint32_t first = std::uint32_t(b) * block,
                      in_block = std::min(particles, first + block) - first;
  const double part = (target - cost[b]) / (cost[b + 1] - cost[b]);
  return std::min(particles, first + std::uint32_t(std::lround(part * in_block)));
}

double ForceWorkspace::LoopSplit::cost_at(std::uint32_t particle) const {
  const std::size_t b = particle / block;
  if (b + 1 >= cost.size()) return cost.back();
  const std::uint32_t first = std::uint32_t(b) * block,
                      in_block = std::min(particles, first + block) - first;
  return cost[b] + (cost[b + 1] - cost[b]) * double(particle - first) / double(in_block);
}

void ForceWorkspace::LoopSplit::learn() {
  // Smoothed over about five passes: a thread that lost its core for a
  // while takes less work for a few steps.
  constexpr double kWeight = 0.2;
  const int threads = int(seconds_.size());
  for (int t = 0; t < threads; ++t) {
    const double work = cost_at(edge(t + 1, threads)) - cost_at(edge(t, threads));
    const double s = seconds_[std::size_t(t)];
    if (work <= 0.0 || s <= 0.0) continue;
    double& v = speed_[std::size_t(t)];
    v = v > 0.0 ? (1.0 - kWeight) * v + kWeight * work / s : work / s;
  }
}

void ForceWorkspace::ensure_threads(int n) {
  if (blocks_.size() < std::size_t(n)) blocks_.resize(std::size_t(n));
}

}  // namespace demix
