// Particles: the spheres, stored as a structure of arrays.
//
// Every per-particle quantity is one std::vector, and `for_each_field` visits
// them all: resizing, reordering (by cell, for locality), checkpoints and
// output iterate over that one list, so adding a field is one line here.
//
// Units: SI. x in m, v in m/s, w (angular velocity) in rad/s, force in N,
// torque in N m, mass in kg, inv_inertia in 1/(kg m^2).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "demix/core/vec3.hpp"

namespace demix {

struct Particles {
  // --- constants of each particle ---
  std::vector<std::int64_t> id;     ///< user-visible id (from the file, or 1..N)
  std::vector<double> radius;       ///< m
  std::vector<double> mass;         ///< kg, 4/3 pi r^3 rho
  std::vector<double> inv_mass;     ///< 1/kg
  std::vector<double> inv_inertia;  ///< 1/(kg m^2), I = 2/5 m r^2

  // --- state (solver-hot) ---
  std::vector<Vec3> x;       ///< centre position, m
  std::vector<Vec3> v;       ///< velocity, m/s
  std::vector<Vec3> w;       ///< angular velocity, rad/s
  std::vector<Vec3> force;   ///< total force of the last evaluation, N
  std::vector<Vec3> torque;  ///< total torque of the last evaluation, N m

  /// Higher time derivatives kept by the Gear predictor-corrector, scaled as in
  /// Allen & Tildesley: x_deriv[k-2] = dt^k/k! d^k x/dt^k for k = 2..5 and
  /// w_deriv[k-1] = dt^k/k! d^k w/dt^k for k = 1..4. Empty for other integrators.
  std::array<std::vector<Vec3>, 4> x_deriv;
  std::array<std::vector<Vec3>, 4> w_deriv;

  std::size_t size() const { return x.size(); }

  /// Visits every per-particle array as f(name, vector&). Arrays that an
  /// integrator does not use are empty and are visited too.
  template <class F>
  void for_each_field(F&& f) {
    f("id", id);
    f("radius", radius);
    f("mass", mass);
    f("inv_mass", inv_mass);
    f("inv_inertia", inv_inertia);
    f("x", x);
    f("v", v);
    f("w", w);
    f("force", force);
    f("torque", torque);
    static constexpr std::string_view kXd[4] = {"x_d2", "x_d3", "x_d4", "x_d5"};
    static constexpr std::string_view kWd[4] = {"w_d1", "w_d2", "w_d3", "w_d4"};
    for (int k = 0; k < 4; ++k)
      f(kXd[k], x_deriv[k]);
    for (int k = 0; k < 4; ++k)
      f(kWd[k], w_deriv[k]);
  }

  /// Appends one sphere of the given density (kg/m^3) at rest.
  void add(std::int64_t id_, double radius_, double density, const Vec3& x_, const Vec3& v_ = {},
           const Vec3& w_ = {});

  /// Reorders all arrays: element k of the result is old element new_to_old[k].
  void permute(const std::vector<std::uint32_t>& new_to_old);

  /// Buffers for permute(): for each thread one spare array per element
  /// type, swapped with each field that thread reorders.
  struct PermuteScratch {
    struct Spares {
      std::vector<std::int64_t> i64;
      std::vector<double> f64;
      std::vector<Vec3> v3;
    };
    std::vector<Spares> threads;
  };
  /// permute() with the fields spread over the OpenMP threads, one field per
  /// thread at a time (call it from serial code): one synchronisation in
  /// all, and no allocation once the scratch has grown.
  void permute(const std::vector<std::uint32_t>& new_to_old, PermuteScratch& scratch);

  /// Allocates (zeroed) or frees the Gear derivative arrays.
  void set_gear_storage(bool enabled);

  /// Bytes held by the arrays (their capacity).
  std::size_t memory_bytes();

  /// Indices sorted by id: the order in which particles are written out.
  std::vector<std::uint32_t> order_by_id() const;

  /// Total translational and rotational kinetic energy, J.
  double kinetic_energy() const;
  double rotational_energy() const;
};

}  // namespace demix
