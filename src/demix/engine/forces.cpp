#include "demix/engine/forces.hpp"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <type_traits>
#include <utility>

#include "demix/core/team.hpp"
#include "demix/engine/detail/force_kernels.hpp"
#include "demix/engine/flush_denormals.hpp"
#include "demix/integrate/integrators.hpp"

// "The loop's iterations do not depend on each other through memory": lets
// g++ vectorise a kernel whose stores go to other arrays than its loads,
// without run-time alias checks. (clang, used for the sanitizer build, gets
// nothing: its equivalent warns wherever it cannot vectorise, as at -O1.)
#if defined(__GNUC__) && !defined(__clang__)
#define DEMIX_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define DEMIX_INDEPENDENT_ITERATIONS
#endif

namespace demix {

using contact::ContactState;
using Block = ForceWorkspace::Block;

std::size_t detail::list_touching_pairs_scalar(const Particles& p, PairList& pl, std::uint32_t i0,
                                               std::uint32_t i1, Block& b, std::uint32_t* slot,
                                               std::uint32_t zero_slot) {
  const std::uint32_t e0 = pl.row_start[i0];
  std::uint32_t* __restrict bi = b.pair_i.data();
  std::uint32_t* __restrict bj = b.pair_j.data();
  std::uint32_t* __restrict be = b.pair_entry.data();
  const PairColumns col = b.pair.columns();  // a local copy: its pointers in registers
  std::size_t nc = 0;
  for (std::uint32_t i = i0; i < i1; ++i) {
    const Vec3 xi = p.x[i];
    const double ri = p.radius[i];
    for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
      const std::uint32_t j = pl.partner[e];
      const double rj = p.radius[j];
      const double rs = ri + rj;
      const Vec3 d = xi - p.x[j];
      const double d2 = norm2(d);
      const bool touching = d2 < rs * rs;
      // Written always, kept only when touching: no branch to mispredict.
      col.d.store(nc, d);
      col.d2[nc] = d2;
      col.radius_i[nc] = ri;
      col.radius_j[nc] = rj;
      col.spring_in.store(nc, pl.spring[e]);
      bi[nc] = i, bj[nc] = j, be[nc] = e;
      slot[e] = touching ? e0 + std::uint32_t(nc) : zero_slot;
      nc += touching;
      if (!touching) pl.spring[e] = Vec3{};
    }
  }
  return nc;
}

#if DEMIX_AVX512_LISTING
namespace {

/// The place records (x, y, z, radius) of particles idx[0..7] (lanes
/// outside m: lane 0's) as four vectors: eight 32-byte loads and a 4 x 8
/// transpose (eight shuffles) instead of four gathers.
[[gnu::always_inline]] inline void load_places(__mmask8 m, const std::uint32_t* idx,
                                               const double* place, __m512d& x, __m512d& y,
                                               __m512d& z, __m512d& r) {
  const auto record = [&](int k) { return place + 4 * std::size_t(idx[(m >> k) & 1 ? k : 0]); };
  // Records k and k + 4 in the low and high halves: two masked loads (a
  // masked-off lane never faults, so record(k + 4) - 4 may precede the array).
  const auto two = [&](int k) {
    return _mm512_mask_loadu_pd(_mm512_maskz_loadu_pd(0x0f, record(k)), 0xf0, record(k + 4) - 4);
  };
  const __m512d z0 = two(0), z1 = two(1), z2 = two(2), z3 = two(3);
  const __mmask8 all = 0xff;
  const __m512d t0 = _mm512_maskz_unpacklo_pd(all, z0, z1);  // x0 x1 z0 z1 x4 x5 z4 z5
  const __m512d t1 = _mm512_maskz_unpackhi_pd(all, z0, z1);  // y0 y1 r0 r1 y4 y5 r4 r5
  const __m512d t2 = _mm512_maskz_unpacklo_pd(all, z2, z3);
  const __m512d t3 = _mm512_maskz_unpackhi_pd(all, z2, z3);
  const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  x = _mm512_permutex2var_pd(t0, even, t2), z = _mm512_permutex2var_pd(t0, odd, t2);
  y = _mm512_permutex2var_pd(t1, even, t3), r = _mm512_permutex2var_pd(t1, odd, t3);
}

}  // namespace

