#include "demix/scenario/step_calibration.hpp"

#include <cmath>

namespace demix {

namespace {

/// The contact force on particle 0 from particle 1 (zero if apart), formed as
/// the pair kernel forms it: normal towards 0, overlap, effective radius and
/// mass, velocity of 0's contact point relative to 1's (no spin here).
template <class Law>
Vec3 pair_force(const Law& law, const Particles& p, double dt, Vec3& spring, bool& touching) {
  const double rs = p.radius[0] + p.radius[1];
  const Vec3 d = p.x[0] - p.x[1];
  const double d2 = norm2(d);
  touching = d2 < rs * rs;
  if (!touching) {
    spring = Vec3{};
    return Vec3{};
  }
  const double dist = std::sqrt(d2);
  contact::ContactState s;
  s.n = d * (1.0 / dist);
  s.overlap = rs - dist;
  s.r_eff = p.radius[0] * p.radius[1] / rs;
  s.m_eff = p.mass[0] * p.mass[1] / (p.mass[0] + p.mass[1]);
  s.v_rel = p.v[0] - p.v[1];
  s.dt = dt;
  return law.pair(s, spring).force;
}

/// One collision, the first touch after (5 + phase) steps; returns e.
template <class Law>
double one_collision(const Law& law, IntegratorKind integrator, double dt,
                     const ReferenceCollision& c, double phase) {
  Particles p;
  const double gap = c.speed * dt * (5.0 + phase), v = 0.5 * c.speed;
  p.add(0, c.radius, c.density, {-c.radius - 0.5 * gap, 0.0, 0.0}, {v, 0.0, 0.0});
  p.add(1, c.radius, c.density, {c.radius + 0.5 * gap, 0.0, 0.0}, {-v, 0.0, 0.0});
  const bool gear = integrator == IntegratorKind::kGear6;
  p.set_gear_storage(gear);  // starts from zero derivatives: free flight, no force
  const double inv_dt = 1.0 / dt;
  Vec3 spring;
  bool touching = false, touched = false;
  int free_steps = 0;
  for (int k = 0; k < 100000 && free_steps < 10; ++k) {
    for (std::size_t i = 0; i < 2; ++i)
      gear ? gear6::predict(p, i, dt, inv_dt) : verlet::first_half(p, i, dt);
    const Vec3 f = pair_force(law, p, dt, spring, touching);
    p.force[0] = f, p.force[1] = -f;
    for (std::size_t i = 0; i < 2; ++i)
      gear ? gear6::correct(p, i, dt, inv_dt) : verlet::second_half(p, i, dt);
    if (touching)
      touched = true, free_steps = 0;
    else if (touched)
      ++free_steps;
  }
  return free_steps < 10 ? NAN : (p.v[1].x - p.v[0].x) / c.speed;
}

}  // namespace

double simulated_restitution(const contact::ContactLaw& law, IntegratorKind integrator, double dt,
                             const ReferenceCollision& c, int phases) {
  return std::visit(
      [&](const auto& l) {
        double sum = 0.0;
        for (int k = 0; k < phases; ++k)
          sum += one_collision(l, integrator, dt, c, (k + 0.5) / phases);
        return sum / phases;
      },
      law);
}

}  // namespace demix
