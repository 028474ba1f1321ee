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

/// Pairs c .. c+7 (lanes m): their geometry and relative velocity, the
/// law, and its results stored (store_result() of forces.cpp, and the
/// reaction on j).
void eight_pairs(M8 m, std::size_t c, const PaperParams& law, double dt, const double* records,
                 const std::uint32_t* bi, const std::uint32_t* bj, const PairColumns& col,
                 const ReactionColumns& reaction) {
  const V8 half = splat(0.5);
  const V3 d = load3(m, col.d, c);
  const V8 ri = load(m, col.radius_i + c), rj = load(m, col.radius_j + c);
  const Motion8 a = load_motion(m, bi + c, records), b = load_motion(m, bj + c, records);
  const V8 rs = ri + rj, d2 = load(m, col.d2 + c);
  const V8 dist = sqrt_exact(d2);
  State8 s;
  s.n = select(d2 > zero(), d * recip(dist), V3{zero(), splat(1.0), zero()});
  s.overlap = rs - dist;
  const V8 arm_i = ri - half * s.overlap, arm_j = rj - half * s.overlap;
  const V8 mm = a.mass * b.mass;
  s.v_rel = a.v - b.v - arm_i * cross(a.w, s.n) - arm_j * cross(b.w, s.n);
  s.r_eff = ri * rj * recip(rs);
  s.m_eff = mm * recip(a.mass + b.mass);
  s.inv_m = (a.mass + b.mass) * recip(mm);
  V3 spring = load3(m, col.spring_in, c);
  const V3 f = paper_force(law, s, dt, spring);
  const V3 nxf = cross(s.n, f);
  store3(m, col.out.force, c, f);
  store3(m, col.out.arm_cross, c, arm_i * nxf);
  store3(m, col.out.spring, c, spring);
  // IEEE: the step's largest ratio is compared with the limit, and equals
  // the scalar law's.
  store(m, col.out.overlap_ratio + c, div_exact(s.overlap, min(ri, rj)));
  store3(m, reaction.force, c, -f);
  store3(m, reaction.torque, c, -(arm_j * nxf));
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
  for (std::size_t c = 0; c < nc; c += 8)
    eight_pairs(lanes(c, nc), c, law, dt, records, bi, bj, col, reaction);
}

}  // namespace demix::detail

#endif