std::size_t detail::list_touching_pairs_avx512(PairList& pl, const std::uint32_t* rows,
                                               const ParticleRecords& records, std::uint32_t i0,
                                               std::uint32_t i1, Block& b, std::uint32_t* slot,
                                               std::uint32_t zero_slot) {
  const std::uint32_t e0 = pl.row_start[i0], e1 = pl.row_start[i1];
  const double* place = records.place;
  const std::uint32_t ahead = records.prefetch_ahead;
  // The runs of eight that start below prefetch_end prefetch: the run
  // `ahead` entries on from theirs still lies in the list. None without
  // `ahead`, or on a list shorter than ahead + 8 entries.
  const std::uint32_t prefetch_end =
      ahead && pl.entries() >= ahead + 8 ? std::uint32_t(pl.entries()) - ahead - 7 : 0;
  double* spring = components(pl.spring);
  std::uint32_t* bi = b.pair_i.data();
  std::uint32_t* bj = b.pair_j.data();
  std::uint32_t* be = b.pair_entry.data();
  const PairColumns col = b.pair.columns();  // a local copy: its pointers in registers
  // Deinterleaving x0 y0 z0 x1 ... (three registers) into x, y and z.
  const __m512i gx1 = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0);
  const __m512i gx2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13);
  const __m512i gy1 = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0);
  const __m512i gy2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14);
  const __m512i gz1 = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0);
  const __m512i gz2 = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i zero_slots = _mm256_set1_epi32(int(zero_slot));
  const __m512d zero = _mm512_setzero_pd();
  std::size_t nc = 0;
  // Entries e .. e+7 (lanes m): inlined twice, for the whole runs of eight
  // (m a constant: the lanes' tests fold away) and for the last.
  const auto run = [&](std::uint32_t e, __mmask8 m) __attribute__((always_inline)) {
    if (e < prefetch_end) {
      // A large bed's records are not in cache: the partners' are fetched
      // for the entries `ahead` on. The rows' own are read in order, which
      // the hardware prefetches.
      const std::uint32_t* q = pl.partner.data() + e + ahead;
      for (int k = 0; k < 8; ++k) {
        _mm_prefetch(reinterpret_cast<const char*>(place + 4 * std::size_t(q[k])), _MM_HINT_T0);
        if (records.motion)
          _mm_prefetch(reinterpret_cast<const char*>(records.motion + 8 * std::size_t(q[k])),
                       _MM_HINT_T0);
      }
    }
    const __m256i jv = _mm256_maskz_loadu_epi32(m, pl.partner.data() + e);
    const __m256i iv = _mm256_maskz_loadu_epi32(m, rows + e);
    __m512d xi, yi, zi, ri, xj, yj, zj, rj;
    load_places(m, rows + e, place, xi, yi, zi, ri);
    load_places(m, pl.partner.data() + e, place, xj, yj, zj, rj);
    const __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj),
                  dz = _mm512_sub_pd(zi, zj);
    const __m512d rs = _mm512_add_pd(ri, rj);
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __mmask8 t = _mm512_mask_cmp_pd_mask(m, d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ);
    // Springs of the eight entries (24 doubles); those not touching cleared.
    const std::uint32_t m3 = _pdep_u32(m, 0x249249u) * 7u;
    const std::uint32_t off3 = _pdep_u32(__mmask8(m & ~t), 0x249249u) * 7u;
    double* sp = spring + 3 * std::size_t(e);
    const __m512d a = _mm512_maskz_loadu_pd(__mmask8(m3), sp);
    const __m512d bb = _mm512_maskz_loadu_pd(__mmask8(m3 >> 8), sp + 8);
    const __m512d c = _mm512_maskz_loadu_pd(__mmask8(m3 >> 16), sp + 16);
    const __m512d vx = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, gx1, bb), gx2, c);
    const __m512d vy = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, gy1, bb), gy2, c);
    const __m512d vz = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, gz1, bb), gz2, c);
    if (off3)
      for (int k = 0; k < 3; ++k)
        _mm512_mask_storeu_pd(sp + 8 * k, __mmask8(off3 >> (8 * k)), zero);
    // Slots: e0 + nc, e0 + nc + 1, ... for the touching entries in order.
    const __m256i slots = _mm256_mask_expand_epi32(
        zero_slots, t, _mm256_add_epi32(_mm256_set1_epi32(int(e0 + nc)), lane));
    _mm256_mask_storeu_epi32(slot + e, m, slots);
    _mm256_mask_compressstoreu_epi32(bi + nc, t, iv);
    _mm256_mask_compressstoreu_epi32(bj + nc, t, jv);
    _mm256_mask_compressstoreu_epi32(be + nc, t, _mm256_add_epi32(_mm256_set1_epi32(int(e)), lane));
    const auto keep = [&](double* column, __m512d values) {
      _mm512_mask_compressstoreu_pd(column + nc, t, values);
    };
    keep(col.d.x, dx), keep(col.d.y, dy), keep(col.d.z, dz), keep(col.d2, d2);
    keep(col.radius_i, ri), keep(col.radius_j, rj);
    keep(col.spring_in.x, vx), keep(col.spring_in.y, vy), keep(col.spring_in.z, vz);
    nc += std::size_t(__builtin_popcount(t));
  };
  std::uint32_t e = e0;
  for (; e + 8 <= e1; e += 8)
    run(e, 0xff);
  if (e < e1) run(e, __mmask8((1u << (e1 - e)) - 1u));
  return nc;
}
#endif

std::size_t ForceWorkspace::record_bytes_per_particle() {
  return DEMIX_AVX512_LISTING ? (4 + 8) * sizeof(double) : 0;
}

