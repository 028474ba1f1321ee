#pragma once
// One particle's fields into a message and out of it (scatter, gather,
// migration): every field of Particles::for_each_field, the Gear-6
// derivatives only when the run integrates with Gear-6.
#include <cstddef>
#include <string_view>
#include <type_traits>
#include <vector>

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

/// Keeps the particles `rows` of p (indices in increasing order), in that
/// order: each field compacted in place, in one pass over it.
inline void keep_particles(Particles& p, const std::vector<std::uint32_t>& rows) {
  const std::size_t n = p.size();
  p.for_each_field([&](std::string_view, auto& f) {
    if (f.size() != n) return;  // a field the integrator does not use (empty)
    std::size_t k = 0;
    for (const std::uint32_t i : rows)
      f[k++] = f[i];
    f.resize(k);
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
