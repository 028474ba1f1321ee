#include "demix/contact/hertz_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace demix::contact {

namespace {

/// State of the dimensionless collision: overlap x and its rate v.
struct State {
  double x = 0, v = 0;
};

struct Ode {
  double c = 0;  ///< 2 sqrt(3/2) zeta
  bool clamp = true;

  /// Dimensionless normal force (>= 0 when clamped).
  double force(const State& s) const {
    const double x = std::max(s.x, 0.0);
    const double f = x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * s.v;
    return clamp ? std::max(f, 0.0) : f;
  }
  State rate(const State& s) const { return {s.v, -force(s)}; }
};

/// One Dormand-Prince 5(4) step of size h; err gets the error estimate.
State dp_step(const Ode& ode, const State& y, double h, double& err) {
  const auto add = [](const State& a, double h_,
                      std::initializer_list<std::pair<double, State>> ks) {
    State r = a;
    for (const auto& [w, k] : ks)
      r.x += h_ * w * k.x, r.v += h_ * w * k.v;
    return r;
  };
  const State k1 = ode.rate(y);
  const State k2 = ode.rate(add(y, h, {{1.0 / 5, k1}}));
  const State k3 = ode.rate(add(y, h, {{3.0 / 40, k1}, {9.0 / 40, k2}}));
  const State k4 = ode.rate(add(y, h, {{44.0 / 45, k1}, {-56.0 / 15, k2}, {32.0 / 9, k3}}));
  const State k5 = ode.rate(
      add(y, h,
          {{19372.0 / 6561, k1}, {-25360.0 / 2187, k2}, {64448.0 / 6561, k3}, {-212.0 / 729, k4}}));
  const State k6 = ode.rate(add(y, h,
                                {{9017.0 / 3168, k1},
                                 {-355.0 / 33, k2},
                                 {46732.0 / 5247, k3},
                                 {49.0 / 176, k4},
                                 {-5103.0 / 18656, k5}}));
  const State y5 = add(y, h,
                       {{35.0 / 384, k1},
                        {500.0 / 1113, k3},
                        {125.0 / 192, k4},
                        {-2187.0 / 6784, k5},
                        {11.0 / 84, k6}});
  const State k7 = ode.rate(y5);
  const State y4 = add(y, h,
                       {{5179.0 / 57600, k1},
                        {7571.0 / 16695, k3},
                        {393.0 / 640, k4},
                        {-92097.0 / 339200, k5},
                        {187.0 / 2100, k6},
                        {1.0 / 40, k7}});
  err = std::max(std::abs(y5.x - y4.x), std::abs(y5.v - y4.v));
  return y5;
}

}  // namespace

HertzCollision hertz_collision(double zeta, bool clamp) {
  if (!(zeta >= 0.0)) throw std::invalid_argument("damping ratio must be >= 0");
  const Ode ode{2.0 * std::sqrt(1.5) * zeta, clamp};
  // The contact is over when the (clamped) force vanishes on the way out, or
  // the overlap is back to zero.
  const auto ended = [&](const State& s) {
    return s.x <= 0.0 || (clamp && s.v < 0.0 && ode.force(s) <= 0.0);
  };

  // The largest step keeps the sampled peak force within 1e-6 of the true one.
  // Start just after first touch (x ~ t, v ~ 1 up to O(t^{5/4})).
  constexpr double kStart = 1e-14, kTol = 1e-12, kMaxStep = 2e-3;
  double t = kStart, h = 1e-6;
  State y{kStart, 1.0};
  HertzCollision out;
  for (int it = 0; it < 10'000'000; ++it) {
    double err = 0.0;
    State next = dp_step(ode, y, h, err);
    if (err > kTol) {
      h *= std::max(0.1, 0.9 * std::pow(kTol / err, 0.2));
      continue;
    }
    if (ended(next)) {
      // Bisect the step length for the end of the contact.
      double lo = 0.0, hi = h;
      for (int k = 0; k < 200 && hi - lo > 1e-17; ++k) {
        const double mid = 0.5 * (lo + hi);
        double e = 0.0;
        (ended(dp_step(ode, y, mid, e)) ? hi : lo) = mid;
      }
      double e = 0.0;
      next = dp_step(ode, y, hi, e);
      out.contact_time = t + hi;
      out.restitution = -next.v;
      return out;
    }
    if (y.v > 0.0 && next.v <= 0.0) {
      // Bisect for the turning point: the largest overlap.
      double lo = 0.0, hi = h;
      for (int k = 0; k < 200 && hi - lo > 1e-17; ++k) {
        const double mid = 0.5 * (lo + hi);
        double e = 0.0;
        (dp_step(ode, y, mid, e).v > 0.0 ? lo : hi) = mid;
      }
      double e = 0.0;
      out.max_overlap = dp_step(ode, y, lo, e).x;
    }
    y = next;
    t += h;
    out.max_force = std::max(out.max_force, ode.force(y));
    out.max_overlap = std::max(out.max_overlap, y.x);
    h = std::min(kMaxStep, h * std::min(5.0, 0.9 * std::pow(kTol / std::max(err, 1e-300), 0.2)));
  }
  throw std::runtime_error("hertz_collision: the contact did not end");
}

double hertz_damping_for_restitution(double restitution) {
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw std::invalid_argument("restitution must be in (0, 1]");
  if (restitution == 1.0) return 0.0;
  // e(zeta) falls monotonically from 1 at zeta = 0: bracket, then bisect.
  double lo = 0.0, hi = 0.5;
  while (hertz_collision(hi).restitution > restitution) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e6) throw std::invalid_argument("restitution too small to reach");
  }
  for (int it = 0; it < 100 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertz_collision(mid).restitution > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double tsuji_damping(double restitution) {
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw std::invalid_argument("restitution must be in (0, 1]");
  const double l = std::log(restitution);
  return std::sqrt(5.0 / 6.0) * std::abs(l) /
         std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

HertzScales hertz_scales(double e_star, double r_eff, double m_eff, double impact_speed) {
  const double k = 4.0 / 3.0 * e_star * std::sqrt(r_eff);
  HertzScales s;
  s.length = std::pow(m_eff * impact_speed * impact_speed / k, 0.4);
  s.time = s.length / impact_speed;
  s.force = k * s.length * std::sqrt(s.length);
  return s;
}

double hertz_speed_for_length(double e_star, double r_eff, double m_eff, double length) {
  // L = (m* v^2 / K)^{2/5}  <=>  v = sqrt(K L^{5/2} / m*).
  const double k = 4.0 / 3.0 * e_star * std::sqrt(r_eff);
  return std::sqrt(k * std::pow(length, 2.5) / m_eff);
}

double rayleigh_time(double radius, double density, double shear_modulus, double poisson_ratio) {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

}  // namespace demix::contact
