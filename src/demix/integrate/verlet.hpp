// Velocity Verlet (kick-drift-kick).
#pragma once

#include <cstddef>

#include "demix/integrate/range.hpp"
#include "demix/particles/particles.hpp"

namespace demix {

/// Velocity Verlet: predict is the first half kick and the drift, correct
/// the second half kick. The force at t + dt is evaluated with the
/// half-step velocity, the usual choice for velocity-dependent DEM forces.
/// Angular velocities are kicked like velocities.
class Verlet {
 public:
  explicit Verlet(double dt) : dt_(dt) {}
  double dt() const { return dt_; }

  /// The scheme keeps no state of its own.
  void prepare(Particles& p) const { p.set_gear_storage(false); }
  /// The first step starts from the forces of the initial state: nothing to do.
  void start(Particles&, ParticleRange) const {}

  /// v += F dt / 2m, w += T dt / 2I, x += v dt.
  void predict(Particles& p, ParticleRange r) const {
    kick(r, 0.5 * dt_, components(p.force), p.inv_mass.data(), components(p.v));
    kick(r, 0.5 * dt_, components(p.torque), p.inv_inertia.data(), components(p.w));
    drift(r, dt_, components(p.v), components(p.x));
  }

  /// v += F dt / 2m, w += T dt / 2I with the forces at the new positions.
  void correct(Particles& p, ParticleRange r) const {
    kick(r, 0.5 * dt_, components(p.force), p.inv_mass.data(), components(p.v));
    kick(r, 0.5 * dt_, components(p.torque), p.inv_inertia.data(), components(p.w));
  }

 private:
  double dt_;  ///< s

  // Loops over the components k = 3 i + c of the particles of r.
  static void kick(ParticleRange r, double half_dt, const double* f, const double* inv_m,
                   double* v) {
    for_component_chunks(r, half_dt, inv_m, [&](std::size_t k0, std::size_t k1, const double* s) {
      kick_components(k0, k1, s, f, v);
    });
  }
  static void kick_components(std::size_t k0, std::size_t k1, const double* __restrict s,
                              const double* __restrict f, double* __restrict v) {
    for (std::size_t k = k0; k < k1; ++k)
      v[k] += f[k] * s[k - k0];
  }
  static void drift(ParticleRange r, double dt, const double* __restrict v, double* __restrict x) {
    for (std::size_t k = 3 * r.begin; k < 3 * r.end; ++k)
      x[k] += v[k] * dt;
  }
};

}  // namespace demix
