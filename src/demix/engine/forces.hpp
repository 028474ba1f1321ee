// The force pass: every contact force and torque, plus gravity.
#pragma once

#include <cstdint>
#include <vector>

#include "demix/contact/laws.hpp"
#include "demix/geometry/walls.hpp"
#include "demix/neighbor/neighbor_list.hpp"
#include "demix/particles/particles.hpp"

namespace demix {

/// What the force pass saw.
struct ForceStats {
  std::uint64_t pair_contacts = 0;
  std::uint64_t wall_contacts = 0;
  /// Largest overlap of the pass relative to the smaller radius (pairs) or
  /// the particle's radius (walls).
  double max_relative_overlap = 0;
  std::uint64_t contacts() const { return pair_contacts + wall_contacts; }
};

/// Walks the wall-list entries of particle i and says which are contacts:
/// visit(k, hit, overlap, accepted) for every entry k of the row.
///
/// A group (one body, or one plane) may touch i on several of its rectangles;
/// face contacts are all taken, while an edge or corner contact is taken only
/// if it is the group's deepest and the group has no face contact: a sphere on
/// the convex corner of a body is pushed once, not once per rectangle that
/// shares the edge.
template <class Visit>
void for_each_wall_entry(const Particles& p, std::uint32_t i, const WallList& wl,
                         const WallSet& walls, Visit&& visit) {
  const double ri = p.radius[i];
  const Vec3 xi = p.x[i];
  const std::uint32_t end = wl.row_start[i + 1];
  // Each closest point is computed once; a group with more candidates than
  // the buffer holds (a body of many rectangles) computes them twice.
  constexpr std::uint32_t kBuffer = 8;
  WallHit hits[kBuffer];
  for (std::uint32_t e = wl.row_start[i]; e < end;) {
    const int group = walls.element(wl.element[e]).group;
    std::uint32_t g_end = e + 1;
    while (g_end < end && walls.element(wl.element[g_end]).group == group)
      ++g_end;
    if (g_end - e == 1) {  // the usual case: one plane, or one rectangle of a body
      const WallHit hit = walls.closest(wl.element[e], xi);
      const double h = ri - hit.distance;
      visit(e, hit, h, h > 0.0);
      e = g_end;
      continue;
    }
    const bool buffered = g_end - e <= kBuffer;
    const auto hit_of = [&](std::uint32_t k) {
      return buffered ? hits[k - e] : walls.closest(wl.element[k], xi);
    };
    bool has_face = false;
    std::uint32_t deepest = end;
    double deepest_h = 0.0;
    for (std::uint32_t k = e; k < g_end; ++k) {
      const WallHit hit = walls.closest(wl.element[k], xi);
      if (buffered) hits[k - e] = hit;
      const double h = ri - hit.distance;
      if (h <= 0.0) continue;
      if (hit.feature == Feature::kFace)
        has_face = true;
      else if (h > deepest_h)
        deepest = k, deepest_h = h;
    }
    for (std::uint32_t k = e; k < g_end; ++k) {
      const WallHit hit = hit_of(k);
      const double h = ri - hit.distance;
      const bool face = hit.feature == Feature::kFace;
      visit(k, hit, h, h > 0.0 && (face || (!has_face && k == deepest)));
    }
    e = g_end;
  }
}

/// Scratch of the force pass, kept from step to step so that the step loop
/// does not allocate once it has warmed up. It holds nothing a checkpoint
/// needs: every pass overwrites what it reads.
class ForceWorkspace {
 public:
  /// A growable structure of arrays: `columns` arrays of doubles of equal
  /// length, plus index columns.
  struct Columns {
    std::vector<double> data;
    std::size_t capacity = 0;
    void reserve(std::size_t n, std::size_t columns);
    double* column(std::size_t k) { return data.data() + k * capacity; }
  };
  /// One thread's buffers for one block of rows: its touching pairs and wall
  /// contacts, listed in order, with what the contact law returned for each.
  struct Block {
    std::vector<std::uint32_t> pair_i, pair_j, pair_entry;
    /// Per touching pair: x_i - x_j (3), its square norm, r_i, r_j, spring
    /// in (3), then force on i (3), arm_i n x F (3), spring out (3), overlap
    /// / smaller radius (1).
    Columns pair;
    static constexpr std::size_t kPairColumns = 19;
    static constexpr std::size_t kPairOut = 9;  ///< first output column (force)
    std::vector<std::uint32_t> wall_i, wall_entry;
    /// Per wall contact: normal (3), overlap (1), wall velocity (3), spring
    /// in (3), then force (3), arm n x F (3), spring out (3), overlap /
    /// radius (1).
    Columns wall;
    static constexpr std::size_t kWallColumns = 20;
    static constexpr std::size_t kWallOut = 10;  ///< first output column (force)
    void reserve_pairs(std::size_t n);
    void reserve_walls(std::size_t n);
  };
  /// Buffers of thread t (grown when more threads run).
  Block& block(int t) { return blocks_[std::size_t(t)]; }
  void ensure_threads(int n);
  /// Bytes held (capacities).
  std::size_t memory_bytes() const;
  /// Frees every buffer (the next pass allocates them again): the step does
  /// it before a list rebuild, so that the two peaks of memory do not add.
  void release();

  /// The reactions on the second particle of the touching pairs, force (3)
  /// and torque (3), one slot per pair: the pairs of the block of rows that
  /// starts at entry e0 take slots e0, e0 + 1, ...; slot `entries` stays
  /// zero. slot[e] is the slot of entry e, the zero one if it does not touch.
  Columns reaction;
  std::vector<std::uint32_t> slot;
  void reserve_entries(std::size_t entries);

 private:
  std::vector<Block> blocks_;
};

/// Work to do on particles [begin, end) as soon as their forces are final,
/// inside the force pass's parallel loop, while their data are in cache (the
/// integrator's corrector). A function pointer and its context: no allocation.
struct ForcesDone {
  void (*call)(void* context, std::size_t begin, std::size_t end) = nullptr;
  void* context = nullptr;
  void operator()(std::size_t begin, std::size_t end) const {
    if (call) call(context, begin, end);
  }
};

/// Computes p.force and p.torque from all contacts (neighbour lists must be
/// valid) and gravity (m/s^2), updating every contact's tangential spring.
///
/// Deterministic whatever the thread count: each pair is evaluated once (half
/// list) by the thread owning its first particle, which adds the force to its
/// own particle and stores the reaction in the pair's slot; a second pass
/// gathers the reactions of each particle in the fixed order of the
/// transposed list.
/// The force on i is summed in the same order for any number of threads: its
/// own row (ascending j), its walls (ascending element), the reactions
/// (ascending entry), gravity.
///
/// The pairs of a block of rows are evaluated in a loop the compiler
/// vectorises (the contact law is inlined and its branches become selects):
/// first the block's touching pairs are listed, then the law runs over them,
/// then each row sums its own results in order.
/// `done` is called once for each block of particles whose forces are final.
ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt,
                          ForceWorkspace& workspace, ForcesDone done = {});

/// The same with a temporary workspace (tests, tools).
ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt);

}  // namespace demix
