#include "demix/engine/forces.hpp"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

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

void ForceWorkspace::Columns::reserve(std::size_t n, std::size_t columns) {
  if (n <= capacity) return;
  capacity = std::max(n, 2 * capacity);
  data.resize(columns * capacity);
}

void ForceWorkspace::Block::reserve_pairs(std::size_t n) {
  if (n <= pair.capacity) return;
  pair.reserve(n, kPairColumns);
  pair_i.resize(pair.capacity);
  pair_j.resize(pair.capacity);
  pair_entry.resize(pair.capacity);
}

void ForceWorkspace::Block::reserve_walls(std::size_t n) {
  if (n <= wall.capacity) return;
  wall.reserve(n, kWallColumns);
  wall_i.resize(wall.capacity);
  wall_entry.resize(wall.capacity);
}

void ForceWorkspace::reserve_entries(std::size_t entries) {
  reaction.reserve(entries + 1, 6);
  if (slot.size() < entries) slot.resize(std::max(entries, 2 * slot.size()));
}

std::size_t ForceWorkspace::memory_bytes() const {
  std::size_t b = reaction.data.capacity() * sizeof(double) + slot.capacity() * 4;
  for (const Block& k : blocks_)
    b += (k.pair.data.capacity() + k.wall.data.capacity()) * sizeof(double) +
         (k.pair_i.capacity() + k.pair_j.capacity() + k.pair_entry.capacity() +
          k.wall_i.capacity() + k.wall_entry.capacity()) *
             4;
  return b;
}

void ForceWorkspace::release() {
  blocks_ = {};
  reaction = {};
  slot = {};
}

void ForceWorkspace::ensure_threads(int n) {
  if (blocks_.size() < std::size_t(n)) blocks_.resize(std::size_t(n));
}

namespace {

using contact::ContactState;
using Block = ForceWorkspace::Block;

constexpr std::uint32_t kRowsPerBlock = kParticlesPerBlock;

/// Lists the touching pairs of rows [i0, i1) in b (ascending entry) with
/// their geometry (x_i - x_j, its square, the radii) and springs, gives each
/// its reaction slot (slot0, slot0 + 1, ...; `zero_slot` for the entries that
/// do not touch) and clears the springs of the entries that do not touch.
/// Returns the count. The reference form; list_touching_pairs() may use the
/// AVX-512 one.
[[maybe_unused]] std::size_t list_touching_pairs_scalar(const Particles& p, PairList& pl,
                                                        std::uint32_t i0, std::uint32_t i1,
                                                        Block& b, std::uint32_t* slot,
                                                        std::uint32_t zero_slot) {
  const std::uint32_t e0 = pl.row_start[i0];
  std::uint32_t* __restrict bi = b.pair_i.data();
  std::uint32_t* __restrict bj = b.pair_j.data();
  std::uint32_t* __restrict be = b.pair_entry.data();
  double* col[9];
  for (std::size_t k = 0; k < 9; ++k)
    col[k] = b.pair.column(k);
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
      const Vec3 s = pl.spring[e];
      const double g[9] = {d.x, d.y, d.z, d2, ri, rj, s.x, s.y, s.z};
      for (std::size_t k = 0; k < 9; ++k)
        col[k][nc] = g[k];
      bi[nc] = i, bj[nc] = j, be[nc] = e;
      slot[e] = touching ? e0 + std::uint32_t(nc) : zero_slot;
      nc += touching;
      if (!touching) pl.spring[e] = Vec3{};
    }
  }
  return nc;
}

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__BMI2__)
/// list_touching_pairs_scalar() eight entries at a time (the same test, the
/// same operations in the same order, so the same pairs and values): the
/// entries of the block are taken in runs of eight whatever their rows, the
/// touching ones compressed into the lists.
std::size_t list_touching_pairs_avx512(const Particles& p, PairList& pl, const std::uint32_t* rows,
                                       std::uint32_t i0, std::uint32_t i1, Block& b,
                                       std::uint32_t* slot, std::uint32_t zero_slot) {
  const std::uint32_t e0 = pl.row_start[i0], e1 = pl.row_start[i1];
  const double* x = components(p.x);
  const double* r = p.radius.data();
  double* spring = components(pl.spring);
  std::uint32_t* bi = b.pair_i.data();
  std::uint32_t* bj = b.pair_j.data();
  std::uint32_t* be = b.pair_entry.data();
  double* col[9];
  for (std::size_t k = 0; k < 9; ++k)
    col[k] = b.pair.column(k);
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
  for (std::uint32_t e = e0; e < e1; e += 8) {
    const std::uint32_t left = e1 - e;
    const __mmask8 m = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1u);
    const __m256i jv = _mm256_maskz_loadu_epi32(m, pl.partner.data() + e);
    const __m256i iv = _mm256_maskz_loadu_epi32(m, rows + e);
    const __m256i j3 = _mm256_add_epi32(_mm256_add_epi32(jv, jv), jv);
    const __m256i i3 = _mm256_add_epi32(_mm256_add_epi32(iv, iv), iv);
    const auto gather = [&](__m256i idx, const double* base) {
      return _mm512_mask_i32gather_pd(zero, m, idx, base, 8);
    };
    const __m512d dx = _mm512_sub_pd(gather(i3, x), gather(j3, x));
    const __m512d dy = _mm512_sub_pd(gather(i3, x + 1), gather(j3, x + 1));
    const __m512d dz = _mm512_sub_pd(gather(i3, x + 2), gather(j3, x + 2));
    const __m512d ri = gather(iv, r), rj = gather(jv, r);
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
    const __m512d g[9] = {dx, dy, dz, d2, ri, rj, vx, vy, vz};
    for (std::size_t k = 0; k < 9; ++k)
      _mm512_mask_compressstoreu_pd(col[k] + nc, t, g[k]);
    nc += std::size_t(__builtin_popcount(t));
  }
  return nc;
}
#endif

