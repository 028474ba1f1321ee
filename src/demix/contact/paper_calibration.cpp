#include "demix/contact/paper_calibration.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace demix::contact {

CollisionOutcome paper_collision(double w0, double gamma_n) {
  // Units: scale time by 1/w0 (b = beta/w0, beta = gamma/2) and velocity by v0.
  const double b = 0.5 * gamma_n / w0;
  double tau = 0, hdot = 0;  // dimensionless end time and h' / v0 at the end (< 0)
  if (b < 1.0 - 1e-9) {
    // h = (v0/w) e^{-beta t} sin(w t), w = sqrt(w0^2 - beta^2). The force
    // w0^2 h + 2 beta h' vanishes where (w0^2 - 2 beta^2) sin + 2 beta w cos = 0,
    // i.e. w t = pi - atan2(2 beta w, w0^2 - 2 beta^2).
    const double w = std::sqrt(1.0 - b * b);
    const double phase = std::numbers::pi - std::atan2(2.0 * b * w, 1.0 - 2.0 * b * b);
    tau = phase / w;
    hdot = std::exp(-b * tau) * (w * std::cos(phase) - b * std::sin(phase)) / w;
  } else if (b > 1.0 + 1e-9) {
    // h = v0/(2s) (e^{a t} - e^{c t}), a = -beta + s, c = -beta - s,
    // s = sqrt(beta^2 - w0^2). The force vanishes where e^{2 s t} = c^2/a^2.
    const double s = std::sqrt(b * b - 1.0);
    const double a = -b + s, c = -b - s;
    tau = std::log(c / a) / s;
    hdot = (a * std::exp(a * tau) - c * std::exp(c * tau)) / (2.0 * s);
  } else {
    // Critical: h = v0 t e^{-w0 t}; the force vanishes at t = 2/w0, h' = -v0/e^2.
    tau = 2.0;
    hdot = -std::exp(-2.0);
  }
  return {tau / w0, -hdot};
}

double paper_gamma_for_restitution(double w0, double restitution) {
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw std::invalid_argument("restitution must be in (0, 1]");
  if (restitution == 1.0) return 0.0;
  // e(gamma) falls monotonically from 1 (gamma = 0) towards 0: bracket, bisect.
  double lo = 0.0, hi = w0;
  while (paper_collision(w0, hi).restitution > restitution) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e12 * w0) throw std::invalid_argument("restitution too small to reach");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (paper_collision(w0, mid).restitution > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double paper_frequency(double k_n, double r_eff, double m_eff) {
  return std::sqrt(k_n * r_eff / m_eff);
}

}  // namespace demix::contact