void detail::fill_records(const Particles& p, const ParticleRecords& r, std::uint32_t i0,
                          std::uint32_t i1) {
  for (std::uint32_t i = i0; i < i1; ++i) {
    double* place = r.place + 4 * std::size_t(i);
    place[0] = p.x[i].x, place[1] = p.x[i].y, place[2] = p.x[i].z, place[3] = p.radius[i];
    if (!r.motion) continue;
    double* m = r.motion + 8 * std::size_t(i);
    m[0] = p.v[i].x, m[1] = p.v[i].y, m[2] = p.v[i].z;
    m[3] = p.w[i].x, m[4] = p.w[i].y, m[5] = p.w[i].z;
    m[6] = p.mass[i], m[7] = 0.0;
  }
}

namespace {

constexpr std::uint32_t kRowsPerBlock = kParticlesPerBlock;
/// How far ahead a large bed's listing prefetches the partners' records
/// (entries; 16 to 256 gave the same time at 160 000 spheres).
constexpr std::uint32_t kPrefetchAhead = 64;

[[gnu::noinline]] std::size_t list_touching_pairs([[maybe_unused]] const Particles& p, PairList& pl,
                                                  [[maybe_unused]] const std::uint32_t* rows,
                                                  [[maybe_unused]] const ParticleRecords& records,
                                                  std::uint32_t i0, std::uint32_t i1, Block& b,
                                                  std::uint32_t* slot, std::uint32_t zero_slot) {
  b.reserve_pairs(pl.row_start[i1] - pl.row_start[i0] + 8);
#if DEMIX_AVX512_LISTING
  return detail::list_touching_pairs_avx512(pl, rows, records, i0, i1, b, slot, zero_slot);
#else
  return detail::list_touching_pairs_scalar(p, pl, i0, i1, b, slot, zero_slot);
#endif
}

/// Particle i's entry of a Vec3 array seen as components.
inline Vec3 at(const double* __restrict a, std::size_t i) {
  return {a[3 * i], a[3 * i + 1], a[3 * i + 2]};
}

/// The kernels' shared end: stores what the law gave for contact c (the
/// force on i, the spring, the overlap ratio) and the torque term of i,
/// whose arm from its centre is -arm n: d x F = -arm (n x F). Returns n x F.
inline Vec3 store_result(const ContactResults& out, std::size_t c, const Vec3& n, double arm,
                         const contact::ContactForce& cf, const Vec3& spring,
                         double overlap_ratio) {
  const Vec3 nxf = cross(n, cf.force);
  out.force.store(c, cf.force);
  out.arm_cross.store(c, arm * nxf);
  out.spring.store(c, spring);
  out.overlap_ratio[c] = overlap_ratio;
  return nxf;
}

/// The contact law over the nc touching pairs listed (columns `col`). One
/// loop without calls, whose stores do not alias its loads: the compiler
/// vectorises it, the law's branches becoming selects (the same values as
/// the scalar code: IEEE operations, no contraction, no reassociation). The
/// reactions go to the pairs' slots, from the block's first.
template <class Law>
[[gnu::noinline]] void pair_kernel(const Law& law, std::size_t nc, double dt,
                                   const double* __restrict v, const double* __restrict w,
                                   const double* __restrict m, const std::uint32_t* __restrict bi,
                                   const std::uint32_t* __restrict bj, const PairColumns& col,
                                   const ReactionColumns& reaction) {
  DEMIX_INDEPENDENT_ITERATIONS
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t i = bi[c], j = bj[c];
    const Vec3 d = col.d.load(c);
    const double ri = col.radius_i[c], rj = col.radius_j[c], mi = m[i], mj = m[j];
    const double rs = ri + rj;
    const double dist = std::sqrt(col.d2[c]);
    const Vec3 nrm = dist > 0.0 ? d * (1.0 / dist) : Vec3{0.0, 1.0, 0.0};
    const double h = rs - dist;
    const double arm_i = ri - 0.5 * h, arm_j = rj - 0.5 * h;
    const Vec3 vi = at(v, i), vj = at(v, j), wi = at(w, i), wj = at(w, j);
    ContactState s;
    s.n = nrm;
    s.overlap = h;
    s.r_eff = ri * rj / rs;
    s.m_eff = mi * mj / (mi + mj);
    // Contact point velocities: v_i + w_i x d_i with d_i = -arm_i n, and
    // v_j + w_j x d_j with d_j = +arm_j n.
    s.v_rel = vi - vj - arm_i * cross(wi, nrm) - arm_j * cross(wj, nrm);
    s.dt = dt;
    Vec3 sp = col.spring_in.load(c);
    const contact::ContactForce cf = law.pair(s, sp);
    const Vec3 nxf = store_result(col.out, c, nrm, arm_i, cf, sp, h / std::min(ri, rj));
    // On j: -F, and the torque d_j x (-F) with d_j = +arm_j n.
    reaction.force.store(c, -cf.force);
    reaction.torque.store(c, -arm_j * nxf);
  }
}

/// Row nw of b's wall contacts: row i's entry k, touching, with the
/// geometry the law reads and the spring the step starts from.
[[gnu::always_inline]] inline void keep_wall_contact(const WallColumns& col, Block& b,
                                                     std::size_t nw, std::uint32_t i,
                                                     std::uint32_t k, const Vec3& normal,
                                                     double overlap, const Vec3& velocity,
                                                     const Vec3& spring) {
  col.normal.store(nw, normal);
  col.overlap[nw] = overlap;
  col.velocity.store(nw, velocity);
  col.spring_in.store(nw, spring);
  b.wall_i[nw] = i, b.wall_entry[nw] = k;
}

