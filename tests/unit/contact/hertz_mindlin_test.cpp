#include "demix/contact/hertz_mindlin.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "demix/contact/hertz_calibration.hpp"

namespace demix::contact {
namespace {

HertzMindlinParams glass(double zeta = 0.0, double kappa = 0.0, double mu = 0.5) {
  HertzMindlinParams p = hertz_moduli(4.8e10, 0.2, false);
  p.damping_n = zeta;
  p.damping_t = kappa;
  p.mu = mu;
  return p;
}

ContactState state(double h, const Vec3& v_rel = {}) {
  ContactState s;
  s.n = {0, 1, 0};
  s.overlap = h;
  s.r_eff = 0.005;
  s.m_eff = 0.0058;
  s.v_rel = v_rel;
  s.dt = 1e-7;
  return s;
}

TEST(HertzMindlin, Moduli) {
  const double e = 7.0e10, nu = 0.3, g = e / (2.0 * (1.0 + nu));
  const HertzMindlinParams wall = hertz_moduli(e, nu, true), pair = hertz_moduli(e, nu, false);
  EXPECT_DOUBLE_EQ(wall.e_star, e / (1.0 - nu * nu));
  EXPECT_DOUBLE_EQ(wall.g_star, g / (2.0 - nu));
  EXPECT_DOUBLE_EQ(pair.e_star, e / (2.0 * (1.0 - nu * nu)));
  EXPECT_DOUBLE_EQ(pair.g_star, g / (2.0 * (2.0 - nu)));
}

TEST(HertzMindlin, ElasticNormalForceIsTheGradientOfHertzEnergy) {
  // U = (8/15) E* sqrt(R*) h^{5/2}; F = dU/dh = (4/3) E* sqrt(R*) h^{3/2}.
  const HertzMindlinParams p = glass();
  const auto energy = [&](double h) {
    return 8.0 / 15.0 * p.e_star * std::sqrt(0.005) * std::pow(h, 2.5);
  };
  for (double h : {1e-6, 1e-5, 1e-4}) {
    Vec3 spring;
    const ContactForce f = hertz_mindlin_force(p, state(h), spring);
    const double dh = 1e-6 * h;
    const double grad = (energy(h + dh) - energy(h - dh)) / (2.0 * dh);
    EXPECT_NEAR(f.normal, grad, 1e-7 * grad);
    EXPECT_NEAR(f.force.y, 4.0 / 3.0 * p.e_star * std::sqrt(0.005 * h) * h, 1e-12 * f.normal);
    EXPECT_EQ(f.force.x, 0.0);
  }
}

TEST(HertzMindlin, DampingAndClampAtZero) {
  const double zeta = 0.3, h = 1e-5, vn = -2.0;  // approaching
  const HertzMindlinParams p = glass(zeta);
  Vec3 spring;
  const ContactForce f = hertz_mindlin_force(p, state(h, {0, vn, 0}), spring);
  const double s_n = 2.0 * p.e_star * std::sqrt(0.005 * h);
  const double c_n = 2.0 * zeta * std::sqrt(0.0058 * s_n);
  EXPECT_NEAR(f.normal, 2.0 / 3.0 * s_n * h - c_n * vn, 1e-12 * f.normal);
  // Receding fast: the damping would pull; the law gives zero instead.
  const ContactForce g = hertz_mindlin_force(p, state(h, {0, 50.0, 0}), spring);
  EXPECT_EQ(g.normal, 0.0);
  EXPECT_EQ(norm(g.force), 0.0);
}

TEST(HertzMindlin, MindlinSpringBelowTheCoulombLimit) {
  const HertzMindlinParams p = glass(0.0, 0.0, 0.5);
  const double h = 1e-5;
  Vec3 spring{1e-8, 0, 0};
  const ContactForce f = hertz_mindlin_force(p, state(h), spring);
  const double k_t = 8.0 * p.g_star * std::sqrt(0.005 * h);
  EXPECT_FALSE(f.sliding);
  EXPECT_NEAR(f.force.x, -k_t * 1e-8, 1e-12 * k_t * 1e-8);
  EXPECT_EQ(spring.x, 1e-8);
}

TEST(HertzMindlin, CoulombCapAndSpringShortened) {
  const double mu = 0.3, h = 1e-5;
  const HertzMindlinParams p = glass(0.1, 2.0 / 7.0, mu);
  Vec3 spring{1e-5, 0, 2e-5};  // far beyond the elastic limit
  const ContactForce f = hertz_mindlin_force(p, state(h, {0.5, 0, -0.1}), spring);
  const Vec3 ft = f.force - f.normal * Vec3{0, 1, 0};
  const double k_t = 8.0 * p.g_star * std::sqrt(0.005 * h);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(norm(ft), mu * f.normal, 1e-12 * f.normal);
  EXPECT_NEAR(k_t * norm(spring), mu * f.normal, 1e-9 * f.normal);
  EXPECT_LT(dot(ft, Vec3{1, 0, 2}), 0.0);  // opposes the spring
}

TEST(HertzMindlin, ObjectiveUnderRotationOfTheContact) {
  // Turning the whole contact by 90 degrees about z turns the force with it.
  const HertzMindlinParams p = glass(0.2, 2.0 / 7.0, 0.5);
  ContactState a = state(2e-5, {0.01, -0.1, 0.02});
  Vec3 sa{1e-7, 0, -2e-7};
  const auto rot = [](const Vec3& v) { return Vec3{-v.y, v.x, v.z}; };
  ContactState b = a;
  b.n = rot(a.n);
  b.v_rel = rot(a.v_rel);
  Vec3 sb = rot(sa);
  const ContactForce fa = hertz_mindlin_force(p, a, sa), fb = hertz_mindlin_force(p, b, sb);
  const Vec3 diff = fb.force - rot(fa.force);
  EXPECT_LT(norm(diff), 1e-12 * norm(fa.force));
  EXPECT_LT(norm(sb - rot(sa)), 1e-20);
}

TEST(HertzMindlin, LawReproducesItsCalibratedRestitution) {
  // A 1-DOF head-on collision integrated with the law itself (velocity
  // Verlet, t_c / 20000): the rebound speed over the impact speed is the e the
  // damping was calibrated for. Checks law and calibration against each other.
  for (double e : {0.2, 0.6, 0.9}) {
    const HertzMindlinParams p = glass(hertz_damping_for_restitution(e));
    const double m = 0.0058, v0 = 3.0;
    const HertzScales u = hertz_scales(p.e_star, 0.005, m, v0);
    const double dt = 3.3 * u.time / 20000.0;
    double h = 0.0, v = v0;  // overlap and its rate
    Vec3 spring;
    const auto accel = [&](double hh, double vv) {
      ContactState s = state(hh, {0, -vv, 0});
      return hh > 0.0 ? -hertz_mindlin_force(p, s, spring).normal / m : 0.0;
    };
    double a = 0.0;
    for (int k = 0; k < 10'000'000 && h >= 0.0; ++k) {
      v += 0.5 * dt * a;
      h += dt * v;
      a = accel(h, v);
      v += 0.5 * dt * a;
      if (h > 0.0 && v < 0.0 && a == 0.0) break;  // force gone: the sphere leaves
    }
    EXPECT_NEAR(-v / v0, e, 2e-4) << "e = " << e;
  }
}

}  // namespace
}  // namespace demix::contact
