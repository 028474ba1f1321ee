#include "demix/scenario/step_calibration.hpp"

#include <cmath>
#include <string>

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
template <class Law, class Integ>
double one_collision(const Law& law, const Integ& integ, const ReferenceCollision& c,
                     double phase) {
  const double dt = integ.dt();
  Particles p;
  const double gap = c.speed * dt * (5.0 + phase), v = 0.5 * c.speed;
  p.add(0, c.radius, c.density, {-c.radius - 0.5 * gap, 0.0, 0.0}, {v, 0.0, 0.0});
  p.add(1, c.radius, c.density, {c.radius + 0.5 * gap, 0.0, 0.0}, {-v, 0.0, 0.0});
  const ParticleRange both{0, 2};
  integ.prepare(p);
  integ.start(p, both);  // free flight, no force
  Vec3 spring;
  bool touching = false, touched = false;
  int free_steps = 0;
  for (int k = 0; k < 100000 && free_steps < 10; ++k) {
    integ.predict(p, both);
    const Vec3 f = pair_force(law, p, dt, spring, touching);
    p.force[0] = f, p.force[1] = -f;
    integ.correct(p, both);
    if (touching)
      touched = true, free_steps = 0;
    else if (touched)
      ++free_steps;
  }
  return free_steps < 10 ? NAN : (p.v[1].x - p.v[0].x) / c.speed;
}

/// Above this many steps per reference collision the discretisation's bias
/// of the mean restitution is below 1e-4 (it falls as dt) and the
/// calibration is skipped (it would also take long: 16 collisions per try).
constexpr double kCalibrationMaxSteps = 2000;
constexpr int kCalibrationPhases = 16;

double normal_damping(const contact::ContactLaw& law) {
  return std::visit([](const auto& l) { return l.normal_damping(); }, law);
}
void set_normal_damping(contact::ContactLaw& law, double value) {
  std::visit([&](auto& l) { l.set_normal_damping(value); }, law);
}

/// The value run, as the law's values name it: its damping's name + "_run",
/// in the unit of its damping.
contact::LawValue run_value(const Derived& d, double value) {
  const std::string name = std::visit(
      [](const auto& l) { return std::string(std::decay_t<decltype(l)>::kDampingName); }, d.law);
  std::string unit;
  for (const contact::LawValue& v : d.law_values)
    if (v.name == name) unit = v.unit;
  return {name + "_run", value, unit};
}

}  // namespace

double simulated_restitution(const contact::ContactLaw& law, IntegratorKind integrator, double dt,
                             const ReferenceCollision& c, int phases) {
  const Integrator integ = make_integrator(integrator, dt);
  return std::visit(
      [&](const auto& l, const auto& in) {
        double sum = 0.0;
        for (int k = 0; k < phases; ++k)
          sum += one_collision(l, in, c, (k + 0.5) / phases);
        return sum / phases;
      },
      law, integ);
}

void calibrate_for_step(const Scenario& sc, Derived& d) {
  const double continuous = normal_damping(d.law);
  if (!(continuous > 0.0)) return;  // undamped: nothing to calibrate
  const ReferenceCollision& collision = d.reference_collision;
  if (!(collision.contact_time / d.dt <= kCalibrationMaxSteps)) return;
  const IntegratorKind integ = sc.simulation.integrator;
  contact::ContactLaw law = d.law;
  const auto error = [&](double damping) {  // simulated minus the continuous law's e
    set_normal_damping(law, damping);
    return simulated_restitution(law, integ, d.dt, collision, kCalibrationPhases) - d.restitution;
  };
  // e falls with the damping. Secant steps from the continuous value; the
  // discrete error is a few percent of the damping at most.
  double x0 = continuous, e0 = error(x0);
  if (!std::isfinite(e0)) return;
  double x1 = continuous * (1.0 + (e0 > 0.0 ? 0.01 : -0.01)), e1 = error(x1);
  for (int it = 0; it < 30 && std::abs(e1) > 1e-10 && e1 != e0 && std::isfinite(e1); ++it) {
    const double x2 = x1 - e1 * (x1 - x0) / (e1 - e0);
    x0 = x1, e0 = e1;
    x1 = x2, e1 = error(x1);
  }
  if (!(std::isfinite(e1) && std::abs(e1) < 1e-6 && x1 > 0.0)) return;  // keep the continuous one
  set_normal_damping(d.law, x1);
  d.law_values.push_back(run_value(d, x1));
}

}  // namespace demix
