// Gear's sixth-order predictor-corrector.
#pragma once

#include <cstddef>

#include "demix/integrate/range.hpp"
#include "demix/particles/particles.hpp"

namespace demix {

/// Gear's predictor-corrector (Allen & Tildesley, Computer Simulation of
/// Liquids, 1987, Sect. 3.2 and Appendix E). Positions: a second-order ODE
/// with six values q_k = dt^k/k! d^k x/dt^k, k = 0..5 (x, v dt, then
/// Particles::x_deriv). Angular velocities: the first-order ODE dw/dt = T/I
/// with five values w_k = dt^k/k! d^k w/dt^k, k = 0..4 (w, then
/// Particles::w_deriv; the same order of accuracy as the velocity in the
/// position scheme). The predictor is the Taylor series (Pascal's triangle);
/// the corrector spreads the difference between the evaluated and the
/// predicted acceleration over all values.
///
/// One step: predict -> forces at the predicted state -> correct. Every
/// member works on a range of particles, in loops over the components that
/// the compiler vectorises; a range of one particle is the textbook scheme.
class Gear6 {
 public:
  /// Corrector coefficients, second-order equation, 6 values (x is 2nd order).
  static constexpr double kPosition[6] = {3.0 / 16.0,  251.0 / 360.0, 1.0,
                                          11.0 / 18.0, 1.0 / 6.0,     1.0 / 60.0};
  /// Corrector coefficients, first-order equation, 5 values.
  static constexpr double kAngular[5] = {251.0 / 720.0, 1.0, 11.0 / 12.0, 1.0 / 3.0, 1.0 / 24.0};

  explicit Gear6(double dt) : dt_(dt), inv_dt_(1.0 / dt) {}
  double dt() const { return dt_; }

  /// Gives the particles the derivatives the scheme keeps (zero).
  void prepare(Particles& p) const { p.set_gear_storage(true); }

  /// Starts the scheme from a force evaluation at the initial state: second
  /// derivatives from the forces, higher ones zero.
  void start(Particles& p, ParticleRange r) const {
    for (std::size_t i = r.begin; i < r.end; ++i) {
      p.x_deriv[0][i] = p.force[i] * (0.5 * dt_ * dt_ * p.inv_mass[i]);
      p.w_deriv[0][i] = p.torque[i] * (dt_ * p.inv_inertia[i]);
      for (int k = 1; k < 4; ++k)
        p.x_deriv[k][i] = p.w_deriv[k][i] = Vec3{};
    }
  }

  /// Advances x, v (= q1/dt), w and the stored derivatives by the predictor.
  void predict(Particles& p, ParticleRange r) const {
    predict_positions(3 * r.begin, 3 * r.end, dt_, inv_dt_, components(p.x), components(p.v),
                      components(p.x_deriv[0]), components(p.x_deriv[1]), components(p.x_deriv[2]),
                      components(p.x_deriv[3]));
    predict_rotations(3 * r.begin, 3 * r.end, components(p.w), components(p.w_deriv[0]),
                      components(p.w_deriv[1]), components(p.w_deriv[2]), components(p.w_deriv[3]));
  }

  /// correct() then predict() in one pass over the values: the same
  /// operations in the same order, so the same bits, with each value loaded
  /// and stored once (the step that predicts the next, Simulation::advance).
  void correct_and_predict(Particles& p, ParticleRange r) const {
    for_component_chunks(r, 0.5 * dt_ * dt_, p.inv_mass.data(),
                         [&](std::size_t k0, std::size_t k1, const double* s) {
                           correct_predict_positions(
                               k0, k1, s, dt_, inv_dt_, components(p.force), components(p.x),
                               components(p.v), components(p.x_deriv[0]), components(p.x_deriv[1]),
                               components(p.x_deriv[2]), components(p.x_deriv[3]));
                         });
    for_component_chunks(
        r, dt_, p.inv_inertia.data(), [&](std::size_t k0, std::size_t k1, const double* s) {
          correct_predict_rotations(k0, k1, s, components(p.torque), components(p.w),
                                    components(p.w_deriv[0]), components(p.w_deriv[1]),
                                    components(p.w_deriv[2]), components(p.w_deriv[3]));
        });
  }

  /// Corrects with the force and torque evaluated at the predicted state.
  void correct(Particles& p, ParticleRange r) const {
    for_component_chunks(r, 0.5 * dt_ * dt_, p.inv_mass.data(),
                         [&](std::size_t k0, std::size_t k1, const double* s) {
                           correct_positions(k0, k1, s, inv_dt_, components(p.force),
                                             components(p.x), components(p.v),
                                             components(p.x_deriv[0]), components(p.x_deriv[1]),
                                             components(p.x_deriv[2]), components(p.x_deriv[3]));
                         });
    for_component_chunks(r, dt_, p.inv_inertia.data(),
                         [&](std::size_t k0, std::size_t k1, const double* s) {
                           correct_rotations(k0, k1, s, components(p.torque), components(p.w),
                                             components(p.w_deriv[0]), components(p.w_deriv[1]),
                                             components(p.w_deriv[2]), components(p.w_deriv[3]));
                         });
  }