/// The mesh contacts of row i, listed in b from row nw on, as
/// list_row_walls lists the others. Returns the new count.
///
/// A contact keeps its spring while it stays in its region (a flat patch, a
/// straight crease). When it crosses into a neighbouring region of the same
/// body (a face across a convex edge onto the edge's rounded region, then
/// onto the next face), the spring goes with it: a contact new in its region
/// takes the spring of an entry of the same body and row that had one and
/// has lost its contact in this step (the first such, by region number);
/// springs of entries that lost their contact and were not handed over are
/// cleared.
[[gnu::noinline]] std::size_t list_row_meshes(const Particles& p, std::uint32_t i, WallList& wl,
                                              const WallSet& walls, Block& b, std::size_t nw) {
  const WallColumns& col = b.wall.columns();
  MeshRowScratch& s = b.mesh;
  s.donors.clear(), s.recipients.clear();
  const Vec3 none{};
  for_each_mesh_contact(
      p, i, wl, walls, s,
      [&](std::uint32_t k, const MeshWallContact& c, bool touching) {
        const bool has_spring = !(wl.spring[k] == none);
        if (!touching) {
          if (has_spring) s.donors.push_back(k);
          return;
        }
        if (!has_spring) s.recipients.push_back(std::uint32_t(nw));
        keep_wall_contact(col, b, nw++, i, k, c.normal, c.overlap, c.velocity, wl.spring[k]);
      },
      [&] {
        for (std::size_t q = 0; q < s.donors.size(); ++q) {
          if (q < s.recipients.size()) col.spring_in.store(s.recipients[q], wl.spring[s.donors[q]]);
          wl.spring[s.donors[q]] = Vec3{};
        }
        s.donors.clear(), s.recipients.clear();
      });
  return nw;
}

/// Lists the wall contacts of row i in b from row nw on (the dedupe rule of
/// for_each_wall_entry decides), with their geometry and springs; clears the
/// springs of the candidates that do not touch. From the row's entry
/// `first` on (after its planes). Returns the new count.
[[gnu::noinline]] std::size_t list_row_walls(const Particles& p, std::uint32_t i,
                                             std::uint32_t first, WallList& wl,
                                             const WallSet& walls, Block& b, std::size_t nw) {
  const WallColumns& col = b.wall.columns();
  for_each_wall_entry(
      p, i, wl, walls,
      [&](std::uint32_t k, const WallHit& hit, double h, bool accepted) {
        if (!accepted) {
          wl.spring[k] = Vec3{};
          return;
        }
        keep_wall_contact(col, b, nw++, i, k, hit.normal, h, hit.velocity, wl.spring[k]);
      },
      first);
  if (wl.mesh_start[i] != wl.mesh_start[i + 1]) nw = list_row_meshes(p, i, wl, walls, b, nw);
  return nw;
}

/// The wall contacts of rows [i0, i1), listed in b. Returns the count.
///
/// A row's planes come first (elements below WallSet::plane_count(), each a
/// group of its own, at rest): they are listed here, the contact test of
/// WallSet::closest() and for_each_wall_entry in line, and the row goes to
/// list_row_walls only for what follows them (rectangles, meshes). Most
/// rows have no entries, and most of the others planes only.
[[gnu::noinline]] std::size_t list_wall_contacts(const Particles& p, WallList& wl,
                                                 const WallSet& walls, std::uint32_t i0,
                                                 std::uint32_t i1, Block& b) {
  b.reserve_walls(wl.row_start[i1] - wl.row_start[i0]);
  const WallColumns& col = b.wall.columns();
  const std::uint32_t planes = std::uint32_t(walls.plane_count());
  std::size_t nw = 0;
  for (std::uint32_t i = i0; i < i1; ++i) {
    std::uint32_t e = wl.row_start[i];
    const std::uint32_t end = wl.row_start[i + 1];
    if (e == end) continue;
    const Vec3 xi = p.x[i];
    const double ri = p.radius[i];
    for (; e < end && wl.element[e] < planes; ++e) {
      const Plane& plane = walls.element(wl.element[e]).plane;
      const double h = ri - dot(xi - plane.point, plane.normal);
      if (!(h > 0.0)) {
        wl.spring[e] = Vec3{};
        continue;
      }
      keep_wall_contact(col, b, nw++, i, e, plane.normal, h, Vec3{}, wl.spring[e]);
    }
    if (e != end) nw = list_row_walls(p, i, e, wl, walls, b, nw);
  }
  return nw;
}

