// The force pass: every contact force and torque, plus gravity.
#pragma once

#include <cstdint>
#include <vector>

#include "demix/contact/laws.hpp"
#include "demix/engine/force_workspace.hpp"
#include "demix/geometry/walls.hpp"
#include "demix/integrate/range.hpp"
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

/// What the force pass runs on each block of particles as soon as their
/// forces are final, inside its parallel loop while their data are in cache:
/// an integrator (its correct()), or NoCorrection.
template <class C>
concept Corrector = requires(const C& c, Particles& p, ParticleRange r) {
  c.correct(p, r);
};

/// Forces only.
struct NoCorrection {
  void correct(Particles&, ParticleRange) const {}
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
/// corrector.correct(p, block) runs once for each block of particles whose
/// forces are final. Instantiated (forces.cpp) for NoCorrection and for
/// each integrator of the Integrator variant.
template <Corrector C = NoCorrection>
ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt,
                          ForceWorkspace& workspace, const C& corrector = {});

/// The same with a temporary workspace (tests, tools).
ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt);

}  // namespace demix
