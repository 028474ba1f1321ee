// Restitution and contact time of the clamped paper law, against a direct
// numerical integration of the collision and against the naive closed form.
#include "demix/contact/paper_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace demix::contact {
namespace {

/// h'' = -w0^2 h - g h' from h = 0, h' = 1 until the normal force
/// w0^2 h + g h' reaches zero (RK4, 2e5 steps per undamped period).
CollisionOutcome integrate(double w0, double g) {
  const double dt = 2.0 * M_PI / w0 / 2e5;
  double h = 0, v = 1, t = 0;
  const auto acc = [&](double hh, double vv) { return -w0 * w0 * hh - g * vv; };
  for (;;) {
    const double k1h = v, k1v = acc(h, v);
    const double k2h = v + 0.5 * dt * k1v, k2v = acc(h + 0.5 * dt * k1h, v + 0.5 * dt * k1v);
    const double k3h = v + 0.5 * dt * k2v, k3v = acc(h + 0.5 * dt * k2h, v + 0.5 * dt * k2v);
    const double k4h = v + dt * k3v, k4v = acc(h + dt * k3h, v + dt * k3v);
    const double hn = h + dt / 6 * (k1h + 2 * k2h + 2 * k3h + k4h);
    const double vn = v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double f0 = w0 * w0 * h + g * v, f1 = w0 * w0 * hn + g * vn;
    if (t > 0 && f1 <= 0 && f0 > 0) {
      const double s = f0 / (f0 - f1);  // linear interpolation of the zero
      return {t + s * dt, -(v + s * (vn - v))};
    }
    h = hn, v = vn, t += dt;
  }
}

TEST(PaperCalibration, UndampedContactIsHalfAPeriodAndElastic) {
  const auto c = paper_collision(1000.0, 0.0);
  EXPECT_NEAR(c.contact_time, M_PI / 1000.0, 1e-15);
  EXPECT_NEAR(c.restitution, 1.0, 1e-15);
}

TEST(PaperCalibration, ClosedFormMatchesIntegrationInEveryRegime) {
  const double w0 = 1000.0;
  // Under-, nearly critically and over-damped (critical at g = 2 w0).
  for (double g : {100.0, 800.0, 1500.0, 1999.0, 2001.0, 3000.0, 8000.0}) {
    const auto exact = paper_collision(w0, g);
    const auto num = integrate(w0, g);
    EXPECT_NEAR(exact.restitution, num.restitution, 1e-6) << "g = " << g;
    EXPECT_NEAR(exact.contact_time, num.contact_time, 1e-6 * num.contact_time) << "g = " << g;
  }
}

TEST(PaperCalibration, InverseGivesTheRequestedRestitution) {
  for (double e : {0.05, 0.3, 0.5, 0.8, 0.99}) {
    const double g = paper_gamma_for_restitution(2500.0, e);
    EXPECT_NEAR(paper_collision(2500.0, g).restitution, e, 1e-12) << "e = " << e;
  }
  EXPECT_EQ(paper_gamma_for_restitution(2500.0, 1.0), 0.0);
  EXPECT_THROW(paper_gamma_for_restitution(2500.0, 0.0), std::invalid_argument);
  EXPECT_THROW(paper_gamma_for_restitution(2500.0, 1.5), std::invalid_argument);
}

TEST(PaperCalibration, IgnoringTheClampOverestimatesRestitution) {
  // The textbook e = exp(-beta pi / w) for the unclamped oscillator: the
  // damping it gives for e = 0.5 yields about 0.55 with the clamp.
  const double w0 = 1000.0, target = 0.5;
  const double ln = std::log(target);
  const double beta = -ln * w0 / std::sqrt(M_PI * M_PI + ln * ln);
  const double actual = paper_collision(w0, 2.0 * beta).restitution;
  EXPECT_GT(actual, 0.54);
  EXPECT_LT(actual, 0.56);
}

}  // namespace
}  // namespace demix::contact
