// What the integrators (and the force pass) loop over: a range of particles,
// and the components of a Vec3 array as one array of doubles.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

/// Particles [begin, end) of a Particles set: what one block of the step's
/// loops works on. A single particle i is {i, i + 1}.
struct ParticleRange {
  std::size_t begin = 0, end = 0;
};

/// The components of a Vec3 array as one array of 3n doubles (x0 y0 z0 x1 ...):
/// Vec3 is three doubles without padding, so loops can run over the
/// components in one vectorisable loop.
inline double* components(std::vector<Vec3>& v) {
  return reinterpret_cast<double*>(v.data());
}
inline const double* components(const std::vector<Vec3>& v) {
  return reinterpret_cast<const double*>(v.data());
}
static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double));

/// Runs kernel(k0, k1, s) over the components k of the particles of r
/// (k = 3 i + c) in chunks [k0, k1), with s[k - k0] = scale *
/// per_particle[k / 3]: each particle's factor (its 1/m or 1/I) spread over
/// its three components, so that an integrator's loops are flat loops over
/// components. With the factor taken per particle inside them, the compiler
/// vectorised them over particles, and unpacked and repacked every array's
/// x, y and z: about two shuffles per value, most of Gear-6's corrector's
/// time (perf, 2026-12-22). The same products, so the same bits.
template <class Kernel>
void for_component_chunks(ParticleRange r, double scale, const double* per_particle,
                          Kernel&& kernel) {
  constexpr std::size_t kChunk = 64;  // particles
  alignas(64) double s[3 * kChunk];
  for (std::size_t a = r.begin; a < r.end; a += kChunk) {
    const std::size_t b = std::min(r.end, a + kChunk);
    for (std::size_t i = a; i < b; ++i) {
      const double f = scale * per_particle[i];
      s[3 * (i - a)] = s[3 * (i - a) + 1] = s[3 * (i - a) + 2] = f;
    }
    kernel(3 * a, 3 * b, s);
  }
}

}  // namespace demix
