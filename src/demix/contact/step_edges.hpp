// The steps in which a contact starts or ends. A contact force starts at
// first touch and stops at release, in general between two steps, with a
// jump (a linear dashpot), a kink (a linear spring; the clamp at zero force)
// or a power law (Hertz). The integrators sample the force at the steps only
// and treat the samples as those of a smooth force: where the contact starts
// or ends within a step, the impulse they give is wrong by an amount that
// depends on where in the step the edge falls, an error of first order in dt
// for a jump, second order for a kink. These functions give the laws the
// sample that makes the impulse right; docs/contact-laws.md ("The steps in
// which a contact starts or ends") derives them and gives the measurements.
//
// The edge is located from the contact's own state: at first touch the pair
// has moved at its approach speed u = -v_n since the touch, so the sample
// lies x = h / (u dt) steps after it (exact for the free flight before the
// touch, which is what both integrators extrapolate over the step that
// straddles it). At release, from the overlap and the separation speed (and
// the force's own rate), see release_steps().
//
// Sampled impulse of an edge (Euler-Maclaurin; the Hurwitz zeta function
// zeta(s, a), e.g. Apostol, Introduction to Analytic Number Theory, 1976,
// ch. 12, or DLMF 25.11): a force a s^p of the time s since the edge, sampled
// at s = (k + x) dt, k = 0, 1, ..., gives the sampled impulse
//   dt sum_k a ((k + x) dt)^p = integral of the force + a dt^{p+1} zeta(-p, x)
// + the usual trapezoidal end terms where the contact is smooth. Replacing
// the first sample g_1 = a (x dt)^p by g_1 - a dt^p zeta(-p, x), that is
// (zeta(-p, x) = x^p + zeta(-p, 1 + x)) by
//   W_p(x) g_1 / x^p,   W_p(x) = -zeta(-p, 1 + x),
// removes the edge's error. W_0(x) = 1/2 + x (a jump). For p = 1 (a kink)
// -zeta(-1, 1 + x) = x (1 + x)/2 + 1/12, whose 1/12 is the trapezoidal
// rule's ordinary second-order term (dt^2/12 times the jump of the force's
// slope), present for every force and cancelled between the onset and the
// release of a collision; the laws keep the part of the partial step:
// W_1(x) / x = (1 + x)/2. The same holds, mirrored in time, for the last
// sample before a release.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace demix::contact {

/// How the run's integrator samples the contact forces, for the edge
/// corrections; each law's set_up() takes it from LawContext::sampling,
/// which the scenario sets from its integrator (scenario/setup.cpp). 64 bits wide:
/// the force pass reads it in its vectorised loop, where a byte-sized field
/// stops the vectoriser.
enum class StepSampling : std::int64_t {
  /// No edge correction: the law as written (and as LAMMPS evaluates it).
  kUncorrected,
  /// Gear-6: the law sees the predicted state at the step, which moves
  /// smoothly (position, velocity and their derivatives).
  kPredicted,
  /// Velocity Verlet (kick, drift, kick): the law sees the velocity of the
  /// half step before, and after this step's kick the pair drifts at
  /// v_n + dt F_n / m* until the next force.
  kKickDrift,
};

/// Effective first sample of a force that jumps at the edge (p = 0), x
/// steps from it (0 < x <= 1): g (1/2 + x).
inline double edge_jump(double g, double x) {
  return g * (0.5 + x);
}

/// Effective first sample of a force that grows linearly from the edge
/// (p = 1, a kink): g (1 + x)/2.
inline double edge_kink(double g, double x) {
  return 0.5 * g * (1.0 + x);
}

/// W_p(x) = -zeta(-p, 1 + x) on [0, 1] for p = 3/2 and 1/4, as
/// W_p(0) + x + x (1 - x) Q(x): exact at x = 0 (W_p(0) = -zeta(-p), Riemann's
/// zeta) and x = 1 (W_p(1) = W_p(0) + 1, from zeta(s, a) = a^{-s} +
/// zeta(s, a + 1)), Q a least-squares fit of degree 4 on 400 Chebyshev nodes
/// to values of mpmath.zeta (error below 3e-7 and 7e-7).
inline double hurwitz_w32(double x) {
  const double q =
      -0.68817196595091634 +
      x * (-0.14046866549245937 +
           x * (0.02213118686091101 + x * (-0.0067275785648674676 + x * 0.0014087202299282473)));
  return 0.025485201889833036 + x + x * (1.0 - x) * q;
}
inline double hurwitz_w14(double x) {
  const double q =
      -0.13967512870461651 +
      x * (0.044099138902566226 +
           x * (-0.022924932426296708 + x * (0.01097817515925301 - x * 0.0028012409870893447)));
  return 0.32045126422857728 + x + x * (1.0 - x) * q;
}

/// Effective first sample of g = a s^{3/2} (Hertz's elastic force), x
/// steps from the edge: W_{3/2}(x) g / x^{3/2}, written with r = 1/x >= 1.
inline double edge_pow32(double g, double x, double r) {
  return hurwitz_w32(x) * g * (r * std::sqrt(r));
}

/// Effective first sample of g = a s^{1/4} (Hertz's damping force).
inline double edge_pow14(double g, double x, double r) {
  return hurwitz_w14(x) * g * std::sqrt(std::sqrt(r));
}

/// Effective sample of a force g that stops with a jump at a release x steps
/// ahead, spread over the last two samples. The last sample before the edge
/// (x in (0, 1]) needs g (1/2 + x), the one before it g. But x is an
/// estimate, and the sample's own corrected force moves the edge: near
/// x = 1 the next sample may still touch, and would then take its share a
/// second time. So the share is made a continuous function E(x) g of the
/// distance, with E(x) + E(x + 1) = (1/2 + x) + 1 for x in (0, 1], E = 1 from
/// x = 2 on and E(0) = 0 (a sample on the edge takes nothing, as one beyond
/// it): E = 3x/2 below 1, 2 - x/2 up to 2. An error in x then costs in
/// proportion, never a whole share.
inline double edge_jump_release(double g, double x) {
  return g * (x < 1.0 ? 1.5 * x : (x < 2.0 ? 2.0 - 0.5 * x : 1.0));
}

/// Steps (of dt) until the overlap h > 0 closes at separation speed v = v_n >
/// 0, for a contact whose own force f (N, along n) accelerates the separation
/// at a = f inv_m (inv_m = 1/m*), to second order in a: with kick-drift, the
/// drift at the velocity after this step's kick, h / (v + dt a) = q (1 - a dt
/// / v + ...); else at constant acceleration, the root of h = v t + a t^2/2,
/// t = (h/v) (1 - a h / (2 v^2) + ...), q = h / (v dt) the steps at speed v.
/// Infinite beyond two steps (q >= 2, where no edge is near and the series
/// would not hold). One division: the law is evaluated for every contact.
inline double release_steps(double h, double v, double f, double inv_m, double dt,
                            bool kick_drift) {
  const double a = f * inv_m;
  const double inv = 1.0 / (v * dt), q = h * inv;
  const double rel = kick_drift ? a * dt * dt * inv : 0.5 * a * h * dt * dt * inv * inv;
  const double x = q * (1.0 - rel + (kick_drift ? rel * rel : 0.0));
  return q < 2.0 && rel < 0.5 ? x : INFINITY;
}

}  // namespace demix::contact
