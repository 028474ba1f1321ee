// The paper law's pair kernel written with AVX-512 intrinsics, eight pairs
// at a time (engine/detail/force_kernels.hpp). It evaluates
// contact::paper_force() as the generic pair kernel of forces.cpp does,
// formula by formula, but with the fast reciprocals and inverse square
// roots of simd8.hpp in place of IEEE division and square root (most of the
// generic kernel's time on the Intel Xeon of the first round, about a third
// of it on Zen 5: bench/README.md), and with whole motion records loaded
// and transposed instead of 14 gathers per eight pairs. The
// distance |x_i - x_j| stays an IEEE square root: the overlap r_i + r_j -
// |x_i - x_j| loses digits to cancellation, and an error of one unit in
// the distance's last place would be 1e-12 of a small overlap. The results
// differ from the scalar law's by round-off (tests/unit/engine/
// force_paths_test.cpp bounds it); each lane is computed alone, so a pair's
// bits do not depend on its block or lane.
#include "demix/engine/detail/force_kernels.hpp"

#if DEMIX_AVX512_LISTING

#include <algorithm>
#include <cmath>

#include "demix/engine/detail/simd8.hpp"

namespace demix::detail {

namespace {

using namespace simd;
using contact::PaperParams;
using contact::StepSampling;

V3 load3(M8 m, const Vec3Columns& c, std::size_t row) {
  return {load(m, c.x + row), load(m, c.y + row), load(m, c.z + row)};
}
void store3(M8 m, const Vec3Columns& c, std::size_t row, const V3& a) {
  store(m, c.x + row, a.x), store(m, c.y + row, a.y), store(m, c.z + row, a.z);
}
/// One lane per contact of what contact::ContactState holds.
struct State8 {
  V3 n;
  V8 overlap, r_eff, m_eff, inv_m;  ///< inv_m = 1 / m_eff
  V3 v_rel;
};

/// paper_normal_force() for eight contacts.
V8 normal_force(const PaperParams& p, const State8& s, V8 vn, double dt) {
  const V8 elastic = p.k_n * s.r_eff * s.overlap, damping = -(s.m_eff * splat(p.gamma_n) * vn);
  const V8 f = elastic + damping;
  if (p.sampling == StepSampling::kUncorrected) return max(f, zero());
  const V8 one = splat(1.0), approach = -vn * splat(dt);
  const V8 x_on = min(one, s.overlap * recip(max(approach, s.overlap)));
  // edge_kink(elastic, x_on) + edge_jump(damping, x_on)
  const V8 onset = splat(0.5) * elastic * (one + x_on) + damping * (splat(0.5) + x_on);
  const bool kd = p.sampling == StepSampling::kKickDrift;
  const V8 v = kd ? vn + splat(dt) * f * s.inv_m : vn;
  const V8 k_r = p.k_n * s.r_eff;
  const V8 rate = k_r * v + p.gamma_n * f;
  const V8 curv = kd ? zero() : splat(0.5) * (p.gamma_n * rate - k_r * f * s.inv_m);
  const V8 inv = recip(rate * splat(dt)), q = f * inv;
  const V8 x_series = q * (one + curv * q * splat(dt * dt) * inv);
  const V8 x_off = select(q < splat(2.0), x_series, splat(INFINITY));
  const V8 release = splat(0.5) * f * (one + min(one, x_off));  // edge_kink(f, min(1, x_off))
  const M8 in_onset = s.overlap < approach;
  const M8 in_release = (vn > zero()) & (f > zero()) & (x_off < one);
  const V8 edge = select(in_onset, onset, select(in_release, release, f));
  return max(edge, zero());
}

/// rotate_into_tangent_plane(spring, n) for eight springs.
V3 rotate_into_tangent_plane(const V3& spring, const V3& n) {
  const V8 len2 = norm2(spring);
  const V3 s = spring - dot(spring, n) * n;
  const V8 new2 = norm2(s);
  const V8 ratio = len2 * recip(new2);  // its square root is the stretch
  return select(new2 > zero(), s * (ratio * rsqrt(ratio)), V3{zero(), zero(), zero()});
}

/// paper_force() for eight contacts: the force on i; the springs advanced.
V3 paper_force(const PaperParams& p, const State8& s, double dt, V3& spring) {
  const V8 vn = dot(s.v_rel, s.n);
  const V3 vt = s.v_rel - vn * s.n;
  const V8 fn = normal_force(p, s, vn, dt);
  spring = rotate_into_tangent_plane(spring, s.n) + vt * splat(dt);
  const V8 k_spring = p.k_t * sqrt_fast(s.r_eff * s.overlap);
  const V3 trial = (s.m_eff * splat(p.gamma_t)) * vt + k_spring * spring;
  const V8 limit = p.mu * fn;
  // coulomb_cap(): -trial while |trial| <= limit; else -limit trial/|trial|
  // and the spring shortened to a force of the limit.
  const V8 t2 = norm2(trial), inv_t = rsqrt(t2);
  const M8 sliding = ~(t2 * inv_t <= limit) & (t2 > zero());
  const V8 s2 = norm2(spring), inv_s = rsqrt(s2);
  const V8 spring_force = select(s2 > zero(), k_spring * (s2 * inv_s), zero());
  const M8 shorten = sliding & (spring_force > limit);
  spring = select(shorten, (limit * recip(spring_force)) * spring, spring);
  const V3 ft = select(sliding, trial * -(limit * inv_t), -trial);
  return fn * s.n + ft;
}

/// The geometry of a chunk of pairs, lane by lane: the first of the
/// kernel's two passes writes it, the second reads it. Two short loops
/// instead of one long one (about 450 instructions an iteration), so that
/// the core may overlap the dependency chains of several iterations; on
/// Zen 5 the gain was within the noise of the measurement (bench/README.md).
constexpr std::size_t kChunk = 64;
struct Chunk {
  alignas(64) double n[3][kChunk];
  alignas(64) double v_rel[3][kChunk];
  alignas(64) double overlap[kChunk], arm_i[kChunk], arm_j[kChunk];
  alignas(64) double r_eff[kChunk], m_eff[kChunk], inv_m[kChunk];
};

V3 load3(const double (&a)[3][kChunk], std::size_t k) {
  return {{_mm512_load_pd(a[0] + k)}, {_mm512_load_pd(a[1] + k)}, {_mm512_load_pd(a[2] + k)}};
}
void store3(double (&a)[3][kChunk], std::size_t k, const V3& v) {
  _mm512_store_pd(a[0] + k, v.x.v), _mm512_store_pd(a[1] + k, v.y.v),
      _mm512_store_pd(a[2] + k, v.z.v);
}
V8 load1(const double (&a)[kChunk], std::size_t k) {
  return {_mm512_load_pd(a + k)};
}
void store1(double (&a)[kChunk], std::size_t k, V8 v) {
  _mm512_store_pd(a + k, v.v);
}

/// The motion records (v, w, mass, 0: eight doubles each) of the particles
/// idx[0..7] as eight lanes each of v (x, y, z), w (x, y, z) and mass: eight
/// loads and an 8 x 8 transpose (24 shuffles) instead of seven gathers.
/// Lanes outside m take lane 0's record.
struct Motion8 {
  V3 v, w;
  V8 mass;
};
[[gnu::always_inline]] inline Motion8 load_motion(M8 m, const std::uint32_t* idx,
                                                  const double* records) {
  __m512d r[8];
  for (int k = 0; k < 8; ++k)
    r[k] = _mm512_load_pd(records + 8 * std::size_t(idx[(m >> k) & 1 ? k : 0]));
  __m512d s[8], q[8];
  for (int k = 0; k < 4; ++k) {
    s[2 * k] = _mm512_maskz_unpacklo_pd(kAll, r[2 * k], r[2 * k + 1]);
    s[2 * k + 1] = _mm512_maskz_unpackhi_pd(kAll, r[2 * k], r[2 * k + 1]);
  }
  for (int h = 0; h < 2; ++h) {  // rows 0-3, then 4-7
    const __m512d* t = s + 4 * h;
    q[4 * h + 0] = _mm512_maskz_shuffle_f64x2(kAll, t[0], t[2], 0x88);  // elements 0, 4
    q[4 * h + 1] = _mm512_maskz_shuffle_f64x2(kAll, t[0], t[2], 0xdd);  // 2, 6
    q[4 * h + 2] = _mm512_maskz_shuffle_f64x2(kAll, t[1], t[3], 0x88);  // 1, 5
    q[4 * h + 3] = _mm512_maskz_shuffle_f64x2(kAll, t[1], t[3], 0xdd);  // 3, 7
  }
  Motion8 out;
  out.v.x = {_mm512_maskz_shuffle_f64x2(kAll, q[0], q[4], 0x88)};
  out.w.y = {_mm512_maskz_shuffle_f64x2(kAll, q[0], q[4], 0xdd)};
  out.v.z = {_mm512_maskz_shuffle_f64x2(kAll, q[1], q[5], 0x88)};
  out.mass = {_mm512_maskz_shuffle_f64x2(kAll, q[1], q[5], 0xdd)};
  out.v.y = {_mm512_maskz_shuffle_f64x2(kAll, q[2], q[6], 0x88)};
  out.w.z = {_mm512_maskz_shuffle_f64x2(kAll, q[2], q[6], 0xdd)};
  out.w.x = {_mm512_maskz_shuffle_f64x2(kAll, q[3], q[7], 0x88)};
  return out;
}

/// Pairs c .. c+7 (lanes m): the normal, overlap, arms, effective radius
/// and mass and the contact points' relative velocity, into row k of the
/// chunk.
void pair_geometry(M8 m, std::size_t c, const double* records, const std::uint32_t* bi,
                   const std::uint32_t* bj, const PairColumns& col, Chunk& out, std::size_t k) {
  const V8 half = splat(0.5);
  const V3 d = load3(m, col.d, c);
  const V8 ri = load(m, col.radius_i + c), rj = load(m, col.radius_j + c);
  const Motion8 a = load_motion(m, bi + c, records), b = load_motion(m, bj + c, records);
  const V8 rs = ri + rj, d2 = load(m, col.d2 + c);
  const V8 dist = sqrt_exact(d2);
  const V3 nrm = select(d2 > zero(), d * recip(dist), V3{zero(), splat(1.0), zero()});
  const V8 h = rs - dist;
  const V8 arm_i = ri - half * h, arm_j = rj - half * h;
  const V8 mm = a.mass * b.mass;
  store3(out.n, k, nrm);
  store3(out.v_rel, k, a.v - b.v - arm_i * cross(a.w, nrm) - arm_j * cross(b.w, nrm));
  store1(out.overlap, k, h);
  store1(out.arm_i, k, arm_i);
  store1(out.arm_j, k, arm_j);
  store1(out.r_eff, k, ri * rj * recip(rs));
  store1(out.m_eff, k, mm * recip(a.mass + b.mass));
  store1(out.inv_m, k, (a.mass + b.mass) * recip(mm));
}

/// Pairs c .. c+7 (lanes m), their geometry in row k of the chunk: the law,
/// and its results stored.
void pair_law(M8 m, std::size_t c, const PaperParams& law, double dt, const Chunk& g, std::size_t k,
              const PairColumns& col, const ReactionColumns& reaction) {
  State8 s;
  s.n = load3(g.n, k);
  s.v_rel = load3(g.v_rel, k);
  s.overlap = load1(g.overlap, k);
  s.r_eff = load1(g.r_eff, k);
  s.m_eff = load1(g.m_eff, k);
  s.inv_m = load1(g.inv_m, k);
  V3 spring = load3(m, col.spring_in, c);
  const V3 f = paper_force(law, s, dt, spring);
  // store_result() of forces.cpp, and the reaction on j.
  const V3 nxf = cross(s.n, f);
  store3(m, col.out.force, c, f);
  store3(m, col.out.arm_cross, c, load1(g.arm_i, k) * nxf);
  store3(m, col.out.spring, c, spring);
  const V8 r_min = min(load(m, col.radius_i + c), load(m, col.radius_j + c));
  // IEEE: the step's largest ratio is compared with the limit, and equals
  // the scalar law's.
  store(m, col.out.overlap_ratio + c, div_exact(s.overlap, r_min));
  store3(m, reaction.force, c, -f);
  store3(m, reaction.torque, c, -(load1(g.arm_j, k) * nxf));
}

M8 lanes(std::size_t c, std::size_t nc) {
  const std::size_t left = nc - c;
  return left >= 8 ? M8(0xff) : M8((1u << left) - 1u);
}

}  // namespace

void paper_pair_kernel_avx512(const contact::PaperParams& law, std::size_t nc, double dt,
                              const double* records, const std::uint32_t* bi,
                              const std::uint32_t* bj, const PairColumns& col,
                              const ReactionColumns& reaction) {
  Chunk g;
  for (std::size_t c0 = 0; c0 < nc; c0 += kChunk) {
    const std::size_t c1 = std::min(nc, c0 + kChunk);
    for (std::size_t c = c0; c < c1; c += 8)
      pair_geometry(lanes(c, nc), c, records, bi, bj, col, g, c - c0);
    for (std::size_t c = c0; c < c1; c += 8)
      pair_law(lanes(c, nc), c, law, dt, g, c - c0, col, reaction);
  }
}

}  // namespace demix::detail

#endif