 private:
  double dt_, inv_dt_;  ///< s, 1/s

  // The loops over the components k of the particles (k = 3 i + c); s is
  // for_component_chunks' factor from k0 on. Parameters, not locals, carry the
  // __restrict: that is what lets the compiler vectorise without alias
  // checks.
  static void predict_positions(std::size_t k0, std::size_t k1, double dt, double inv_dt,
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

  static void predict_rotations(std::size_t k0, std::size_t k1, double* __restrict w,
                                double* __restrict w1, double* __restrict w2, double* __restrict w3,
                                const double* __restrict w4) {
    for (std::size_t k = k0; k < k1; ++k) {
      w[k] += w1[k] + w2[k] + w3[k] + w4[k];
      w1[k] += 2.0 * w2[k] + 3.0 * w3[k] + 4.0 * w4[k];
      w2[k] += 3.0 * w3[k] + 6.0 * w4[k];
      w3[k] += 4.0 * w4[k];
    }
  }

  static void correct_positions(std::size_t k0, std::size_t k1, const double* __restrict s,
                                double inv_dt, const double* __restrict f, double* __restrict x,
                                double* __restrict v, double* __restrict q2, double* __restrict q3,
                                double* __restrict q4, double* __restrict q5) {
    for (std::size_t k = k0; k < k1; ++k) {
      const double dq = f[k] * s[k - k0] - q2[k];
      x[k] += kPosition[0] * dq;
      v[k] += (kPosition[1] * inv_dt) * dq;
      q2[k] += dq;
      q3[k] += kPosition[3] * dq;
      q4[k] += kPosition[4] * dq;
      q5[k] += kPosition[5] * dq;
    }
  }

  // correct_positions() then predict_positions(), element by element: the
  // same expressions, written out again. Through shared helpers per
  // component (by reference, or by value in a struct) the step was 11 % and
  // 3 % slower (demix_bench_scale, 2026-12-22): the compiler then vectorised
  // these loops less well. Gear6.CorrectAndPredictInOnePassIsCorrectThenPredict
  // holds the two forms to the same bits.
  static void correct_predict_positions(std::size_t k0, std::size_t k1, const double* __restrict s,
                                        double dt, double inv_dt, const double* __restrict f,
                                        double* __restrict x, double* __restrict v,
                                        double* __restrict q2, double* __restrict q3,
                                        double* __restrict q4, double* __restrict q5) {
    for (std::size_t k = k0; k < k1; ++k) {
      const double dq = f[k] * s[k - k0] - q2[k];
      const double xc = x[k] + kPosition[0] * dq, vc = v[k] + (kPosition[1] * inv_dt) * dq,
                   q2c = q2[k] + dq, q3c = q3[k] + kPosition[3] * dq,
                   q4c = q4[k] + kPosition[4] * dq, q5c = q5[k] + kPosition[5] * dq;
      const double q1 = vc * dt;
      x[k] = xc + (q1 + q2c + q3c + q4c + q5c);
      v[k] = (q1 + 2.0 * q2c + 3.0 * q3c + 4.0 * q4c + 5.0 * q5c) * inv_dt;
      q2[k] = q2c + (3.0 * q3c + 6.0 * q4c + 10.0 * q5c);
      q3[k] = q3c + (4.0 * q4c + 10.0 * q5c);
      q4[k] = q4c + 5.0 * q5c;
      q5[k] = q5c;
    }
  }

  // correct_rotations() then predict_rotations(), element by element.
  static void correct_predict_rotations(std::size_t k0, std::size_t k1, const double* __restrict s,
                                        const double* __restrict t, double* __restrict w,
                                        double* __restrict w1, double* __restrict w2,
                                        double* __restrict w3, double* __restrict w4) {
    for (std::size_t k = k0; k < k1; ++k) {
      const double dw = t[k] * s[k - k0] - w1[k];
      const double wc = w[k] + kAngular[0] * dw, w1c = w1[k] + dw, w2c = w2[k] + kAngular[2] * dw,
                   w3c = w3[k] + kAngular[3] * dw, w4c = w4[k] + kAngular[4] * dw;
      w[k] = wc + (w1c + w2c + w3c + w4c);
      w1[k] = w1c + (2.0 * w2c + 3.0 * w3c + 4.0 * w4c);
      w2[k] = w2c + (3.0 * w3c + 6.0 * w4c);
      w3[k] = w3c + 4.0 * w4c;
      w4[k] = w4c;
    }
  }

  static void correct_rotations(std::size_t k0, std::size_t k1, const double* __restrict s,
                                const double* __restrict t, double* __restrict w,
                                double* __restrict w1, double* __restrict w2, double* __restrict w3,
                                double* __restrict w4) {
    for (std::size_t k = k0; k < k1; ++k) {
      const double dw = t[k] * s[k - k0] - w1[k];
      w[k] += kAngular[0] * dw;
      w1[k] += dw;
      w2[k] += kAngular[2] * dw;
      w3[k] += kAngular[3] * dw;
      w4[k] += kAngular[4] * dw;
    }
  }
};

}  // namespace demix