[[gnu::noinline]] std::size_t list_touching_pairs(const Particles& p, PairList& pl,
                                                  [[maybe_unused]] const std::uint32_t* rows,
                                                  std::uint32_t i0, std::uint32_t i1, Block& b,
                                                  std::uint32_t* slot, std::uint32_t zero_slot) {
  b.reserve_pairs(pl.row_start[i1] - pl.row_start[i0] + 8);
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__BMI2__)
  return list_touching_pairs_avx512(p, pl, rows, i0, i1, b, slot, zero_slot);
#else
  return list_touching_pairs_scalar(p, pl, i0, i1, b, slot, zero_slot);
#endif
}

/// The contact law over the nc touching pairs listed in b. One loop without
/// calls, whose stores do not alias its loads: the compiler vectorises it,
/// the law's branches becoming selects (the same values as the scalar code:
/// IEEE operations, no contraction, no reassociation). The reactions go to
/// the pairs' slots, rf and rt (structures of arrays, from the block's first
/// slot).
template <class Law>
[[gnu::noinline]] void pair_kernel(const Law& law, std::size_t nc, double dt,
                                   const double* __restrict v, const double* __restrict w,
                                   const double* __restrict m, const std::uint32_t* __restrict bi,
                                   const std::uint32_t* __restrict bj, double* __restrict out,
                                   std::size_t stride, double* __restrict rf, double* __restrict rt,
                                   std::size_t rstride) {
  const auto col = [&](std::size_t k) { return out + k * stride; };
  const double* __restrict dx = col(0), * __restrict dy = col(1), * __restrict dz = col(2);
  const double* __restrict dd = col(3), * __restrict rri = col(4), * __restrict rrj = col(5);
  const double* __restrict sx = col(6), * __restrict sy = col(7), * __restrict sz = col(8);
  double* __restrict fx = col(9), * __restrict fy = col(10), * __restrict fz = col(11);
  double* __restrict ax = col(12), * __restrict ay = col(13), * __restrict az = col(14);
  double* __restrict ox = col(15), * __restrict oy = col(16), * __restrict oz = col(17);
  double* __restrict ratio = col(18);
  double* __restrict rfx = rf, * __restrict rfy = rf + rstride, * __restrict rfz = rf + 2 * rstride;
  double* __restrict rtx = rt, * __restrict rty = rt + rstride, * __restrict rtz = rt + 2 * rstride;
  DEMIX_INDEPENDENT_ITERATIONS
  for (std::size_t c = 0; c < nc; ++c) {
    const std::size_t i = bi[c], j = bj[c];
    const Vec3 d{dx[c], dy[c], dz[c]};
    const double ri = rri[c], rj = rrj[c], mi = m[i], mj = m[j];
    const double rs = ri + rj;
    const double dist = std::sqrt(dd[c]);
    const Vec3 nrm = dist > 0.0 ? d * (1.0 / dist) : Vec3{0.0, 1.0, 0.0};
    const double h = rs - dist;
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
    Vec3 sp{sx[c], sy[c], sz[c]};
    const contact::ContactForce cf = law.pair(s, sp);
    // Torques d x F: both arms are along n, so both are multiples of n x F.
    const Vec3 nxf = cross(nrm, cf.force);
    const Vec3 ti = arm_i * nxf, tj = -arm_j * nxf;
    const Vec3 fj = -cf.force;
    fx[c] = cf.force.x, fy[c] = cf.force.y, fz[c] = cf.force.z;
    ax[c] = ti.x, ay[c] = ti.y, az[c] = ti.z;
    ox[c] = sp.x, oy[c] = sp.y, oz[c] = sp.z;
    rfx[c] = fj.x, rfy[c] = fj.y, rfz[c] = fj.z;
    rtx[c] = tj.x, rty[c] = tj.y, rtz[c] = tj.z;
    ratio[c] = h / std::min(ri, rj);
  }
}

