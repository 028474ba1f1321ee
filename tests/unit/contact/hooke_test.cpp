#include "demix/contact/hooke.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace demix::contact {
namespace {

/// The contact arithmetic of LAMMPS's PairGranHookeHistory::compute()
/// (src/GRANULAR/pair_gran_hooke_history.cpp), transcribed step by step in
/// its own variables: del = x_i - x_j (unnormalised), vtr the tangential
/// relative velocity at the contact, shear the history. Returns the force
/// on i; shear is updated.
Vec3 lammps_hooke_history(const HookeParams& p, const Vec3& del, double radsum, double meff,
                          const Vec3& vr, const Vec3& vrot, double dt, Vec3& shear) {
  const double rsq = norm2(del), r = std::sqrt(rsq), rinv = 1.0 / r, rsqinv = 1.0 / rsq;
  const double vnnr = dot(vr, del);
  const Vec3 vn = del * (vnnr * rsqinv);
  const Vec3 vt = vr - vn;
  const double damp = meff * p.gamma_n * vnnr * rsqinv;
  const double ccel = p.k_n * (radsum - r) * rinv - damp;
  const Vec3 vtr = vt + vrot;  // vrot: the rotational part, tangential
  shear += vtr * dt;
  const double shrmag = norm(shear);
  const double rsht = dot(shear, del) * rsqinv;
  shear -= rsht * del;
  Vec3 fs = -(p.k_t * shear + meff * p.gamma_t * vtr);
  const double fsm = norm(fs), fn = p.mu * std::abs(ccel * r);
  if (fsm > fn) {
    if (shrmag != 0.0) {
      shear = (fn / fsm) * (shear + meff * p.gamma_t * vtr * (1.0 / p.k_t)) -
              meff * p.gamma_t * vtr * (1.0 / p.k_t);
      fs *= fn / fsm;
    } else {
      fs = Vec3{};
    }
  }
  return del * ccel + fs;
}

// contact.txt; the edge corrections off: LAMMPS samples the edges as they fall.
const HookeParams kPeers{5000.0, 2.0 / 7.0 * 5000.0,        795.776, 397.888,
                         0.5,    StepSampling::kUncorrected};

TEST(Hooke, MatchesLammpsArithmetic) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int sliding = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 n0{u(rng), u(rng), u(rng)};
    const Vec3 n = n0 * (1.0 / norm(n0));
    const double radsum = 0.02, h = 1e-4 * (1.5 + u(rng)), r = radsum - h;
    const double meff = 1e-3 * (1.1 + u(rng));
    const Vec3 vr{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
    Vec3 vrot{0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)};
    vrot -= dot(vrot, n) * n;
    // A spring from an earlier step, a little out of the current plane.
    Vec3 spring{2e-4 * u(rng), 2e-4 * u(rng), 2e-4 * u(rng)};
    Vec3 shear = spring;

    ContactState s;
    s.n = n;
    s.overlap = h;
    s.r_eff = 0.005;
    s.m_eff = meff;
    s.v_rel = vr + vrot;
    s.dt = 2e-5;
    const ContactForce f = hooke_force(kPeers, s, spring);
    const Vec3 ref = lammps_hooke_history(kPeers, n * r, radsum, meff, vr, vrot, s.dt, shear);
    EXPECT_LT(norm(f.force - ref), 1e-12 * norm(ref)) << "trial " << trial;
    EXPECT_LT(norm(spring - shear), 1e-12 * (norm(shear) + 1e-12)) << "trial " << trial;
    sliding += f.sliding;
  }
  // Both regimes were exercised.
  EXPECT_GT(sliding, 100);
  EXPECT_LT(sliding, 1900);
}

TEST(Hooke, NormalForceIsNotClamped) {
  ContactState s;
  s.n = {0, 0, 1};
  s.overlap = 1e-5;
  s.m_eff = 1e-3;
  s.v_rel = {0, 0, 1.0};  // receding fast
  Vec3 spring;
  const ContactForce f = hooke_force(kPeers, s, spring);
  EXPECT_NEAR(f.normal, 5000.0 * 1e-5 - 1e-3 * 795.776 * 1.0, 1e-15);
  EXPECT_LT(f.normal, 0.0);
  EXPECT_DOUBLE_EQ(f.force.z, f.normal);
}

TEST(Hooke, SlidingResetPutsSpringAndDampingAtTheLimit) {
  ContactState s;
  s.n = {0, 1, 0};
  s.overlap = 1e-4;
  s.m_eff = 1e-3;
  s.v_rel = {0.2, 0, 0};
  s.dt = 2e-5;
  Vec3 spring{1e-3, 0, 0};
  const ContactForce f = hooke_force(kPeers, s, spring);
  ASSERT_TRUE(f.sliding);
  const double limit = kPeers.mu * std::abs(f.normal);
  // The next evaluation at the same state sees spring + damping exactly at the limit.
  const Vec3 total = kPeers.k_t * spring + s.m_eff * kPeers.gamma_t * s.v_rel;
  EXPECT_NEAR(norm(total), limit, 1e-12 * limit);
  EXPECT_NEAR(std::hypot(f.force.x, f.force.z), limit, 1e-12 * limit);
}

TEST(Hooke, SpringIsProjectedWithoutRescaling) {
  ContactState s;
  s.n = {0, 1, 0};
  s.overlap = 1e-5;
  s.m_eff = 1e-3;
  Vec3 spring{3e-6, 4e-6, 0};  // from a plane tilted against the current one
  HookeParams p = kPeers;
  p.mu = 10.0;
  hooke_force(p, s, spring);
  EXPECT_DOUBLE_EQ(spring.x, 3e-6);
  EXPECT_DOUBLE_EQ(spring.y, 0.0);
}

TEST(Hooke, CollisionMatchesThePeersContactTable) {
  // ../shared/peers/contact.txt: the e and t_c LAMMPS's closed form gives for
  // pairs of spheres of density 700 kg/m^3 (m_eff = m / 2).
  const auto m_eff = [](double r) { return 0.5 * 4.0 / 3.0 * M_PI * r * r * r * 700.0; };
  const CollisionOutcome mean = hooke_collision(5000.0, m_eff(0.010), 795.776);
  EXPECT_NEAR(mean.restitution, 0.500, 0.0005);
  EXPECT_NEAR(mean.contact_time, 0.001742, 0.0000005);
  const CollisionOutcome small = hooke_collision(5000.0, m_eff(0.005), 795.776);
  EXPECT_NEAR(small.restitution, 0.787, 0.0005);
  EXPECT_NEAR(small.contact_time, 0.0006032, 0.00000005);
  const CollisionOutcome large = hooke_collision(5000.0, m_eff(0.015), 795.776);
  EXPECT_NEAR(large.restitution, 0.258, 0.0005);
  EXPECT_NEAR(large.contact_time, 0.003403, 0.0000005);
  EXPECT_FALSE(std::isfinite(hooke_collision(5000.0, 1.0, 795.776).contact_time));
}

}  // namespace
}  // namespace demix::contact
