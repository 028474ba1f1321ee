// The integrators' loops over components give the same bits as the textbook
// schemes written per particle with Vec3 (here, as the reference), whatever
// the ranges the step splits the particles into; so does Gear-6's corrector
// and predictor in one pass.
#include "demix/integrate/integrators.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

Particles random_particles(std::size_t n) {
  Rng rng(11);
  Particles p;
  const auto u = [&] { return Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}; };
  for (std::size_t i = 0; i < n; ++i)
    p.add(std::int64_t(i), rng.uniform(0.005, 0.015), 700.0, u(), u(), u());
  p.set_gear_storage(true);
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i] = u(), p.torque[i] = u();
    for (int k = 0; k < 4; ++k)
      p.x_deriv[k][i] = u() * 1e-6, p.w_deriv[k][i] = u() * 1e-3;
  }
  return p;
}

bool same_bits(Particles& a, Particles& b) {
  bool same = true;
  std::vector<std::vector<Vec3>*> fa, fb;
  a.for_each_field([&](std::string_view, auto& f) {
    if constexpr (std::is_same_v<std::remove_reference_t<decltype(f)>, std::vector<Vec3>>)
      fa.push_back(&f);
  });
  b.for_each_field([&](std::string_view, auto& f) {
    if constexpr (std::is_same_v<std::remove_reference_t<decltype(f)>, std::vector<Vec3>>)
      fb.push_back(&f);
  });
  for (std::size_t k = 0; k < fa.size(); ++k)
    same = same && fa[k]->size() == fb[k]->size() &&
           std::memcmp(fa[k]->data(), fb[k]->data(), fa[k]->size() * sizeof(Vec3)) == 0;
  return same;
}

// Allen & Tildesley's Gear predictor and corrector for particle i, as the
// book writes them.
void textbook_gear_predict(Particles& p, std::size_t i, double dt, double inv_dt) {
  Vec3& q2 = p.x_deriv[0][i];
  Vec3& q3 = p.x_deriv[1][i];
  Vec3& q4 = p.x_deriv[2][i];
  const Vec3& q5 = p.x_deriv[3][i];
  const Vec3 q1 = p.v[i] * dt;
  p.x[i] += q1 + q2 + q3 + q4 + q5;
  p.v[i] = (q1 + 2.0 * q2 + 3.0 * q3 + 4.0 * q4 + 5.0 * q5) * inv_dt;
  q2 += 3.0 * q3 + 6.0 * q4 + 10.0 * q5;
  q3 += 4.0 * q4 + 10.0 * q5;
  q4 += 5.0 * q5;
  Vec3& w1 = p.w_deriv[0][i];
  Vec3& w2 = p.w_deriv[1][i];
  Vec3& w3 = p.w_deriv[2][i];
  const Vec3& w4 = p.w_deriv[3][i];
  p.w[i] += w1 + w2 + w3 + w4;
  w1 += 2.0 * w2 + 3.0 * w3 + 4.0 * w4;
  w2 += 3.0 * w3 + 6.0 * w4;
  w3 += 4.0 * w4;
}

void textbook_gear_correct(Particles& p, std::size_t i, double dt, double inv_dt) {
  const double* a = Gear6::kPosition;
  const double* b = Gear6::kAngular;
  const Vec3 dq = p.force[i] * (0.5 * dt * dt * p.inv_mass[i]) - p.x_deriv[0][i];
  p.x[i] += a[0] * dq;
  p.v[i] += (a[1] * inv_dt) * dq;
  p.x_deriv[0][i] += dq;
  p.x_deriv[1][i] += a[3] * dq;
  p.x_deriv[2][i] += a[4] * dq;
  p.x_deriv[3][i] += a[5] * dq;
  const Vec3 dw = p.torque[i] * (dt * p.inv_inertia[i]) - p.w_deriv[0][i];
  p.w[i] += b[0] * dw;
  p.w_deriv[0][i] += dw;
  p.w_deriv[1][i] += b[2] * dw;
  p.w_deriv[2][i] += b[3] * dw;
  p.w_deriv[3][i] += b[4] * dw;
}

void textbook_verlet_kick(Particles& p, std::size_t i, double dt) {
  p.v[i] += p.force[i] * (0.5 * dt * p.inv_mass[i]);
  p.w[i] += p.torque[i] * (0.5 * dt * p.inv_inertia[i]);
}

/// Runs `step` on [0, 20), [20, 21) and [21, n): the blocks the step uses
/// are of any length, one particle included.
template <class Step>
void in_three_ranges(Particles& p, Step step) {
  step(p, ParticleRange{0, 20});
  step(p, ParticleRange{20, 21});
  step(p, ParticleRange{21, p.size()});
}

TEST(Gear6, RangeLoopsMatchTheTextbookSchemeBitForBit) {
  const double dt = 1.3e-5, inv_dt = 1.0 / dt;
  const Gear6 gear(dt);
  Particles a = random_particles(37), b = a;
  for (std::size_t i = 0; i < a.size(); ++i)
    textbook_gear_predict(a, i, dt, inv_dt);
  in_three_ranges(b, [&](Particles& p, ParticleRange r) { gear.predict(p, r); });
  EXPECT_TRUE(same_bits(a, b));
  for (std::size_t i = 0; i < a.size(); ++i)
    textbook_gear_correct(a, i, dt, inv_dt);
  in_three_ranges(b, [&](Particles& p, ParticleRange r) { gear.correct(p, r); });
  EXPECT_TRUE(same_bits(a, b));
  // And the comparison sees a difference.
  gear.predict(b, ParticleRange{3, 4});
  EXPECT_FALSE(same_bits(a, b));
}

TEST(Gear6, CorrectAndPredictInOnePassIsCorrectThenPredict) {
  const double dt = 1.3e-5, inv_dt = 1.0 / dt;
  const Gear6 gear(dt);
  Particles a = random_particles(37), b = a;
  for (std::size_t i = 0; i < a.size(); ++i) {
    textbook_gear_correct(a, i, dt, inv_dt);
    textbook_gear_predict(a, i, dt, inv_dt);
  }
  in_three_ranges(b, [&](Particles& p, ParticleRange r) { gear.correct_and_predict(p, r); });
  EXPECT_TRUE(same_bits(a, b));
}

TEST(Verlet, RangeLoopsMatchTheTextbookSchemeBitForBit) {
  const double dt = 1.3e-5;
  const Verlet verlet(dt);
  Particles a = random_particles(37), b = a;
  for (std::size_t i = 0; i < a.size(); ++i) {
    textbook_verlet_kick(a, i, dt);
    a.x[i] += a.v[i] * dt;
  }
  in_three_ranges(b, [&](Particles& p, ParticleRange r) { verlet.predict(p, r); });
  EXPECT_TRUE(same_bits(a, b));
  for (std::size_t i = 0; i < a.size(); ++i)
    textbook_verlet_kick(a, i, dt);
  in_three_ranges(b, [&](Particles& p, ParticleRange r) { verlet.correct(p, r); });
  EXPECT_TRUE(same_bits(a, b));
}

}  // namespace
}  // namespace demix
