#include "demix/contact/hertz_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace demix::contact {
namespace {

// Elastic Hertz impact in closed form (Johnson 1985, Sect. 11.4): in the
// units L, T of hertz_calibration.hpp the overlap peaks at x_m = (5/4)^{2/5}
// and the contact lasts 2 x_m B, B = int_0^1 (1 - u^{5/2})^{-1/2} du
// = Gamma(7/5) Gamma(1/2) / Gamma(9/10).
const double kXm = std::pow(1.25, 0.4);
const double kTau = 2.0 * kXm * std::tgamma(1.4) * std::tgamma(0.5) / std::tgamma(0.9);

TEST(HertzCalibration, ElasticCollisionMatchesClosedForm) {
  const HertzCollision c = hertz_collision(0.0);
  EXPECT_NEAR(c.contact_time, kTau, 1e-9 * kTau);
  EXPECT_NEAR(c.restitution, 1.0, 1e-9);
  EXPECT_NEAR(c.max_overlap, kXm, 1e-9);
  // The peak force is sampled on the integration steps: within 1e-6.
  EXPECT_NEAR(c.max_force, std::pow(kXm, 1.5), 1e-6);
}

TEST(HertzCalibration, ContactTimeIsTheClassicalHertzFormula) {
  // t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5} (e.g. Chung & Ooi 2011, Eq. 3).
  const double e_star = 2.5e10, r_eff = 0.005, m_eff = 0.0058, v = 20.0;
  const HertzScales u = hertz_scales(e_star, r_eff, m_eff, v);
  const double t_c = kTau * u.time;
  const double expected = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * v), 0.2);
  EXPECT_NEAR(t_c, expected, 2e-4 * expected);  // 2.868 is rounded to 4 digits
  EXPECT_NEAR(hertz_speed_for_length(e_star, r_eff, m_eff, u.length), v, 1e-12 * v);
}

TEST(HertzCalibration, InversionReturnsTheRequestedRestitution) {
  double previous = INFINITY;
  for (double e : {0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 1.0}) {
    const double zeta = hertz_damping_for_restitution(e);
    EXPECT_LT(zeta, previous) << "zeta must fall as e rises";
    previous = zeta;
    EXPECT_NEAR(hertz_collision(zeta).restitution, e, 1e-10) << "e = " << e;
  }
  EXPECT_EQ(hertz_damping_for_restitution(1.0), 0.0);
  EXPECT_THROW(hertz_damping_for_restitution(0.0), std::invalid_argument);
  EXPECT_THROW(hertz_damping_for_restitution(1.5), std::invalid_argument);
}

TEST(HertzCalibration, TsujiFormIsExactOnlyWithoutTheClamp) {
  // Unclamped, zeta = sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2) gives e (the
  // damped Hertz oscillator has this exact solution: Antypov & Elliott,
  // EPL 94, 50004, 2011). With the clamp at zero force the contact ends
  // earlier and the sphere leaves faster: asking 0.5 gives 0.55.
  for (double e : {0.1, 0.5, 0.9}) {
    const double zeta = tsuji_damping(e);
    EXPECT_NEAR(hertz_collision(zeta, false).restitution, e, 1e-7) << "e = " << e;
    EXPECT_GT(hertz_collision(zeta, true).restitution, e + 1e-3) << "e = " << e;
  }
  EXPECT_NEAR(hertz_collision(tsuji_damping(0.5)).restitution, 0.5503, 1e-3);
}

TEST(HertzCalibration, RayleighTime) {
  // Glass of Chung & Ooi's test 1: r = 0.01 m, rho = 2800 kg/m^3, E = 4.8e10 Pa,
  // nu = 0.2, so G = 2e10 Pa, shear-wave speed sqrt(G / rho) = 2672.6 m/s, and
  // t_R = pi 0.01 / 2672.6 / (0.1631 * 0.2 + 0.8766) = 1.2929e-5 s.
  EXPECT_NEAR(rayleigh_time(0.01, 2800.0, 2e10, 0.2), 1.2929e-5, 1e-9);
}

}  // namespace
}  // namespace demix::contact