/// Lists the wall contacts of rows [i0, i1) in b (the dedupe rule of
/// for_each_wall_entry decides), with their geometry and springs; clears the
/// springs of the candidates that do not touch. Returns the count.
[[gnu::noinline]] std::size_t list_wall_contacts(const Particles& p, WallList& wl,
                                                 const WallSet& walls, std::uint32_t i0,
                                                 std::uint32_t i1, Block& b) {
  b.reserve_walls(wl.row_start[i1] - wl.row_start[i0]);
  std::size_t nw = 0;
  for (std::uint32_t i = i0; i < i1; ++i) {
    if (wl.row_start[i] == wl.row_start[i + 1]) continue;
    for_each_wall_entry(
        p, i, wl, walls, [&](std::uint32_t k, const WallHit& hit, double h, bool accepted) {
          if (!accepted) {
            wl.spring[k] = Vec3{};
            return;
          }
          const Vec3 s = wl.spring[k];
          const double g[10] = {hit.normal.x,   hit.normal.y,   hit.normal.z, h,   hit.velocity.x,
                                hit.velocity.y, hit.velocity.z, s.x,          s.y, s.z};
          for (std::size_t q = 0; q < 10; ++q)
            b.wall.column(q)[nw] = g[q];
          b.wall_i[nw] = i, b.wall_entry[nw] = k;
          ++nw;
        });
  }
  return nw;
}

