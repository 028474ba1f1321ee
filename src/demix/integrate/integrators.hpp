// Time integrators, written per particle so that the engine can fuse them
// with its own loops. Both advance positions and angular velocities; the
// force evaluation happens between the two halves.
//
//   gear6:  predict(i) -> forces at the predicted state -> correct(i)
//   verlet: first_half(i) -> forces -> second_half(i)
#pragma once

#include <cstddef>

#include "demix/particles/particles.hpp"

namespace demix {

enum class IntegratorKind { kGear6, kVerlet };

/// The components of a Vec3 array as one array of 3n doubles (x0 y0 z0 x1 ...):
/// Vec3 is three doubles without padding, so the integrators can run over the
/// components in one vectorisable loop.
inline double* components(std::vector<Vec3>& v) {
  return reinterpret_cast<double*>(v.data());
}
inline const double* components(const std::vector<Vec3>& v) {
  return reinterpret_cast<const double*>(v.data());
}
static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double));

/// Gear's predictor-corrector (Allen & Tildesley, Computer Simulation of
/// Liquids, 1987, Sect. 3.2 and Appendix E). Positions: a second-order ODE
/// with six values q_k = dt^k/k! d^k x/dt^k, k = 0..5. Angular velocities: the
/// first-order ODE dw/dt = T/I with five values w_k = dt^k/k! d^k w/dt^k,
/// k = 0..4 (the same order of accuracy as the velocity in the position
/// scheme). The predictor is the Taylor series (Pascal's triangle); the
/// corrector spreads the difference between the evaluated and the predicted
/// acceleration over all values.
namespace gear6 {

/// Corrector coefficients, second-order equation, 6 values (x is 2nd order).
inline constexpr double kPosition[6] = {3.0 / 16.0,  251.0 / 360.0, 1.0,
                                        11.0 / 18.0, 1.0 / 6.0,     1.0 / 60.0};
/// Corrector coefficients, first-order equation, 5 values.
inline constexpr double kAngular[5] = {251.0 / 720.0, 1.0, 11.0 / 12.0, 1.0 / 3.0, 1.0 / 24.0};

/// Advances x, v (= q1/dt), w and the stored derivatives by the predictor.
inline void predict(Particles& p, std::size_t i, double dt, double inv_dt) {
  Vec3& q2 = p.x_deriv[0][i];
  Vec3& q3 = p.x_deriv[1][i];
  Vec3& q4 = p.x_deriv[2][i];
  const Vec3& q5 = p.x_deriv[3][i];
  const Vec3 q1 = p.v[i] * dt;
  p.x[i] += q1 + q2 + q3 + q4 + q5;
  p.v[i] = (q1 + 2.0 * q2 + 3.0 * q3 + 4.0 * q4 + 5.0 * q5) * inv_dt;
  q2 += 3.0 * q3 + 6.0 * q4 + 10.0 * q5;
  q3 += 4.0 * q4 + 10.0 * q5;
  q4 += 5.0 * q5;

  Vec3& w1 = p.w_deriv[0][i];
  Vec3& w2 = p.w_deriv[1][i];
  Vec3& w3 = p.w_deriv[2][i];
  const Vec3& w4 = p.w_deriv[3][i];
  p.w[i] += w1 + w2 + w3 + w4;
  w1 += 2.0 * w2 + 3.0 * w3 + 4.0 * w4;
  w2 += 3.0 * w3 + 6.0 * w4;
  w3 += 4.0 * w4;
}

/// Corrects with the force and torque evaluated at the predicted state.
inline void correct(Particles& p, std::size_t i, double dt, double inv_dt) {
  const double half_dt2 = 0.5 * dt * dt;
  const Vec3 dq = p.force[i] * (half_dt2 * p.inv_mass[i]) - p.x_deriv[0][i];
  p.x[i] += kPosition[0] * dq;
  p.v[i] += (kPosition[1] * inv_dt) * dq;
  p.x_deriv[0][i] += dq;
  p.x_deriv[1][i] += kPosition[3] * dq;
  p.x_deriv[2][i] += kPosition[4] * dq;
  p.x_deriv[3][i] += kPosition[5] * dq;

  const Vec3 dw = p.torque[i] * (dt * p.inv_inertia[i]) - p.w_deriv[0][i];
  p.w[i] += kAngular[0] * dw;
  p.w_deriv[0][i] += dw;
  p.w_deriv[1][i] += kAngular[2] * dw;
  p.w_deriv[2][i] += kAngular[3] * dw;
  p.w_deriv[3][i] += kAngular[4] * dw;
}

namespace detail {

// The loops of predict_range() and correct_range() over the components k of
// particles [begin, end) (k = 3 i + c). Parameters, not locals, carry the
// __restrict: that is what lets the compiler vectorise without alias checks.
inline void predict_positions(std::size_t k0, std::size_t k1, double dt, double inv_dt,
                              double* __restrict x, double* __restrict v, double* __restrict q2,
                              double* __restrict q3, double* __restrict q4,
                              const double* __restrict q5) {
  for (std::size_t k = k0; k < k1; ++k) {
    const double q1 = v[k] * dt;
    x[k] += q1 + q2[k] + q3[k] + q4[k] + q5[k];
    v[k] = (q1 + 2.0 * q2[k] + 3.0 * q3[k] + 4.0 * q4[k] + 5.0 * q5[k]) * inv_dt;
    q2[k] += 3.0 * q3[k] + 6.0 * q4[k] + 10.0 * q5[k];
    q3[k] += 4.0 * q4[k] + 10.0 * q5[k];
    q4[k] += 5.0 * q5[k];
  }
}

inline void predict_rotations(std::size_t k0, std::size_t k1, double* __restrict w,
                              double* __restrict w1, double* __restrict w2, double* __restrict w3,
                              const double* __restrict w4) {
  for (std::size_t k = k0; k < k1; ++k) {
    w[k] += w1[k] + w2[k] + w3[k] + w4[k];
    w1[k] += 2.0 * w2[k] + 3.0 * w3[k] + 4.0 * w4[k];
    w2[k] += 3.0 * w3[k] + 6.0 * w4[k];
    w3[k] += 4.0 * w4[k];
  }
}

inline void correct_positions(std::size_t i0, std::size_t i1, double half_dt2, double inv_dt,
                              const double* __restrict f, const double* __restrict inv_m,
                              double* __restrict x, double* __restrict v, double* __restrict q2,
                              double* __restrict q3, double* __restrict q4, double* __restrict q5) {
  for (std::size_t i = i0; i < i1; ++i) {
    const double s = half_dt2 * inv_m[i];
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t k = 3 * i + c;
      const double dq = f[k] * s - q2[k];
      x[k] += kPosition[0] * dq;
      v[k] += (kPosition[1] * inv_dt) * dq;
      q2[k] += dq;
      q3[k] += kPosition[3] * dq;
      q4[k] += kPosition[4] * dq;
      q5[k] += kPosition[5] * dq;
    }
  }
}

inline void correct_rotations(std::size_t i0, std::size_t i1, double dt, const double* __restrict t,
                              const double* __restrict inv_i, double* __restrict w,
                              double* __restrict w1, double* __restrict w2, double* __restrict w3,
                              double* __restrict w4) {
  for (std::size_t i = i0; i < i1; ++i) {
    const double s = dt * inv_i[i];
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t k = 3 * i + c;
      const double dw = t[k] * s - w1[k];
      w[k] += kAngular[0] * dw;
      w1[k] += dw;
      w2[k] += kAngular[2] * dw;
      w3[k] += kAngular[3] * dw;
      w4[k] += kAngular[4] * dw;
    }
  }
}

}  // namespace detail

