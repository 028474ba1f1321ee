#include "demix/engine/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "demix/integrate/integrators.hpp"

namespace demix {

void ForceWorkspace::Block::reserve(std::size_t n) {
  if (n <= capacity) return;
  capacity = std::max(n, 2 * capacity);
  i.resize(capacity);
  j.resize(capacity);
  entry.resize(capacity);
  out.resize(kOutputs * capacity);
}

void ForceWorkspace::ensure_threads(int n) {
  if (blocks_.size() < std::size_t(n)) blocks_.resize(std::size_t(n));
}

namespace {

using contact::ContactState;

/// Rows per block of the pair pass: a block's touching pairs (about 2 per
/// row in a packed bed) and their results stay in the L1 cache.
constexpr std::uint32_t kRowsPerBlock = 64;

/// Adds the wall contacts of particle i to its force f and torque t.
template <class Law>
void wall_contacts(const Law& law, const Particles& p, std::uint32_t i, WallList& wl,
                   const WallSet& walls, double dt, Vec3& f, Vec3& t, std::uint64_t& count,
                   double& max_rel) {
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
                        ++count;
                        max_rel = std::max(max_rel, h / ri);
                      });
}

/// The contact law over every pair entry [e0, e1) of a block of rows, whose
/// first particles are owner[e - e0]. One loop without calls, whose stores
/// do not alias its loads: the compiler vectorises it, the law's branches
/// becoming selects (the same values as scalar code: IEEE operations, no
/// contraction, no reassociation). Entries that do not touch are evaluated
/// with a zero overlap and their results replaced by zeros: their spring is
/// dropped. Writes the spring and the reaction on j of each entry, and into
/// b.out the force on i and arm_i n x F (zero when not touching).
/// Returns the number of touching entries.
template <class Law>
std::size_t pair_kernel(const Law& law, const Particles& p, PairList& pl, std::uint32_t e0,
                        std::uint32_t e1, double dt, ForceWorkspace::Block& b, double& max_rel) {
  const double* __restrict x = components(p.x);
  const double* __restrict v = components(p.v);
  const double* __restrict w = components(p.w);
  const double* __restrict r = p.radius.data();
  const double* __restrict m = p.mass.data();
  const std::uint32_t* __restrict partner = pl.partner.data() + e0;
  double* __restrict spring = components(pl.spring) + 3 * std::size_t(e0);
  double* __restrict reaction_f = components(pl.reaction_force) + 3 * std::size_t(e0);
  double* __restrict reaction_t = components(pl.reaction_torque) + 3 * std::size_t(e0);
  const std::uint32_t* __restrict owner = b.i.data();
  double* __restrict fx = b.column(0);
  double* __restrict fy = b.column(1);
  double* __restrict fz = b.column(2);
  double* __restrict ax = b.column(3);
  double* __restrict ay = b.column(4);
  double* __restrict az = b.column(5);
  double* __restrict ratio = b.column(6);
  std::size_t touching_count = 0;
  const std::size_t ne = e1 - e0;
#pragma GCC ivdep
  for (std::size_t c = 0; c < ne; ++c) {
    const std::size_t i = owner[c], j = partner[c];
    const Vec3 d{x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
    const double ri = r[i], rj = r[j], mi = m[i], mj = m[j];
    const double rs = ri + rj;
    const double d2 = norm2(d);
    const bool touching = d2 < rs * rs;
    const double dist = std::sqrt(d2);
    const Vec3 nrm = dist > 0.0 ? d * (1.0 / dist) : Vec3{0.0, 1.0, 0.0};
    const double h = touching ? rs - dist : 0.0;
    const double arm_i = ri - 0.5 * h, arm_j = rj - 0.5 * h;
    const Vec3 vi{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    const Vec3 vj{v[3 * j], v[3 * j + 1], v[3 * j + 2]};
    const Vec3 wi{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    const Vec3 wj{w[3 * j], w[3 * j + 1], w[3 * j + 2]};
    ContactState s;
    s.n = nrm;
    s.overlap = h;
    s.r_eff = ri * rj / rs;
    s.m_eff = mi * mj / (mi + mj);
    // Contact point velocities: v_i + w_i x d_i with d_i = -arm_i n, and
    // v_j + w_j x d_j with d_j = +arm_j n.
    s.v_rel = vi - vj - arm_i * cross(wi, nrm) - arm_j * cross(wj, nrm);
    s.dt = dt;
    Vec3 sp{spring[3 * c], spring[3 * c + 1], spring[3 * c + 2]};
    const contact::ContactForce cf = law.pair(s, sp);
    // Torques d x F: both arms are along n, so both are multiples of n x F.
    const Vec3 nxf = cross(nrm, cf.force);
    const Vec3 ti = arm_i * nxf, tj = -arm_j * nxf;
    const Vec3 f = touching ? cf.force : Vec3{};
    const Vec3 a = touching ? ti : Vec3{};
    const Vec3 rt = touching ? tj : Vec3{};
    const Vec3 ns = touching ? sp : Vec3{};
    const Vec3 rf = touching ? -cf.force : Vec3{};
    fx[c] = f.x, fy[c] = f.y, fz[c] = f.z;
    ax[c] = a.x, ay[c] = a.y, az[c] = a.z;
    spring[3 * c] = ns.x, spring[3 * c + 1] = ns.y, spring[3 * c + 2] = ns.z;
    reaction_f[3 * c] = rf.x, reaction_f[3 * c + 1] = rf.y, reaction_f[3 * c + 2] = rf.z;
    reaction_t[3 * c] = rt.x, reaction_t[3 * c + 1] = rt.y, reaction_t[3 * c + 2] = rt.z;
    touching_count += touching;
    ratio[c] = touching ? h / std::min(ri, rj) : 0.0;
  }
  double mx = max_rel;
#pragma omp simd reduction(max : mx)
  for (std::size_t c = 0; c < ne; ++c)
    mx = std::max(mx, ratio[c]);
  max_rel = mx;
  return touching_count;
}

template <class Law>
ForceStats compute(const Law& law, Particles& p, NeighborSearch& nb, const WallSet& walls,
                   const Vec3& gravity, double dt, ForceWorkspace& ws) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  const std::uint32_t blocks = (n + kRowsPerBlock - 1) / kRowsPerBlock;
  PairList& pl = nb.pairs;
  WallList& wl = nb.walls;
  std::uint64_t pair_contacts = 0, wall_contacts_total = 0;
  double max_rel = 0.0;
  ws.ensure_threads(omp_get_max_threads());

#pragma omp parallel reduction(+ : pair_contacts, wall_contacts_total) reduction(max : max_rel)
  {
    ForceWorkspace::Block& b = ws.block(omp_get_thread_num());
#pragma omp for schedule(static)
    for (std::uint32_t blk = 0; blk < blocks; ++blk) {
      const std::uint32_t i0 = blk * kRowsPerBlock, i1 = std::min(n, i0 + kRowsPerBlock);
      const std::uint32_t e0 = pl.row_start[i0], e1 = pl.row_start[i1];
      b.reserve(e1 - e0);
      for (std::uint32_t i = i0; i < i1; ++i)
        for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e)
          b.i[e - e0] = i;
      pair_contacts += pair_kernel(law, p, pl, e0, e1, dt, b, max_rel);
      // Each row sums its own pairs in ascending order, then its walls.
      const double* f[3] = {b.column(0), b.column(1), b.column(2)};
      const double* a[3] = {b.column(3), b.column(4), b.column(5)};
      for (std::uint32_t i = i0; i < i1; ++i) {
        Vec3 fi{}, ti{};
        for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
          const std::size_t c = e - e0;
          fi += Vec3{f[0][c], f[1][c], f[2][c]};
          ti -= Vec3{a[0][c], a[1][c], a[2][c]};
        }
        if (wl.row_start[i] != wl.row_start[i + 1])
          wall_contacts(law, p, i, wl, walls, dt, fi, ti, wall_contacts_total, max_rel);
        p.force[i] = fi;
        p.torque[i] = ti;
      }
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
                          const WallSet& walls, const Vec3& gravity, double dt,
                          ForceWorkspace& workspace) {
  return std::visit([&](const auto& l) { return compute(l, p, nb, walls, gravity, dt, workspace); },
                    law);
}

ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt) {
  ForceWorkspace workspace;
  return compute_forces(law, p, nb, walls, gravity, dt, workspace);
}

}  // namespace demix