/// The contact law over the nw wall contacts listed (columns `col`;
/// vectorised like pair_kernel): the wall is a body of infinite radius and
/// mass.
template <class Law>
[[gnu::noinline]] void wall_kernel(const Law& law, std::size_t nw, double dt,
                                   const double* __restrict v, const double* __restrict w,
                                   const double* __restrict r, const double* __restrict m,
                                   const std::uint32_t* __restrict bi, const WallColumns& col) {
  DEMIX_INDEPENDENT_ITERATIONS
  for (std::size_t c = 0; c < nw; ++c) {
    const std::size_t i = bi[c];
    const Vec3 n = col.normal.load(c);
    const double h = col.overlap[c], ri = r[i];
    const double arm = ri - 0.5 * h;  // centre to the middle of the overlap
    const Vec3 vi = at(v, i), wi = at(w, i);
    ContactState s;
    s.n = n;
    s.overlap = h;
    s.r_eff = ri;
    s.m_eff = m[i];
    s.v_rel = vi - arm * cross(wi, n) - col.velocity.load(c);
    s.dt = dt;
    Vec3 sp = col.spring_in.load(c);
    const contact::ContactForce cf = law.wall(s, sp);
    store_result(col.out, c, n, arm, cf, sp, h / ri);
  }
}

/// True when the law has a pair kernel of its own, which reads the motion
/// records (ParticleRecords) instead of the particle arrays.
template <class Law>
constexpr bool kHasOwnPairKernel =
    (DEMIX_AVX512_LISTING != 0) && std::is_same_v<Law, contact::PaperLaw>;

/// pair_kernel() (or the law's own kernel) and wall_kernel() on a block's
/// lists.
template <class Law>
void evaluate_pairs(const Law& law, const Particles& p, std::size_t nc, double dt, Block& b,
                    const ReactionColumns& reactions, const ParticleRecords& records) {
#if DEMIX_AVX512_LISTING
  if constexpr (kHasOwnPairKernel<Law>) {
    detail::paper_pair_kernel_avx512(law.params, nc, dt, records.motion, b.pair_i.data(),
                                     b.pair_j.data(), b.pair.columns(), reactions);
    return;
  }
#endif
  (void)records;
  pair_kernel(law, nc, dt, components(p.v), components(p.w), p.mass.data(), b.pair_i.data(),
              b.pair_j.data(), b.pair.columns(), reactions);
}
template <class Law>
void evaluate_walls(const Law& law, const Particles& p, std::size_t nw, double dt, Block& b) {
  wall_kernel(law, nw, dt, components(p.v), components(p.w), p.radius.data(), p.mass.data(),
              b.wall_i.data(), b.wall.columns());
}

/// The sums of the rows of the n pair contacts listed (rows ascending, each
/// row's force and torque zero before): the law's results added in list
/// order, and their springs stored. Returns the largest overlap ratio (0 for
/// none). add_walls_to_rows' additions in the same order, but each row's sum is
/// carried in registers and stored after every contact, never reloaded: a
/// sum through memory waited for its own last store at every contact (a
/// store-to-load forwarding; `perf annotate` put a quarter of the loop's
/// samples on that addition).
[[gnu::noinline]] double add_pairs_to_rows(Particles& p, const ContactResults& r, std::size_t n,
                                           const std::uint32_t* rows, const std::uint32_t* entries,
                                           std::vector<Vec3>& springs) {
  double max_rel = 0.0;
  Vec3 f, t;
  std::uint32_t row = n ? rows[0] : 0;
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t i = rows[q];
    const bool same = i == row;
    row = i;
    // A new row starts from its zero, as p.force[i] += would.
    f = same ? f : Vec3{};
    t = same ? t : Vec3{};
    f += r.force.load(q);
    t -= r.arm_cross.load(q);
    p.force[i] = f;
    p.torque[i] = t;
    springs[entries[q]] = r.spring.load(q);
    max_rel = std::max(max_rel, r.overlap_ratio[q]);
  }
  return max_rel;
}

/// Adds the law's results for the n wall contacts listed to the sums of
/// their rows, in list order, and stores their springs. Returns the largest
/// overlap ratio (0 for none). Through memory: a row's sum starts from what
/// add_pairs_to_rows left in p.force and p.torque, and most rows have one
/// wall contact or none.
double add_walls_to_rows(Particles& p, const ContactResults& r, std::size_t n,
                         const std::uint32_t* rows, const std::uint32_t* entries,
                         std::vector<Vec3>& springs) {
  double max_rel = 0.0;
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t i = rows[q];
    p.force[i] += r.force.load(q);
    p.torque[i] -= r.arm_cross.load(q);
    springs[entries[q]] = r.spring.load(q);
    max_rel = std::max(max_rel, r.overlap_ratio[q]);
  }
  return max_rel;
}

/// What one block of rows contributed to the pass's statistics.
struct BlockStats {
  std::size_t pairs = 0, walls = 0;
  std::size_t counted_pairs = 0;  ///< the pairs of the counted rows
  double max_rel = 0.0;
};

