// The paper's contact law (Eq. 2) against its closed forms.
#include "demix/contact/paper_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace demix::contact {
namespace {

PaperParams params() {
  PaperParams p = paper_stiffness(1.0e7, 0.3);
  p.gamma_n = 2000.0;
  p.gamma_t = 500.0;
  p.mu = 0.5;
  return p;
}

ContactState state(Vec3 n, double h, Vec3 v) {
  ContactState s;
  s.n = n;
  s.overlap = h;
  s.r_eff = 0.005;
  s.m_eff = 1.5e-3;
  s.v_rel = v;
  s.dt = 1e-5;
  return s;
}

TEST(PaperLaw, StiffnessFromElasticConstants) {
  const PaperParams p = paper_stiffness(1.0e7, 0.3);
  EXPECT_DOUBLE_EQ(p.k_n, 4.0 / 3.0 * 1.0e7 / (2.0 * 0.7));
  const double g = 1.0e7 / (2.0 * 1.3);
  EXPECT_DOUBLE_EQ(p.k_t, 8.0 / 3.0 * g / 1.7);
}

TEST(PaperLaw, StaticNormalForceIsLinearInRadiusTimesOverlap) {
  const PaperParams p = params();
  Vec3 spring;
  const auto f = paper_force(p, state({0, 1, 0}, 1e-5, {}), spring);
  EXPECT_DOUBLE_EQ(f.force.y, p.k_n * 0.005 * 1e-5);
  EXPECT_EQ(f.force.x, 0.0);
  EXPECT_EQ(f.force.z, 0.0);
  EXPECT_FALSE(f.sliding);
}

TEST(PaperLaw, DampingResistsApproachAndSeparation) {
  const PaperParams p = params();
  Vec3 s1, s2, s3;
  const double h = 1e-5, elastic = p.k_n * 0.005 * h;
  // v_rel . n < 0: approaching; the damping adds to the repulsion.
  const auto in = paper_force(p, state({0, 1, 0}, h, {0, -0.01, 0}), s1);
  EXPECT_NEAR(in.force.y, elastic + 1.5e-3 * p.gamma_n * 0.01, 1e-12);
  const auto out = paper_force(p, state({0, 1, 0}, h, {0, 0.001, 0}), s2);
  EXPECT_NEAR(out.force.y, elastic - 1.5e-3 * p.gamma_n * 0.001, 1e-12);
  // Separating fast: the expression is negative, the law gives no tension.
  const auto fast = paper_force(p, state({0, 1, 0}, h, {0, 1.0, 0}), s3);
  EXPECT_EQ(fast.force.y, 0.0);
  EXPECT_EQ(fast.normal, 0.0);
}

TEST(PaperLaw, TangentialForceOpposesSlipBelowTheCoulombLimit) {
  const PaperParams p = params();
  const double h = 1e-4;
  Vec3 spring;
  const Vec3 vt{1e-4, 0, 0};
  const auto f = paper_force(p, state({0, 1, 0}, h, vt), spring);
  // One step from a fresh contact: spring = v_t dt.
  EXPECT_DOUBLE_EQ(spring.x, 1e-4 * 1e-5);
  const double expected = -(p.gamma_t * 1.5e-3 * 1e-4 + p.k_t * std::sqrt(0.005 * h) * 1e-9);
  EXPECT_NEAR(f.force.x, expected, 1e-15);
  EXPECT_LT(f.force.x, 0.0);
  EXPECT_FALSE(f.sliding);
  EXPECT_LT(std::abs(f.force.x), p.mu * f.normal);
}

TEST(PaperLaw, CoulombCapAndSpringShortening) {
  const PaperParams p = params();
  const double h = 1e-5;
  Vec3 spring{0, 0, 1e-3};  // a long spring: far beyond the limit
  const Vec3 vt{0, 0, 0.05};
  const auto f = paper_force(p, state({0, 1, 0}, h, vt), spring);
  EXPECT_TRUE(f.sliding);
  const double fn = p.k_n * 0.005 * h;
  EXPECT_DOUBLE_EQ(f.normal, fn);
  EXPECT_NEAR(f.force.z, -p.mu * fn, 1e-15);  // |F_t| = mu F_n, against the slip
  EXPECT_NEAR(f.force.x, 0.0, 1e-18);
  // The spring alone now carries exactly the limit.
  EXPECT_NEAR(p.k_t * std::sqrt(0.005 * h) * norm(spring), p.mu * fn, 1e-15);
}

TEST(PaperLaw, ObjectiveUnderRigidRotation) {
  // A loaded contact seen in a rotated frame: the same force, rotated.
  const PaperParams p = params();
  const double c = std::cos(0.7), s = std::sin(0.7);
  const auto rot = [&](const Vec3& a) { return Vec3{c * a.x - s * a.y, s * a.x + c * a.y, a.z}; };
  const Vec3 n{0, 1, 0}, v{2e-4, -3e-3, 1e-4};
  Vec3 spring_a{1e-6, 0, -2e-6}, spring_b = rot(spring_a);
  const auto fa = paper_force(p, state(n, 2e-5, v), spring_a);
  const auto fb = paper_force(p, state(rot(n), 2e-5, rot(v)), spring_b);
  const Vec3 ra = rot(fa.force);
  EXPECT_NEAR(norm(fa.force), norm(fb.force), 1e-15);
  EXPECT_NEAR(ra.x, fb.force.x, 1e-15);
  EXPECT_NEAR(ra.y, fb.force.y, 1e-15);
  EXPECT_NEAR(ra.z, fb.force.z, 1e-15);
}

TEST(PaperLaw, SpringFollowsAPairThatTurnsWithoutSlipping) {
  // The pair turns rigidly by 90 degrees in 1000 steps, with no relative
  // velocity at the contact: the spring turns with it, keeps its length and
  // the tangential force its magnitude.
  const PaperParams p = params();
  Vec3 spring{2e-7, 0, 0};
  const double k_spring = p.k_t * std::sqrt(0.005 * 2e-5);
  const double ft0 = k_spring * norm(spring);
  for (int k = 1; k <= 1000; ++k) {
    const double a = 0.5 * M_PI * k / 1000.0;
    const Vec3 n{-std::sin(a), std::cos(a), 0};
    const auto f = paper_force(p, state(n, 2e-5, {}), spring);
    const Vec3 ft = f.force - dot(f.force, n) * n;
    ASSERT_NEAR(norm(ft), ft0, 1e-12 * ft0) << "step " << k;
    ASSERT_NEAR(dot(spring, n), 0.0, 1e-20);
  }
  // The turn about z maps +x to +y: so did the spring.
  EXPECT_NEAR(spring.y / norm(spring), 1.0, 1e-9);
}

}  // namespace
}  // namespace demix::contact
