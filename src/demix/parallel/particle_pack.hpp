#pragma once
// One particle's fields into a message and out of it (scatter, gather,
// migration): every field of Particles::for_each_field, the Gear-6
// derivatives only when the run integrates with Gear-6.
#include <cstddef>
#include <string_view>
#include <type_traits>

#include "demix/parallel/comm.hpp"
#include "demix/particles/particles.hpp"

namespace demix::parallel {

inline bool is_derivative(std::string_view field) {
  return field.starts_with("x_d") || field.starts_with("w_d");
}

/// Appends every field of particle i to `out` (a Packer, or a ByteCounter).
template <class Out>
void put_particle(Out& out, Particles& p, std::size_t i, bool gear) {
  p.for_each_field([&](std::string_view name, auto& f) {
    if (gear || !is_derivative(name)) out.put(f[i]);
  });
}

/// Room for n more particles in the fields get_particle fills (so that a
/// share built one particle at a time does not grow past its size).
inline void reserve_particles(Particles& p, std::size_t n, bool gear) {
  p.for_each_field([&](std::string_view name, auto& f) {
    if (gear || !is_derivative(name)) f.reserve(f.size() + n);
  });
}

/// Appends the next particle of `in` to p.
inline void get_particle(Unpacker& in, Particles& p, bool gear) {
  p.for_each_field([&](std::string_view name, auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    if (gear || !is_derivative(name)) f.push_back(in.get<T>());
  });
}

}  // namespace demix::parallel