/// Rows [i0, i1): their touching pairs and wall contacts listed, the law run
/// over them, and each row's sum of its own pairs (ascending) and walls,
/// added in list order (no loop per row whose length the branch predictor
/// would have to guess). The reactions go to the pairs' slots.
template <class Law>
BlockStats sum_rows(const Law& law, Particles& p, NeighborSearch& nb, const WallSet& walls,
                    double dt, Block& b, const ReactionColumns& reactions, std::uint32_t* slot,
                    const std::uint8_t* counted, const ParticleRecords& records, std::uint32_t i0,
                    std::uint32_t i1) {
  PairList& pl = nb.pairs;
  WallList& wl = nb.walls;
  const std::uint32_t entries = pl.row_start[p.size()];  // the zero slot
  BlockStats st;
  st.pairs = list_touching_pairs(p, pl, nb.entry_rows().data(), records, i0, i1, b, slot, entries);
  evaluate_pairs(law, p, st.pairs, dt, b, reactions.from(pl.row_start[i0]), records);
  st.counted_pairs = st.pairs;
  if (counted)
    st.counted_pairs =
        std::size_t(std::count_if(b.pair_i.begin(), b.pair_i.begin() + std::ptrdiff_t(st.pairs),
                                  [&](std::uint32_t i) { return counted[i] != 0; }));
  st.walls = list_wall_contacts(p, wl, walls, i0, i1, b);
  evaluate_walls(law, p, st.walls, dt, b);
  for (std::uint32_t i = i0; i < i1; ++i)
    p.force[i] = p.torque[i] = Vec3{};
  st.max_rel =
      std::max(st.max_rel, add_pairs_to_rows(p, b.pair.columns().out, st.pairs, b.pair_i.data(),
                                             b.pair_entry.data(), pl.spring));
  st.max_rel =
      std::max(st.max_rel, add_walls_to_rows(p, b.wall.columns().out, st.walls, b.wall_i.data(),
                                             b.wall_entry.data(), wl.spring));
  return st;
}

/// Particles [j0, j1): the reactions of their pairs in the fixed order of the
/// transposed list (particle by particle, each particle's in ascending entry;
/// the entries that do not touch add the zero slot), then gravity.
void gather_reactions(Particles& p, const PairList& pl, const ReactionColumns& reactions,
                      const std::uint32_t* slot, const Vec3& gravity, std::uint32_t j0,
                      std::uint32_t j1) {
  // Each particle's sums in registers (the same additions in the same
  // order as into memory, without a store and a reload between two).
  for (std::uint32_t j = j0; j < j1; ++j) {
    Vec3 f = p.force[j], t = p.torque[j];
    for (std::uint32_t c = pl.col_start[j]; c < pl.col_start[j + 1]; ++c) {
      const std::uint32_t k = slot[pl.col_entry[c]];
      f += reactions.force.load(k);
      t += reactions.torque.load(k);
    }
    p.force[j] = f + p.mass[j] * gravity;
    p.torque[j] = t;
  }
}

