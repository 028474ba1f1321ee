#include "demix/engine/force_workspace.hpp"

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
  std::size_t b = reaction.bytes() + slot.capacity() * 4 + records_.capacity() * sizeof(double);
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
}

void ForceWorkspace::ensure_threads(int n) {
  if (blocks_.size() < std::size_t(n)) blocks_.resize(std::size_t(n));
}

}  // namespace demix
