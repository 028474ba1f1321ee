// The force pass: every contact force and torque, plus gravity.
#pragma once

#include <cstdint>
#include <vector>

#include "demix/contact/laws.hpp"
#include "demix/engine/force_workspace.hpp"
#include "demix/geometry/mesh_contact.hpp"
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

/// The end of particle i's wall-element entries: its mesh entries (ids from
/// WallSet::size() on) follow them.
inline std::uint32_t wall_elements_end(std::uint32_t i, const WallList& wl, const WallSet& walls) {
  std::uint32_t end = wl.row_start[i + 1];
  while (end > wl.row_start[i] && wl.element[end - 1] >= walls.size())
    --end;
  return end;
}

/// Walks the wall-element entries of particle i (planes and rectangles) and
/// says which are contacts: visit(k, hit, overlap, accepted) for every such
/// entry k of the row.
///
/// A group (one body, or one plane) may touch i on several of its rectangles;
/// face contacts are all taken, while an edge or corner contact is taken only
/// if it is the group's deepest and the group has no face contact: a sphere on
/// the convex corner of a body is pushed once, not once per rectangle that
/// shares the edge.
///
/// From entry `first` of the row on if given (the start of a group).
template <class Visit>
void for_each_wall_entry(const Particles& p, std::uint32_t i, const WallList& wl,
                         const WallSet& walls, Visit&& visit, std::uint32_t first = ~0u) {
  const double ri = p.radius[i];
  const Vec3 xi = p.x[i];
  const std::uint32_t end = wall_elements_end(i, wl, walls);
  // Each closest point is computed once; a group with more candidates than
  // the buffer holds (a body of many rectangles) computes them twice. The
  // buffer is left uninitialised (a union with an empty constructor): a
  // row would otherwise clear its 8 x 88 bytes every step, which took a
  // sixth of this function's time.
  constexpr std::uint32_t kBuffer = 8;
  union HitBuffer {
    HitBuffer() {}
    WallHit at[kBuffer];
  } hits;
  for (std::uint32_t e = first == ~0u ? wl.row_start[i] : first; e < end;) {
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
      return buffered ? hits.at[k - e] : walls.closest(wl.element[k], xi);
    };
    bool has_face = false;
    std::uint32_t deepest = end;
    double deepest_h = 0.0;
    for (std::uint32_t k = e; k < g_end; ++k) {
      const WallHit hit = walls.closest(wl.element[k], xi);
      if (buffered) hits.at[k - e] = hit;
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

/// A contact of a particle with a mesh body, in the world frame.
struct MeshWallContact {
  Vec3 point;          ///< on the surface, m
  Vec3 normal;         ///< unit, from the surface towards the centre
  double overlap = 0;  ///< m (> 0)
  Vec3 velocity;       ///< the body's velocity at the point, m/s
};

/// Walks the mesh entries of particle i (the contact regions of the mesh
/// bodies near it, after its wall-element entries) and says which hold a
/// contact: for each body, the contacts of mesh_contacts (geometry/
/// mesh_contact.hpp) with the row's candidate triangles of that body, the
/// particle's centre mapped into the body frame; visit(k, contact, true) for
/// the entry k of each contact's region (the contact mapped back into the
/// world, with the rigid-body velocity of its point), visit(k, {}, false) for
/// the entries without one; body_done() after each body's entries.
template <class Visit, class BodyDone>
void for_each_mesh_contact(const Particles& p, std::uint32_t i, const WallList& wl,
                           const WallSet& walls, MeshRowScratch& s, Visit&& visit,
                           BodyDone&& body_done) {
  std::uint32_t c = wl.mesh_start[i];
  const std::uint32_t c_end = wl.mesh_start[i + 1];
  if (c == c_end) return;
  std::uint32_t k = wall_elements_end(i, wl, walls);
  const std::uint32_t k_end = wl.row_start[i + 1];
  while (c < c_end) {
    const int b = walls.body_of_triangle(wl.mesh_triangle[c]);
    const TriangleMesh& mesh = *walls.mesh(b);
    const std::uint32_t base = walls.triangle_base(b);
    const std::uint32_t last = base + std::uint32_t(mesh.triangle_count());
    s.local.clear();
    for (; c < c_end && wl.mesh_triangle[c] < last; ++c)
      s.local.push_back(wl.mesh_triangle[c] - base);
    const Pose& pose = walls.body_pose(b);
    s.found.clear();
    mesh_contacts(mesh, pose.to_body(p.x[i]), p.radius[i], s.local, s.found, s.contacts);
    // The body's entries and its contacts, both ascending by region.
    const std::uint32_t key0 = walls.key_base(b);
    const std::uint32_t key_end = key0 + std::uint32_t(mesh.key_count());
    std::size_t f = 0;
    for (; k < k_end && wl.element[k] < key_end; ++k) {
      const std::uint32_t key = wl.element[k] - key0;
      while (f < s.found.size() && s.found[f].key < key)
        ++f;
      if (f == s.found.size() || s.found[f].key != key) {
        visit(k, MeshWallContact{}, false);
        continue;
      }
      const MeshContact& mc = s.found[f++];
      MeshWallContact w;
      w.point = pose.to_world(mc.point);
      w.normal = pose.direction_to_world(mc.normal);
      w.overlap = mc.overlap;
      w.velocity = walls.body_twist(b).at(w.point);
      visit(k, w, true);
    }
    body_done();
  }
}

/// What the force pass runs on each block of particles as soon as their
/// forces are final, inside its parallel loop while their data are in cache:
/// an integrator (its correct()), or NoCorrection.
template <class C>
concept Corrector = requires(const C& c, Particles& p, ParticleRange r) {
  c.correct(p, r);
};

/// The next step's predictor, run by the force pass on each block right
/// after its corrector, while the block's particles are in cache: a step
/// then reads and writes the particles' state once instead of twice
/// (Simulation::advance). The pass does not predict when its deepest
/// relative overlap exceeds overlap_limit (the caller looks at that state),
/// nor without a predictor (NoCorrection). Where it does, it also measures
/// the next step's list check and fills the next pass's particle records.
struct Lookahead {
  double overlap_limit = 0.0;  ///< in
  bool predicted = false;      ///< out: the particles are at the next step's prediction
  double moved = 0.0;  ///< out, if predicted: the largest distance a particle has moved since the
                       ///< last list build, m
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
/// transposed list. On a large bed (kLargeBedParticles), a block of
/// particles whose reactions all come from rows its thread has summed is
/// gathered in the rows' loop, right after its own rows (the reactions
/// still in cache); the others in the second pass.
/// The force on i is summed in the same order for any number of threads: its
/// own row (ascending j), its walls (ascending element), the reactions
/// (ascending entry), gravity.
///
/// The pairs of a block of rows are evaluated in a loop the compiler
/// vectorises (the contact law is inlined and its branches become selects):
/// first the block's touching pairs are listed, then the law runs over them,
/// then each row sums its own results in order.
/// corrector.correct(p, block) runs once for each block of particles whose
/// forces are final, followed by corrector.predict(p, block) if `next` is
/// given (Lookahead; not under a rank share). Instantiated (forces.cpp) for
/// NoCorrection and for each integrator of the Integrator variant.
template <Corrector C = NoCorrection>
ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt,
                          ForceWorkspace& workspace, const C& corrector = {},
                          Lookahead* next = nullptr);

/// The particle records that compute_forces() reads for `law` (x and radius;
/// v, w and mass where the law's own kernel reads them), room for n
/// particles in `workspace`; both null where the build has no AVX-512
/// listing. A caller that fills them (detail::fill_records) with the
/// particles as they will be at the force pass sets
/// workspace.records_current, and the pass does not fill them again.
ParticleRecords force_records(const contact::ContactLaw& law, ForceWorkspace& workspace,
                              std::size_t n);

/// The same with a temporary workspace (tests, tools).
ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt);

}  // namespace demix
