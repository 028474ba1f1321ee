#include "demix/engine/forces.hpp"

#include <algorithm>
#include <cmath>

namespace demix {

namespace {

using contact::ContactState;

/// Adds the wall contacts of particle i to its force f and torque t.
template <class Law>
void wall_contacts(const Law& law, const Particles& p, std::uint32_t i, WallList& wl,
                   const WallSet& walls, double dt, Vec3& f, Vec3& t, ForceStats& stats) {
  const double ri = p.radius[i];
  for_each_wall_entry(p, i, wl, walls,
                      [&](std::uint32_t k, const WallHit& hit, double h, bool accepted) {
                        if (!accepted) {
                          wl.spring[k] = Vec3{};
                          return;
                        }
                        const double arm = ri - 0.5 * h;  // centre to the middle of the overlap
                        ContactState s;
                        s.n = hit.normal;
                        s.overlap = h;
                        s.r_eff = ri;
                        s.m_eff = p.mass[i];
                        s.v_rel = p.v[i] - arm * cross(p.w[i], hit.normal) - hit.velocity;
                        s.dt = dt;
                        const contact::ContactForce cf = law.wall(s, wl.spring[k]);
                        f += cf.force;
                        t -= arm * cross(hit.normal, cf.force);
                        ++stats.wall_contacts;
                        stats.max_relative_overlap = std::max(stats.max_relative_overlap, h / ri);
                      });
}

template <class Law>
ForceStats compute(const Law& law, Particles& p, NeighborSearch& nb, const WallSet& walls,
                   const Vec3& gravity, double dt) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  PairList& pl = nb.pairs;
  WallList& wl = nb.walls;
  std::uint64_t pair_contacts = 0, wall_contacts_total = 0;
  double max_rel = 0.0;

#pragma omp parallel reduction(+ : pair_contacts, wall_contacts_total) reduction(max : max_rel)
  {
#pragma omp for schedule(static)
    for (std::uint32_t i = 0; i < n; ++i) {
      const Vec3 xi = p.x[i], vi = p.v[i], wi = p.w[i];
      const double ri = p.radius[i], mi = p.mass[i];
      Vec3 fi{}, ti{};
      for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
        const std::uint32_t j = pl.partner[e];
        const Vec3 d = xi - p.x[j];
        const double rs = ri + p.radius[j];
        const double d2 = norm2(d);
        if (d2 >= rs * rs) {
          pl.spring[e] = Vec3{};
          pl.reaction_force[e] = Vec3{};
          pl.reaction_torque[e] = Vec3{};
          continue;
        }
        const double dist = std::sqrt(d2);
        const Vec3 nrm = dist > 0.0 ? d * (1.0 / dist) : Vec3{0.0, 1.0, 0.0};
        const double h = rs - dist;
        const double arm_i = ri - 0.5 * h, arm_j = p.radius[j] - 0.5 * h;
        ContactState s;
        s.n = nrm;
        s.overlap = h;
        s.r_eff = ri * p.radius[j] / rs;
        s.m_eff = mi * p.mass[j] / (mi + p.mass[j]);
        // Contact point velocities: v_i + w_i x d_i with d_i = -arm_i n, and
        // v_j + w_j x d_j with d_j = +arm_j n.
        s.v_rel = vi - p.v[j] - arm_i * cross(wi, nrm) - arm_j * cross(p.w[j], nrm);
        s.dt = dt;
        const contact::ContactForce cf = law.pair(s, pl.spring[e]);
        // Torques d x F: both arms are along n, so both are multiples of n x F.
        const Vec3 nxf = cross(nrm, cf.force);
        fi += cf.force;
        ti -= arm_i * nxf;
        pl.reaction_force[e] = -cf.force;
        pl.reaction_torque[e] = -arm_j * nxf;
        ++pair_contacts;
        max_rel = std::max(max_rel, h / std::min(ri, p.radius[j]));
      }
      ForceStats ws;
      wall_contacts(law, p, i, wl, walls, dt, fi, ti, ws);
      wall_contacts_total += ws.wall_contacts;
      max_rel = std::max(max_rel, ws.max_relative_overlap);
      p.force[i] = fi;
      p.torque[i] = ti;
    }

    // Gather the reactions in the fixed order of the transposed list.
#pragma omp for schedule(static)
    for (std::uint32_t j = 0; j < n; ++j) {
      Vec3 f = p.force[j], t = p.torque[j];
      for (std::uint32_t c = pl.col_start[j]; c < pl.col_start[j + 1]; ++c) {
        const std::uint32_t e = pl.col_entry[c];
        f += pl.reaction_force[e];
        t += pl.reaction_torque[e];
      }
      p.force[j] = f + p.mass[j] * gravity;
      p.torque[j] = t;
    }
  }
  ForceStats stats;
  stats.pair_contacts = pair_contacts;
  stats.wall_contacts = wall_contacts_total;
  stats.max_relative_overlap = max_rel;
  return stats;
}

}  // namespace

ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt) {
  return std::visit([&](const auto& l) { return compute(l, p, nb, walls, gravity, dt); }, law);
}

}  // namespace demix