/// The contact law over the nw wall contacts listed in b (vectorised like
/// pair_kernel): the wall is a body of infinite radius and mass.
template <class Law>
[[gnu::noinline]] void wall_kernel(const Law& law, std::size_t nw, double dt,
                                   const double* __restrict v, const double* __restrict w,
                                   const double* __restrict r, const double* __restrict m,
                                   const std::uint32_t* __restrict bi, double* __restrict g,
                                   std::size_t stride) {
  const auto col = [&](std::size_t q) { return g + q * stride; };
  const double* __restrict nx = col(0), * __restrict ny = col(1), * __restrict nz = col(2);
  const double* __restrict hh = col(3);
  const double* __restrict ux = col(4), * __restrict uy = col(5), * __restrict uz = col(6);
  const double* __restrict sx = col(7), * __restrict sy = col(8), * __restrict sz = col(9);
  double* __restrict fx = col(10), * __restrict fy = col(11), * __restrict fz = col(12);
  double* __restrict ax = col(13), * __restrict ay = col(14), * __restrict az = col(15);
  double* __restrict ox = col(16), * __restrict oy = col(17), * __restrict oz = col(18);
  double* __restrict ratio = col(19);
  DEMIX_INDEPENDENT_ITERATIONS
  for (std::size_t c = 0; c < nw; ++c) {
    const std::size_t i = bi[c];
    const Vec3 n{nx[c], ny[c], nz[c]};
    const double h = hh[c], ri = r[i];
    const double arm = ri - 0.5 * h;  // centre to the middle of the overlap
    const Vec3 vi{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    const Vec3 wi{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    ContactState s;
    s.n = n;
    s.overlap = h;
    s.r_eff = ri;
    s.m_eff = m[i];
    s.v_rel = vi - arm * cross(wi, n) - Vec3{ux[c], uy[c], uz[c]};
    s.dt = dt;
    Vec3 sp{sx[c], sy[c], sz[c]};
    const contact::ContactForce cf = law.wall(s, sp);
    const Vec3 a = arm * cross(n, cf.force);
    fx[c] = cf.force.x, fy[c] = cf.force.y, fz[c] = cf.force.z;
    ax[c] = a.x, ay[c] = a.y, az[c] = a.z;
    ox[c] = sp.x, oy[c] = sp.y, oz[c] = sp.z;
    ratio[c] = h / ri;
  }
}

/// Adds the law's outputs for the n contacts listed in c (from column out:
/// force (3), arm n x F (3), spring out (3), overlap ratio (1)) to the sums of
/// their rows, in list order, and stores their springs. Returns the largest
/// overlap ratio (0 for none).
double add_to_rows(Particles& p, ForceWorkspace::Columns& c, std::size_t out, std::size_t n,
                   const std::uint32_t* rows, const std::uint32_t* entries,
                   std::vector<Vec3>& springs) {
  static_assert(Block::kPairOut + 10 == Block::kPairColumns &&
                Block::kWallOut + 10 == Block::kWallColumns);
  const double* o[10];
  for (std::size_t k = 0; k < 10; ++k)
    o[k] = c.column(out + k);
  double max_rel = 0.0;
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t i = rows[q];
    p.force[i] += Vec3{o[0][q], o[1][q], o[2][q]};
    p.torque[i] -= Vec3{o[3][q], o[4][q], o[5][q]};
    springs[entries[q]] = Vec3{o[6][q], o[7][q], o[8][q]};
    max_rel = std::max(max_rel, o[9][q]);
  }
  return max_rel;
}

template <class Law>
ForceStats compute(const Law& law, Particles& p, NeighborSearch& nb, const WallSet& walls,
                   const Vec3& gravity, double dt, ForceWorkspace& ws, ForcesDone done) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  const std::uint32_t blocks = (n + kRowsPerBlock - 1) / kRowsPerBlock;
  PairList& pl = nb.pairs;
  WallList& wl = nb.walls;
  const std::uint32_t entries = pl.row_start[n];
  std::uint64_t pair_contacts = 0, wall_contacts = 0;
  double max_rel = 0.0;
  ws.ensure_threads(omp_get_max_threads());
  ws.reserve_entries(entries);
  ForceWorkspace::Columns& rc = ws.reaction;
  for (std::size_t k = 0; k < 6; ++k)
    rc.column(k)[entries] = 0.0;  // the zero slot
  std::uint32_t* slot = ws.slot.data();

#pragma omp parallel reduction(+ : pair_contacts, wall_contacts) reduction(max : max_rel)
  {
    const FlushDenormals ftz;
    Block& b = ws.block(omp_get_thread_num());
#pragma omp for schedule(static)
    for (std::uint32_t blk = 0; blk < blocks; ++blk) {
      const std::uint32_t i0 = blk * kRowsPerBlock, i1 = std::min(n, i0 + kRowsPerBlock);
      const std::uint32_t e0 = pl.row_start[i0];
      const std::size_t nc =
          list_touching_pairs(p, pl, nb.entry_rows().data(), i0, i1, b, slot, entries);
      pair_kernel(law, nc, dt, components(p.v), components(p.w), p.mass.data(), b.pair_i.data(),
                  b.pair_j.data(), b.pair.data.data(), b.pair.capacity, rc.column(0) + e0,
                  rc.column(3) + e0, rc.capacity);
      const std::size_t nw = list_wall_contacts(p, wl, walls, i0, i1, b);
      wall_kernel(law, nw, dt, components(p.v), components(p.w), p.radius.data(), p.mass.data(),
                  b.wall_i.data(), b.wall.data.data(), b.wall.capacity);
      pair_contacts += nc;
      wall_contacts += nw;

      // Each row sums its own pairs in ascending order, then its walls: added
      // in list order straight into the row's sums (no loop per row whose
      // length the branch predictor would have to guess).
      for (std::uint32_t i = i0; i < i1; ++i)
        p.force[i] = p.torque[i] = Vec3{};
      max_rel = std::max(max_rel, add_to_rows(p, b.pair, Block::kPairOut, nc, b.pair_i.data(),
                                              b.pair_entry.data(), pl.spring));
      max_rel = std::max(max_rel, add_to_rows(p, b.wall, Block::kWallOut, nw, b.wall_i.data(),
                                              b.wall_entry.data(), wl.spring));
    }

    // Gather the reactions in the fixed order of the transposed list (the
    // entries that do not touch add the zero slot).
    const double *rfx = rc.column(0), *rfy = rc.column(1), *rfz = rc.column(2);
    const double *rtx = rc.column(3), *rty = rc.column(4), *rtz = rc.column(5);
#pragma omp for schedule(static)
    for (std::uint32_t blk = 0; blk < blocks; ++blk) {
      const std::uint32_t j0 = blk * kRowsPerBlock, j1 = std::min(n, j0 + kRowsPerBlock);
      // The block's transposed entries in order: particle by particle, each
      // particle's in ascending entry.
      for (std::uint32_t c = pl.col_start[j0]; c < pl.col_start[j1]; ++c) {
        const std::uint32_t e = pl.col_entry[c];
        const std::uint32_t j = pl.partner[e], k = slot[e];
        p.force[j] += Vec3{rfx[k], rfy[k], rfz[k]};
        p.torque[j] += Vec3{rtx[k], rty[k], rtz[k]};
      }
      for (std::uint32_t j = j0; j < j1; ++j)
        p.force[j] = p.force[j] + p.mass[j] * gravity;
      done(j0, j1);
    }
  }
  ForceStats stats;
  stats.pair_contacts = pair_contacts;
  stats.wall_contacts = wall_contacts;
  stats.max_relative_overlap = max_rel;
  return stats;
}

}  // namespace

ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt,
                          ForceWorkspace& workspace, ForcesDone done) {
  return std::visit(
      [&](const auto& l) { return compute(l, p, nb, walls, gravity, dt, workspace, done); }, law);
}

ForceStats compute_forces(const contact::ContactLaw& law, Particles& p, NeighborSearch& nb,
                          const WallSet& walls, const Vec3& gravity, double dt) {
  ForceWorkspace workspace;
  return compute_forces(law, p, nb, walls, gravity, dt, workspace);
}

}  // namespace demix