/// predict() for particles [begin, end), written over the components so that
/// the compiler vectorises it; the same arithmetic in the same order as
/// predict(), so the results are bit-identical.
inline void predict_range(Particles& p, std::size_t begin, std::size_t end, double dt,
                          double inv_dt) {
  detail::predict_positions(3 * begin, 3 * end, dt, inv_dt, components(p.x), components(p.v),
                            components(p.x_deriv[0]), components(p.x_deriv[1]),
                            components(p.x_deriv[2]), components(p.x_deriv[3]));
  detail::predict_rotations(3 * begin, 3 * end, components(p.w), components(p.w_deriv[0]),
                            components(p.w_deriv[1]), components(p.w_deriv[2]),
                            components(p.w_deriv[3]));
}

/// correct() for particles [begin, end), over the components; bit-identical
/// to correct().
inline void correct_range(Particles& p, std::size_t begin, std::size_t end, double dt,
                          double inv_dt) {
  detail::correct_positions(begin, end, 0.5 * dt * dt, inv_dt, components(p.force),
                            p.inv_mass.data(), components(p.x), components(p.v),
                            components(p.x_deriv[0]), components(p.x_deriv[1]),
                            components(p.x_deriv[2]), components(p.x_deriv[3]));
  detail::correct_rotations(begin, end, dt, components(p.torque), p.inv_inertia.data(),
                            components(p.w), components(p.w_deriv[0]), components(p.w_deriv[1]),
                            components(p.w_deriv[2]), components(p.w_deriv[3]));
}

/// Starts the scheme from a force evaluation at the initial state: second
/// derivatives from the forces, higher ones zero.
inline void start(Particles& p, std::size_t i, double dt) {
  p.x_deriv[0][i] = p.force[i] * (0.5 * dt * dt * p.inv_mass[i]);
  p.w_deriv[0][i] = p.torque[i] * (dt * p.inv_inertia[i]);
  for (int k = 1; k < 4; ++k)
    p.x_deriv[k][i] = p.w_deriv[k][i] = Vec3{};
}

}  // namespace gear6

/// Velocity Verlet (kick-drift-kick). The force at t + dt is evaluated with
/// the half-step velocity, the usual choice for velocity-dependent DEM forces.
namespace verlet {

inline void first_half(Particles& p, std::size_t i, double dt) {
  p.v[i] += p.force[i] * (0.5 * dt * p.inv_mass[i]);
  p.w[i] += p.torque[i] * (0.5 * dt * p.inv_inertia[i]);
  p.x[i] += p.v[i] * dt;
}

inline void second_half(Particles& p, std::size_t i, double dt) {
  p.v[i] += p.force[i] * (0.5 * dt * p.inv_mass[i]);
  p.w[i] += p.torque[i] * (0.5 * dt * p.inv_inertia[i]);
}

}  // namespace verlet

}  // namespace demix
