// What the integrators (and the force pass) loop over: a range of particles,
// and the components of a Vec3 array as one array of doubles.
#pragma once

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

}  // namespace demix
