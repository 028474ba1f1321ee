// Eight doubles in an AVX-512 register, with the arithmetic the hand-written
// contact kernels need written as operators, so that a kernel reads like the
// scalar law it evaluates. Square roots and reciprocals come in two kinds:
// the IEEE ones (sqrt_exact, div_exact) and the fast ones (rsqrt, recip): the
// hardware's 14-bit estimate refined by two Newton steps, whose relative
// error is below 2^-50 (a few units in the last place) for positive finite
// arguments. Every operation acts on each lane alone, so a lane's result
// does not depend on the other lanes: a contact gives the same bits in any
// position of any block. Only for builds with AVX-512 (DEMIX_AVX512_LISTING).
#pragma once

#include <immintrin.h>

namespace demix::simd {

/// Eight lanes of double.
struct V8 {
  __m512d v;
};
using M8 = __mmask8;

inline V8 splat(double x) {
  return {_mm512_set1_pd(x)};
}
inline V8 zero() {
  return {_mm512_setzero_pd()};
}
inline V8 load(M8 m, const double* p) {
  return {_mm512_maskz_loadu_pd(m, p)};
}
inline void store(M8 m, double* p, V8 a) {
  _mm512_mask_storeu_pd(p, m, a.v);
}
/// base[idx[k]] for the lanes of m (0 elsewhere).
inline V8 gather(M8 m, __m256i idx, const double* base) {
  return {_mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, idx, base, 8)};
}

inline V8 operator+(V8 a, V8 b) {
  return {_mm512_add_pd(a.v, b.v)};
}
inline V8 operator-(V8 a, V8 b) {
  return {_mm512_sub_pd(a.v, b.v)};
}
inline V8 operator*(V8 a, V8 b) {
  return {_mm512_mul_pd(a.v, b.v)};
}
inline V8 operator-(V8 a) {
  return {_mm512_xor_pd(a.v, _mm512_set1_pd(-0.0))};
}
inline V8 operator*(double s, V8 a) {
  return splat(s) * a;
}
// The all-lanes forms through their zero-masked ones: g++ 12 warns of the
// unmasked ones' undefined pass-through register (GCC bug 105593).
constexpr M8 kAll = 0xff;
inline V8 min(V8 a, V8 b) {
  return {_mm512_maskz_min_pd(kAll, a.v, b.v)};
}
inline V8 max(V8 a, V8 b) {
  return {_mm512_maskz_max_pd(kAll, a.v, b.v)};
}

inline M8 operator<(V8 a, V8 b) {
  return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ);
}
inline M8 operator<=(V8 a, V8 b) {
  return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ);
}
inline M8 operator>(V8 a, V8 b) {
  return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ);
}
/// m ? a : b, lane by lane.
inline V8 select(M8 m, V8 a, V8 b) {
  return {_mm512_mask_blend_pd(m, b.v, a.v)};
}

inline V8 div_exact(V8 a, V8 b) {
  return {_mm512_maskz_div_pd(kAll, a.v, b.v)};
}
inline V8 sqrt_exact(V8 a) {
  return {_mm512_maskz_sqrt_pd(kAll, a.v)};
}
/// 1 / a.
inline V8 recip(V8 a) {
  const __m512d one = _mm512_set1_pd(1.0);
  __m512d y = _mm512_maskz_rcp14_pd(kAll, a.v);
  y = _mm512_fmadd_pd(y, _mm512_fnmadd_pd(a.v, y, one), y);  // y (2 - a y)
  y = _mm512_fmadd_pd(y, _mm512_fnmadd_pd(a.v, y, one), y);
  return {y};
}
/// 1 / sqrt(a).
inline V8 rsqrt(V8 a) {
  const __m512d half = _mm512_set1_pd(0.5);
  const __m512d half_a = _mm512_mul_pd(half, a.v);
  __m512d y = _mm512_maskz_rsqrt14_pd(kAll, a.v);
  for (int k = 0; k < 2; ++k) {  // y (3/2 - a y^2 / 2)
    const __m512d e = _mm512_fnmadd_pd(half_a, _mm512_mul_pd(y, y), half);
    y = _mm512_fmadd_pd(y, e, y);
  }
  return {y};
}
/// sqrt(a) for a > 0 as a / sqrt(a); 0 for a = 0.
inline V8 sqrt_fast(V8 a) {
  return select(a > zero(), a * rsqrt(a), zero());
}

/// Three columns of eight lanes: a Vec3 per lane.
struct V3 {
  V8 x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(const V3& a, const V3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator-(const V3& a) {
  return {-a.x, -a.y, -a.z};
}
inline V3 operator*(V8 s, const V3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline V3 operator*(const V3& a, V8 s) {
  return s * a;
}
inline V8 dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V8 norm2(const V3& a) {
  return dot(a, a);
}
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 select(M8 m, const V3& a, const V3& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

}  // namespace demix::simd
