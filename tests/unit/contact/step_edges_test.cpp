// The edge corrections of contact/step_edges.hpp: the sampled impulse of a
// force that starts at an edge between two samples, and the laws' use of it.
#include "demix/contact/step_edges.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "demix/contact/laws.hpp"

namespace demix::contact {
namespace {

// W_p(x) = -zeta(-p, 1 + x), values from mpmath.zeta (30 digits).
TEST(StepEdges, HurwitzWeightsMatchTheZetaFunction) {
  const double x[3] = {0.1, 0.5, 0.9};
  const double w32[3] = {0.0623047196442129, 0.337078568241545, 0.853427008494159};
  const double w14[3] = {0.408258026042042, 0.789911470378469, 1.2103359298709};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(hurwitz_w32(x[k]), w32[k], 3e-7) << x[k];
    EXPECT_NEAR(hurwitz_w14(x[k]), w14[k], 7e-7) << x[k];
  }
  // -zeta(-p) at x = 0, and W(1) = W(0) + 1 (zeta(s, a) = a^-s + zeta(s, a + 1)):
  // a first sample just after the edge and one just before the next sample
  // give the same sampled impulse.
  EXPECT_DOUBLE_EQ(hurwitz_w32(0.0), 0.025485201889833036);
  EXPECT_DOUBLE_EQ(hurwitz_w14(0.0), 0.32045126422857728);
  EXPECT_DOUBLE_EQ(hurwitz_w32(1.0), hurwitz_w32(0.0) + 1.0);
  EXPECT_DOUBLE_EQ(hurwitz_w14(1.0), hurwitz_w14(0.0) + 1.0);
}

/// The sampled impulse (dt = 1) of g(s) = s^p, sampled at s = k + x for
/// k = 0 .. n-1 with the first sample `first`, less the integral up to the
/// last sample and the Euler-Maclaurin terms of that (smooth) end:
/// sum = integral + g(T)/2 + g'(T)/12 - g'''(T)/720 + the edge's constant.
double edge_constant(double p, double x, double first, int n = 300) {
  double sum = first;
  for (int k = 1; k < n; ++k)
    sum += std::pow(k + x, p);
  const double t = n - 1 + x;
  const double d1 = p * std::pow(t, p - 1), d3 = p * (p - 1) * (p - 2) * std::pow(t, p - 3);
  return sum - (std::pow(t, p + 1) / (p + 1) + std::pow(t, p) / 2 + d1 / 12 - d3 / 720);
}

TEST(StepEdges, TheFirstSampleMakesTheSampledImpulseRight) {
  for (double x : {0.05, 0.3, 0.77, 1.0}) {
    // A jump (p = 0) and Hertz's two powers: the constant is removed.
    EXPECT_NEAR(edge_constant(0.0, x, edge_jump(1.0, x)), 0.0, 1e-9) << x;
    EXPECT_NEAR(edge_constant(1.5, x, edge_pow32(std::pow(x, 1.5), x, 1.0 / x)), 0.0, 1e-6) << x;
    EXPECT_NEAR(edge_constant(0.25, x, edge_pow14(std::pow(x, 0.25), x, 1.0 / x)), 0.0, 1e-6) << x;
    // A kink: what remains is -1/12, the trapezoidal rule's ordinary term
    // dt^2 [g'] / 12 that the release cancels (step_edges.hpp).
    EXPECT_NEAR(edge_constant(1.0, x, edge_kink(x, x)), -1.0 / 12.0, 1e-9) << x;
    // As sampled, the edge costs zeta(-p, x): 1/2 - x for a jump.
    EXPECT_NEAR(edge_constant(0.0, x, 1.0), 0.5 - x, 1e-9) << x;
  }
}

TEST(StepEdges, AJumpAtReleaseIsSharedContinuouslyByTheLastTwoSamples) {
  for (double x : {0.0, 0.2, 0.5, 0.999, 1.0}) {
    // The last two samples give the exact sampled impulse g (1/2 + x) + g.
    EXPECT_NEAR(edge_jump_release(1.0, x) + edge_jump_release(1.0, x + 1.0), 1.5 + x, 1e-15);
  }
  EXPECT_EQ(edge_jump_release(1.0, 0.0), 0.0);  // a sample on the edge, as one beyond it
  EXPECT_NEAR(edge_jump_release(1.0, 1.0 - 1e-12), edge_jump_release(1.0, 1.0), 1e-11);
  EXPECT_NEAR(edge_jump_release(1.0, 2.0 - 1e-12), 1.0, 1e-11);
  EXPECT_EQ(edge_jump_release(1.0, 2.5), 1.0);
  EXPECT_EQ(edge_jump_release(1.0, INFINITY), 1.0);
}

TEST(StepEdges, ReleaseSteps) {
  const double h = 1e-5, v = 0.2, m = 1e-3, dt = 1e-4;  // half a step at speed v
  for (double f : {-0.5, 0.0, 0.3}) {
    const double a = f / m;
    // Constant acceleration, to second order: h = v t + a t^2 / 2 + O(a^2).
    const double t = release_steps(h, v, f, 1.0 / m, dt, false) * dt;
    EXPECT_NEAR(h - v * t - 0.5 * a * t * t, 0.0, 2.0 * h * std::pow(a * h / (v * v), 2) + 1e-20)
        << f;
    // Kick-drift: the drift at the velocity after the kick, h / (v + a dt), to
    // second order in a dt / v.
    const double exact = h / ((v + dt * a) * dt);
    EXPECT_NEAR(release_steps(h, v, f, 1.0 / m, dt, true), exact,
                2.0 * exact * std::pow(std::abs(a * dt / v), 3) + 1e-15)
        << f;
  }
  // No edge within two steps: far, or pulled back before the overlap closes.
  EXPECT_GE(release_steps(5e-5, v, 0.0, 1.0 / m, dt, false), 2.0);
  EXPECT_GE(release_steps(h, v, -1e3, 1.0 / m, dt, false), 2.0);
  EXPECT_GE(release_steps(h, v, -1e3, 1.0 / m, dt, true), 2.0);
}

ContactState state(double h, double vn, double dt = 1e-5) {
  ContactState s;
  s.n = {0.0, 1.0, 0.0};
  s.overlap = h;
  s.r_eff = 0.005;
  s.m_eff = 1.5e-3;
  s.v_rel = {0.0, vn, 0.0};
  s.dt = dt;
  return s;
}

PaperParams paper(StepSampling sampling) {
  PaperParams p = paper_stiffness(1.0e7, 0.3);
  p.gamma_n = 2000.0;
  p.gamma_t = 500.0;
  p.mu = 0.5;
  p.sampling = sampling;
  return p;
}

TEST(StepEdges, PaperLawCorrectsOnlyTheStepsOfAnEdge) {
  const PaperParams plain = paper(StepSampling::kUncorrected);
  const double k = plain.k_n * 0.005, c = 1.5e-3 * plain.gamma_n, dt = 1e-5;
  for (StepSampling sampling : {StepSampling::kPredicted, StepSampling::kKickDrift}) {
    const PaperParams p = paper(sampling);
    // First touch 0.3 of a step ago: the spring's kink and the damping's jump.
    const double u = 0.5, h = 0.3 * u * dt;
    EXPECT_NEAR(paper_normal_force(p, state(h, -u), -u),
                k * h * (1.0 + 0.3) / 2.0 + c * u * (0.5 + 0.3), 1e-12);
    EXPECT_EQ(paper_normal_force(plain, state(h, -u), -u), k * h + c * u);
    // Contacts away from an edge: the law as written, bit for bit.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> uh(2e-6, 1e-4), uv(-0.05, 0.05);
    for (int n = 0; n < 1000; ++n) {
      const double hh = uh(rng), vn = uv(rng);
      if (hh < std::abs(vn) * dt) continue;  // first touch within the step
      const double f = k * hh - c * vn;
      if (vn > 0 && f < (k * vn + plain.gamma_n * f) * 2.0 * dt) continue;  // near the clamp
      EXPECT_EQ(paper_normal_force(p, state(hh, vn), vn),
                paper_normal_force(plain, state(hh, vn), vn));
    }
    // At rest: untouched.
    EXPECT_EQ(paper_normal_force(p, state(3e-7, 0.0), 0.0), k * 3e-7);
  }
}

TEST(StepEdges, PaperLawReleaseIsContinuousAndSeesTheIntegrator) {
  const PaperParams gear = paper(StepSampling::kPredicted),
                    verlet = paper(StepSampling::kKickDrift);
  const PaperParams plain = paper(StepSampling::kUncorrected);
  const double k = plain.k_n * 0.005, c = 1.5e-3 * plain.gamma_n, v = 0.3;
  // Separating: the clamp (k h = c v) comes nearer as h falls; scan h across
  // the last step before it (the force falls by (k v + gamma f) dt per step).
  const double h_clamp = c * v / k, band = 2.0 * v * 1e-5;
  double last_gear = -1, last_verlet = -1;
  int corrected = 0;
  const double dh = 1e-3 * band, jump = 2.0 * k * dh;  // at most 1.5 k dh between neighbours
  for (double h = h_clamp + 2.0 * band; h > h_clamp; h -= dh) {
    const double fp = paper_normal_force(plain, state(h, v), v);
    const double fg = paper_normal_force(gear, state(h, v), v);
    const double fv = paper_normal_force(verlet, state(h, v), v);
    EXPECT_LE(fg, fp);  // the last sample carries half to all of the force
    EXPECT_GE(fg, 0.5 * fp);
    corrected += fg < fp;
    if (last_gear >= 0) {  // continuous in the state: no jump as the edge enters the step
      EXPECT_NEAR(fg, last_gear, jump);
      EXPECT_NEAR(fv, last_verlet, jump);
    }
    last_gear = fg, last_verlet = fv;
  }
  EXPECT_GT(corrected, 100);
  // Kick-drift takes the velocity after this step's kick: another sample.
  const double h = h_clamp + 0.1 * band;
  EXPECT_NE(paper_normal_force(gear, state(h, v), v), paper_normal_force(verlet, state(h, v), v));
}

TEST(StepEdges, HookeAwayFromAnEdgeIsLammpsAndAtRestUntouched) {
  HookeParams p{5000.0, 2.0 / 7.0 * 5000.0, 795.776, 397.888, 0.5, StepSampling::kPredicted};
  HookeParams plain = p;
  plain.sampling = StepSampling::kUncorrected;
  EXPECT_EQ(hooke_normal_force(p, state(1e-4, 0.0), 0.0), 5000.0 * 1e-4);
  EXPECT_EQ(hooke_normal_force(p, state(1e-4, 0.01), 0.01),
            hooke_normal_force(plain, state(1e-4, 0.01), 0.01));
  // At the release the damping's jump is shared: 3x/2 of it in the last sample.
  const double v = 0.5, h = 0.4 * v * 1e-5;
  const double x =
      release_steps(h, v, 5000.0 * h - 1.5e-3 * 795.776 * v, 1.0 / 1.5e-3, 1e-5, false);
  EXPECT_NEAR(hooke_normal_force(p, state(h, v), v),
              5000.0 * h * (1 + x) / 2 - 1.5 * x * 1.5e-3 * 795.776 * v, 1e-12);
}

TEST(StepEdges, HertzOnsetUsesTheHurwitzWeights) {
  HertzMindlinParams p = hertz_moduli(1e7, 0.3, false);
  p.damping_n = 0.2;
  p.sampling = StepSampling::kPredicted;
  HertzMindlinParams plain = p;
  plain.sampling = StepSampling::kUncorrected;
  const double u = 1.0, dt = 1e-5, x = 0.6, h = x * u * dt;
  const ContactState s = state(h, -u, dt);
  const double s_n = 2.0 * p.e_star * std::sqrt(s.r_eff * h);
  const double c_n = 2.0 * p.damping_n * std::sqrt(s.m_eff * s_n);
  const double fe = 2.0 / 3.0 * s_n * h, fd = c_n * u;
  EXPECT_NEAR(hertz_normal_force(p, s, -u, s_n, c_n),
              hurwitz_w32(x) * fe / std::pow(x, 1.5) + hurwitz_w14(x) * fd / std::pow(x, 0.25),
              1e-12 * (fe + fd));
  EXPECT_EQ(hertz_normal_force(plain, s, -u, s_n, c_n), fe + fd);
}

}  // namespace
}  // namespace demix::contact