/// The end of the block that particle i is in, or `end` if sooner: a
/// thread's range of particles goes in pieces of whole blocks but at its
/// ends.
std::uint32_t block_end(std::uint32_t i, std::uint32_t end) {
  return std::min(end, (i / kRowsPerBlock + 1) * kRowsPerBlock);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The estimated costs of the pass's two loops over blocks, in units of a
/// pair entry's listing, law and sum (rough shares of a profile of the
/// paper's bed; LoopSplit's measured speeds correct what they miss): the
/// rows' loop, its pair and wall entries and its particles; the gathers'
/// loop (reactions, corrector, predictor), its transposed entries and its
/// particles. A half list gives the first rows the most pairs and the last
/// the most reactions to gather: split by particles, the threads waited for
/// each other at both ends of the pass (on the paper's bed 55 % of the
/// touching pairs were in the first half of the rows).
struct BlockCosts {
  static constexpr double kPairEntry = 1.0, kWallEntry = 2.5, kRow = 0.5;
  static constexpr double kColumnEntry = 0.3, kParticle = 1.5;
};

/// Prefix sums of the blocks' estimated costs in the rows' loop and in the
/// gathers' loop (BlockCosts), for their LoopSplit.
void cost_blocks(const NeighborSearch& nb, std::uint32_t n, std::uint32_t blocks,
                 ForceWorkspace::LoopSplit& row_split, ForceWorkspace::LoopSplit& gather_split) {
  const PairList& pl = nb.pairs;
  const WallList& wl = nb.walls;
  for (ForceWorkspace::LoopSplit* s : {&row_split, &gather_split})
    s->block = kRowsPerBlock, s->particles = n;
  std::vector<double>&rows = row_split.cost, &gathers = gather_split.cost;
  rows.resize(blocks + 1);
  gathers.resize(blocks + 1);
  rows[0] = gathers[0] = 0.0;
  for (std::uint32_t blk = 0; blk < blocks; ++blk) {
    const std::uint32_t i0 = blk * kRowsPerBlock, i1 = std::min(n, i0 + kRowsPerBlock);
    rows[blk + 1] = rows[blk] + BlockCosts::kPairEntry * (pl.row_start[i1] - pl.row_start[i0]) +
                    BlockCosts::kWallEntry * (wl.row_start[i1] - wl.row_start[i0]) +
                    BlockCosts::kRow * (i1 - i0);
    gathers[blk + 1] = gathers[blk] +
                       BlockCosts::kColumnEntry * (pl.col_start[i1] - pl.col_start[i0]) +
                       BlockCosts::kParticle * (i1 - i0);
  }
}

/// The records the force pass reads for Law: none without the AVX-512
/// listing, no motion records where no kernel of the law reads them.
template <class Law>
ParticleRecords records_for(ForceWorkspace& ws, std::uint32_t n) {
  ParticleRecords records = DEMIX_AVX512_LISTING ? ws.records(n) : ParticleRecords{};
  if (!kHasOwnPairKernel<Law>) records.motion = nullptr;
  if (ws.large_bed(n)) records.prefetch_ahead = kPrefetchAhead;
  return records;
}

template <class C>
concept Predicts = requires(const C& c, Particles& p, ParticleRange r) {
  c.predict(p, r);
};
/// An integrator with its corrector and predictor in one pass (Gear6).
template <class C>
concept CorrectsAndPredicts = requires(const C& c, Particles& p, ParticleRange r) {
  c.correct_and_predict(p, r);
};

/// A block's corrector, then the next step's predictor if asked (a
/// corrector that predicts): in one pass where the integrator has one.
template <class C>
void correct_block(const C& c, Particles& p, ParticleRange r, bool predict) {
  if constexpr (CorrectsAndPredicts<C>)
    if (predict) return c.correct_and_predict(p, r);
  c.correct(p, r);
  if constexpr (Predicts<C>)
    if (predict) c.predict(p, r);
}

template <class Law, class C>
ForceStats compute(const Law& law, Particles& p, NeighborSearch& nb, const WallSet& walls,
                   const Vec3& gravity, double dt, ForceWorkspace& ws, const C& corrector,
                   Lookahead* next) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  const std::uint32_t blocks = (n + kRowsPerBlock - 1) / kRowsPerBlock;
  const std::uint32_t entries = nb.pairs.row_start[n];
  std::uint64_t pair_contacts = 0, wall_contacts = 0;
  double max_rel = 0.0, next_d2 = 0.0;
  bool predicted = false;  // written by thread 0
  ws.ensure_threads(omp_get_max_threads());
  ws.reserve_entries(entries);
  const ReactionColumns& reactions = ws.reaction.columns();
  reactions.force.store(entries, Vec3{});  // the zero slot
  reactions.torque.store(entries, Vec3{});
  std::uint32_t* slot = ws.slot.data();

  const ParticleRecords records = records_for<Law>(ws, n);
  // Builds without the AVX-512 listing have no records to fill.
  [[maybe_unused]] const bool fill = !std::exchange(ws.records_current, false);
  cost_blocks(nb, n, blocks, ws.row_split, ws.gather_split);
  const std::uint32_t* first_reaction_row = nb.first_reaction_rows().data();
  const bool fuse_gathers = ws.large_bed(n) && nb.first_reaction_rows().size() == blocks;
  if (fuse_gathers) ws.gathered.resize(blocks);
  ws.row_split.prepare(omp_get_max_threads());
  ws.gather_split.prepare(omp_get_max_threads());

  // One thread's part of the pass; the sums and maxima its own (a
  // reduction's copies in a team).
  const auto pass = [&](int thread, int threads, std::uint64_t& pairs_seen,
                        std::uint64_t& walls_seen, double& deepest, double& moved2) {
    const FlushDenormals ftz;
    Block& b = ws.block(thread);
#if DEMIX_AVX512_LISTING
    // The records the listing and the kernel load, complete before any
    // block reads its partners': filled here unless the step's predictor
    // filled them (the same for every thread).
    if (fill) {
#pragma omp for schedule(static)
      for (std::uint32_t blk = 0; blk < blocks; ++blk)
        detail::fill_records(p, records, blk * kRowsPerBlock,
                             std::min(n, (blk + 1) * kRowsPerBlock));
    }
#endif
    const auto rows_start = std::chrono::steady_clock::now();
    const std::uint32_t rows_begin = ws.row_split.edge(thread, threads),
                        rows_end = ws.row_split.edge(thread + 1, threads);
    for (std::uint32_t i0 = rows_begin, i1; i0 < rows_end; i0 = i1) {
      i1 = block_end(i0, rows_end);
      const BlockStats st =
          sum_rows(law, p, nb, walls, dt, b, reactions, slot, ws.counted_rows, records, i0, i1);
      pairs_seen += st.counted_pairs;
      walls_seen += st.walls;
      deepest = std::max(deepest, st.max_rel);
      // A whole block whose reactions all come from rows this thread has
      // just summed gathers them now, while they are in cache: on a large
      // bed the rows of the cell plane before are out of it by the end of
      // the loop. The thread with the block's start says whether it did.
      if (fuse_gathers && i0 % kRowsPerBlock == 0) {
        const std::uint32_t blk = i0 / kRowsPerBlock;
        const bool now =
            i1 == std::min(n, i0 + kRowsPerBlock) && first_reaction_row[blk] >= rows_begin;
        if (now) gather_reactions(p, nb.pairs, reactions, slot, gravity, i0, i1);
        ws.gathered[blk] = now;
      }
    }
    ws.row_split.timed(thread, seconds_since(rows_start));
    // Every thread decides alike, from every thread's deepest overlap, whether
    // to predict the next step (a NaN does not pass).
    b.max_relative_overlap = deepest;
#pragma omp barrier
    bool predict = false;
    if constexpr (Predicts<C>) {
      predict = next != nullptr;
      for (int t = 0; t < threads; ++t)
        predict = predict && ws.block(t).max_relative_overlap <= next->overlap_limit;
    }
    if (thread == 0) {
      predicted = predict;
    }
    // Each block's forces are final once the reactions are in (gathered
    // here unless the rows' loop did): corrected at once, while in cache
    // (and predicted for the next step). No barrier of its own: the
    // region's end is the step's last synchronisation.
    const auto gathers_start = std::chrono::steady_clock::now();
    const std::uint32_t gathers_end = ws.gather_split.edge(thread + 1, threads);
    for (std::uint32_t j0 = ws.gather_split.edge(thread, threads), j1; j0 < gathers_end; j0 = j1) {
      j1 = block_end(j0, gathers_end);
      if (!fuse_gathers || !ws.gathered[j0 / kRowsPerBlock])
        gather_reactions(p, nb.pairs, reactions, slot, gravity, j0, j1);
      correct_block(corrector, p, ParticleRange{j0, j1}, predict);
      if (predict) {
        moved2 = std::max(moved2, nb.max_displacement2(p, j0, j1));
        if (records.place) detail::fill_records(p, records, j0, j1);
      }
    }
    ws.gather_split.timed(thread, seconds_since(gathers_start));
  };
  if (alone()) {
    pass(0, 1, pair_contacts, wall_contacts, max_rel, next_d2);
  } else {
#pragma omp parallel reduction(+ : pair_contacts, wall_contacts) reduction(max : max_rel, next_d2)
    pass(omp_get_thread_num(), omp_get_num_threads(), pair_contacts, wall_contacts, max_rel,
         next_d2);
  }
  ws.row_split.learn();
  ws.gather_split.learn();
  if (next) {
    next->predicted = predicted;
    next->moved = std::sqrt(next_d2);
  }
  ws.records_current = predicted && records.place;
  ForceStats stats;
  stats.pair_contacts = pair_contacts;
  stats.wall_contacts = wall_contacts;
  stats.max_relative_overlap = max_rel;
  return stats;
}

}  // namespace

