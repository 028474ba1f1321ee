// Observed order of accuracy of the integrators on problems with exact
// solutions: the harmonic oscillator x'' = -x (positions) and w' = -w
// (angular velocities), dt halved twice.
#include <gtest/gtest.h>

#include <cmath>

#include "demix/integrate/integrators.hpp"

namespace demix {
namespace {

/// A unit-mass particle (inv_mass = 1, inv_inertia = 1).
Particles unit_particle() {
  Particles p;
  p.add(1, 1.0, 1.0, {1.0, 0.0, 0.0}, {}, {0.0, 0.0, 1.0});
  p.inv_mass[0] = 1.0;
  p.inv_inertia[0] = 1.0;
  return p;
}

/// x(t) = cos t and w(t) = exp(-t) integrated to t_end; returns the errors.
std::pair<double, double> gear6_errors(double dt, double t_end) {
  Particles p = unit_particle();
  p.set_gear_storage(true);
  // Exact scaled derivatives at t = 0: x^(k) of cos t, w^(k) of exp(-t).
  const double xd[6] = {1, 0, -1, 0, 1, 0};
  double fact = 1, pw = 1;
  for (int k = 1; k <= 5; ++k) {
    fact *= k, pw *= dt;
    if (k >= 2) p.x_deriv[k - 2][0] = {xd[k] * pw / fact, 0, 0};
    if (k <= 4) p.w_deriv[k - 1][0] = {0, 0, (k % 2 ? -1.0 : 1.0) * pw / fact};
  }
  const Gear6 gear(dt);
  const ParticleRange all{0, 1};
  const int steps = int(std::lround(t_end / dt));
  for (int s = 0; s < steps; ++s) {
    gear.predict(p, all);
    p.force[0] = -p.x[0];   // k = m = 1
    p.torque[0] = -p.w[0];  // I = 1: w' = -w
    gear.correct(p, all);
  }
  return {std::abs(p.x[0].x - std::cos(t_end)), std::abs(p.w[0].z - std::exp(-t_end))};
}

double verlet_error(double dt, double t_end) {
  Particles p = unit_particle();
  p.force[0] = -p.x[0];
  const Verlet verlet(dt);
  const ParticleRange all{0, 1};
  const int steps = int(std::lround(t_end / dt));
  for (int s = 0; s < steps; ++s) {
    verlet.predict(p, all);
    p.force[0] = -p.x[0];
    verlet.correct(p, all);
  }
  return std::abs(p.x[0].x - std::cos(t_end));
}

TEST(IntegratorOrder, Gear6IsFifthOrderForPositions) {
  const double t_end = 4.0;
  const auto [e1, w1] = gear6_errors(0.04, t_end);
  const auto [e2, w2] = gear6_errors(0.02, t_end);
  const auto [e3, w3] = gear6_errors(0.01, t_end);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_GT(order12, 4.6);
  EXPECT_LT(order12, 5.4);
  EXPECT_GT(order23, 4.6);
  EXPECT_LT(order23, 5.4);
  EXPECT_GT(e3, 1e-13);  // still far above round-off
  // The angular scheme (5 values, first-order equation): order about 5 too.
  const double worder = std::log2(w2 / w3);
  EXPECT_GT(worder, 4.0) << w1 << " " << w2 << " " << w3;
  EXPECT_LT(worder, 6.0);
}

TEST(IntegratorOrder, VelocityVerletIsSecondOrder) {
  const double e1 = verlet_error(0.04, 4.0), e2 = verlet_error(0.02, 4.0),
               e3 = verlet_error(0.01, 4.0);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.1);
}

}  // namespace
}  // namespace demix
