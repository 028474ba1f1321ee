// The force pass: every contact force and torque, plus gravity.
#pragma once

#include <cstdint>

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

/// Computes p.force and p.torque from all contacts (neighbour lists must be
/// valid) and gravity (m/s^2), updating every contact's tangential spring.
///
/// Deterministic whatever the thread count: each pair is evaluated once (half
/// list) by the thread owning its first particle, which adds the force to its
/// own particle and stores the reaction on the entry; a second pass gathers
/// the reactions of each particle in the fixed order of the transposed list.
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
  const std::uint32_t end = wl.row_start[i + 1];
  for (std::uint32_t e = wl.row_start[i]; e < end;) {
    const int group = walls.element(wl.element[e]).group;
    std::uint32_t g_end = e + 1;
    while (g_end < end && walls.element(wl.element[g_end]).group == group)
      ++g_end;
    const bool several = g_end - e > 1;

    bool has_face = false;
    std::uint32_t deepest = end;
    if (several) {
      double deepest_h = 0.0;
      for (std::uint32_t k = e; k < g_end; ++k) {
        const WallHit hit = walls.closest(wl.element[k], p.x[i]);
        const double h = ri - hit.distance;
        if (h <= 0.0) continue;
        if (hit.feature == Feature::kFace)
          has_face = true;
        else if (h > deepest_h)
          deepest = k, deepest_h = h;
      }
    }
    for (std::uint32_t k = e; k < g_end; ++k) {
      const WallHit hit = walls.closest(wl.element[k], p.x[i]);
      const double h = ri - hit.distance;
      const bool face = hit.feature == Feature::kFace;
      const bool accepted = h > 0.0 && (face || !several || (!has_face && k == deepest));
      visit(k, hit, h, accepted);
    }
    e = g_end;
  }
}

ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt);

}  // namespace demix
