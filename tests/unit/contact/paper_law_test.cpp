#include "demix/contact/paper_law.hpp"

#include <gtest/gtest.h>

#include "demix/contact/paper_calibration.hpp"

namespace demix::contact {
namespace {

TEST(PaperLaw, NormalForceAndCoulombCap) {
  PaperParams p = paper_stiffness(1e7, 0.3);
  p.gamma_n = 100.0;
  p.gamma_t = 30.0;
  p.mu = 0.4;
  ContactState s;
  s.n = {1, 0, 0};
  s.overlap = 1e-4;
  s.r_eff = 0.005;
  s.m_eff = 2e-3;
  s.v_rel = {-0.1, 0.3, 0};
  s.dt = 1e-5;
  Vec3 spring{0, 1e-3, 0};
  const ContactForce f = paper_force(p, s, spring);
  EXPECT_NEAR(f.normal, p.k_n * 0.005 * 1e-4 + 2e-3 * 100.0 * 0.1, 1e-12);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(std::hypot(f.force.y, f.force.z), 0.4 * f.normal, 1e-12);
  EXPECT_LT(f.force.y, 0.0);
  // The spring alone holds the limit after sliding.
  const double k_spring = p.k_t * std::sqrt(0.005 * 1e-4);
  EXPECT_NEAR(k_spring * norm(spring), 0.4 * f.normal, 1e-9);
}

TEST(PaperLaw, SpringKeepsItsLengthWhenTheContactTurns) {
  const Vec3 turned = rotate_into_tangent_plane({3, 4, 0}, {0, 1, 0});
  EXPECT_DOUBLE_EQ(norm(turned), 5.0);
  EXPECT_DOUBLE_EQ(turned.y, 0.0);
}

TEST(PaperLaw, CalibratedRestitution) {
  const double w0 = 3000.0;
  for (double e : {0.1, 0.5, 0.9})
    EXPECT_NEAR(paper_collision(w0, paper_gamma_for_restitution(w0, e)).restitution, e, 1e-12);
}

}  // namespace
}  // namespace demix::contact