void detail::run_pair_kernel(const contact::ContactLaw& law, const Particles& p, std::size_t nc,
                             double dt, Block& b, const ReactionColumns& reactions) {
  ForceWorkspace ws;
  const ParticleRecords records = ws.records(p.size());
  detail::fill_records(p, records, 0, std::uint32_t(p.size()));
  std::visit([&](const auto& l) { evaluate_pairs(l, p, nc, dt, b, reactions, records); }, law);
}

void detail::run_pair_kernel_generic(const contact::ContactLaw& law, const Particles& p,
                                     std::size_t nc, double dt, Block& b,
                                     const ReactionColumns& reactions) {
  std::visit(
      [&](const auto& l) {
        pair_kernel(l, nc, dt, components(p.v), components(p.w), p.mass.data(), b.pair_i.data(),
                    b.pair_j.data(), b.pair.columns(), reactions);
      },
      law);
}

void detail::run_wall_kernel(const contact::ContactLaw& law, const Particles& p, std::size_t nw,
                             double dt, Block& b) {
  std::visit([&](const auto& l) { evaluate_walls(l, p, nw, dt, b); }, law);
}

ParticleRecords force_records(const contact::ContactLaw& law, ForceWorkspace& workspace,
                              std::size_t n) {
  return std::visit(
      [&](const auto& l) {
        return records_for<std::decay_t<decltype(l)>>(workspace, std::uint32_t(n));
      },
      law);
}

template <Corrector C>
ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt,
                          ForceWorkspace& workspace, const C& corrector, Lookahead* next) {
  return std::visit(
      [&](const auto& l) {
        return compute(l, p, nb, walls, gravity, dt, workspace, corrector, next);
      },
      law);
}

// The force pass alone, and fused with the corrector of each integrator of
// the Integrator variant (a new integrator adds its line).
template ForceStats compute_forces(const contact::ContactLaw&, Particles&, NeighborSearch&,
                                   const WallSet&, const Vec3&, double, ForceWorkspace&,
                                   const NoCorrection&, Lookahead*);
template ForceStats compute_forces(const contact::ContactLaw&, Particles&, NeighborSearch&,
                                   const WallSet&, const Vec3&, double, ForceWorkspace&,
                                   const Gear6&, Lookahead*);
template ForceStats compute_forces(const contact::ContactLaw&, Particles&, NeighborSearch&,
                                   const WallSet&, const Vec3&, double, ForceWorkspace&,
                                   const Verlet&, Lookahead*);

ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt) {
  ForceWorkspace workspace;
  return compute_forces(law, p, nb, walls, gravity, dt, workspace);
}

}  // namespace demix
