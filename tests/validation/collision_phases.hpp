// The restitution of one collision at every contact phase: a head-on pair or
// a sphere on a wall, set up through the library exactly as `demix run` does
// (read_scenario_string, derive, make_walls, make_config, Simulation), run
// N times with the first touch at (k + 0.5)/N of a step (k = 0 .. N-1).
// demix_trace --restitution-table prints the table of docs/validation.md from
// it, and tests/scenario/restitution_phases_test.cpp asserts the target.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "demix/contact/hertz_calibration.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix::validation {

/// One collision: two spheres of radius 10 mm (rho = 700 kg/m^3, E = 1e7 Pa,
/// nu = 0.3: the paper's material) closing head-on at 1 m/s, or one sphere
/// onto a wall at 1 m/s; frictionless, no gravity.
struct PhaseCase {
  std::string law;           ///< "paper", "hooke" or "hertz_mindlin"
  std::string integrator;    ///< "gear6" or "verlet"
  double restitution = 0.5;  ///< requested e (hooke: gamma_n that gives e for the pair)
  bool wall = false;         ///< sphere on a wall, else a head-on pair
  /// dt = t_c/20 of this collision (forced), and t_c/20.25, t_c/20.5, t_c/20.75
  /// (so that the release, too, falls anywhere in a step: at exactly t_c/20 a
  /// collision of the continuous law lasts 20 steps, and its release has the
  /// phase of its onset); else dt = "auto"
  bool dt_tc20 = false;
};

struct PhaseRun {
  double dt = 0;            ///< s (the largest, with dt_tc20)
  double contact_time = 0;  ///< t_c of this collision (the continuous law), s
  double expected = 0;      ///< e of the continuous law for this collision
  std::vector<double> e;    ///< rebound e, one per phase
  double worst() const {
    double w = 0;
    for (double x : e)
      w = std::max(w, std::abs(x - expected));
    return w;
  }
  double mean_error() const {
    double s = 0;
    for (double x : e)
      s += x - expected;
    return s / double(e.size());
  }
};

inline constexpr double kRadius = 0.01, kDensity = 700.0, kSpeed = 1.0;
/// The peers' LAMMPS parameters: e = 0.5 for a pair of 10 mm spheres
/// (../shared/peers/contact.txt).
inline constexpr double kHookeKn = 5000.0, kHookeGammaHalf = 795.776;

inline std::string phase_scenario(const PhaseCase& c) {
  std::string s = fmt::format(
      "[simulation]\nduration = 1.0\ngravity = [0.0, 0.0, 0.0]\nintegrator = \"{}\"\n"
      "[domain]\nsize = [0.2, 0.2, 0.2]\nwalls = {}\n"
      "[particles]\nradius = {}\n[output]\nsample_interval = 1e-3\n[contact]\nmodel = \"{}\"\n",
      c.integrator, c.wall ? "[\"y-\"]" : "[]", kRadius, c.law);
  if (c.law == "hooke")
    return s + fmt::format("k_n = {}\ngamma_n = {}\n[material]\ndensity = {}\nfriction = 0.0\n",
                           kHookeKn, c.restitution == 1.0 ? 0.0 : kHookeGammaHalf, kDensity);
  if (c.law == "hertz_mindlin") s += fmt::format("impact_velocity = {}\n", kSpeed);
  return s + fmt::format(
                 "[material]\ndensity = {}\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\n"
                 "friction = 0.0\nrestitution = {}\n",
                 kDensity, c.restitution);
}

inline double sphere_mass(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r * kDensity;
}

/// The law's value of this name as set up (the continuous law's).
inline double law_value(const Derived& d, const char* name) {
  return d.law_value(name).value_or(NAN);
}

/// t_c and e of the continuous law for this collision.
inline void continuous_collision(const PhaseCase& c, const Derived& d, PhaseRun& run) {
  const double k_n = law_value(d, "k_n"), gamma_n = law_value(d, "gamma_n");
  const double m_eff = c.wall ? sphere_mass(kRadius) : 0.5 * sphere_mass(kRadius);
  const double r_eff = c.wall ? kRadius : 0.5 * kRadius;
  if (c.law == "paper") {
    const contact::CollisionOutcome o =
        contact::paper_collision(contact::paper_frequency(k_n, r_eff, m_eff), gamma_n);
    run.contact_time = o.contact_time, run.expected = o.restitution;
  } else if (c.law == "hooke") {
    const contact::CollisionOutcome o = contact::hooke_collision(k_n, m_eff, gamma_n);
    run.contact_time = o.contact_time, run.expected = o.restitution;
  } else {
    const auto& law = std::get<contact::HertzMindlinLaw>(d.law);
    const contact::HertzMindlinParams& p = c.wall ? law.wall_params : law.pair_params;
    const contact::HertzCollision unit = contact::hertz_collision(law_value(d, "zeta_n"));
    run.contact_time =
        unit.contact_time * contact::hertz_scales(p.e_star, r_eff, m_eff, kSpeed).time;
    run.expected = unit.restitution;
  }
}

/// Particles whose first touch comes after (5 + phase) steps of dt.
inline Particles phase_particles(const PhaseCase& c, double dt, double phase) {
  Particles p;
  const double gap = kSpeed * dt * (5.0 + phase);
  if (c.wall) {
    p.add(1, kRadius, kDensity, {0.1, kRadius + gap, 0.1}, {0.0, -kSpeed, 0.0});
  } else {
    const double v = 0.5 * kSpeed;
    p.add(1, kRadius, kDensity, {0.1 - kRadius - 0.5 * gap, 0.1, 0.1}, {v, 0.0, 0.0});
    p.add(2, kRadius, kDensity, {0.1 + kRadius + 0.5 * gap, 0.1, 0.1}, {-v, 0.0, 0.0});
  }
  return p;
}

/// Rebound e of one collision: the velocities once the contact has been
/// over for 10 steps (Gear-6's corrector still moves the velocity for a few
/// steps after the last contact force).
inline double rebound(const PhaseCase& c, const Scenario& sc, const Derived& d, double phase) {
  Simulation sim(phase_particles(c, d.dt, phase), make_walls(sc), make_config(sc, d));
  bool touched = false;
  int free_steps = 0;
  for (int k = 0; k < 100000 && free_steps < 10; ++k) {
    sim.step();
    if (sim.last_forces().contacts() > 0)
      touched = true, free_steps = 0;
    else if (touched)
      ++free_steps;
  }
  const Particles& q = sim.particles();
  if (!touched || free_steps < 10) return NAN;
  if (c.wall) return q.v[0].y / kSpeed;
  const double v1 = q.id[0] == 1 ? q.v[0].x : q.v[1].x, v2 = q.id[0] == 1 ? q.v[1].x : q.v[0].x;
  return (v2 - v1) / kSpeed;
}

inline PhaseRun restitution_phases(const PhaseCase& c, int phases) {
  std::vector<std::string> sets;
  Scenario sc = read_scenario_string(phase_scenario(c), "phases.toml", ".");
  Derived d = derive(sc, phase_particles(c, 1e-6, 0.0));
  PhaseRun run;
  continuous_collision(c, d, run);
  run.dt = d.dt;
  if (!c.dt_tc20) {
    for (int k = 0; k < phases; ++k)
      run.e.push_back(rebound(c, sc, d, (k + 0.5) / phases));
    return run;
  }
  run.dt = run.contact_time / 20.0;
  for (double steps : {20.0, 20.25, 20.5, 20.75}) {
    sets = {fmt::format("simulation.dt={:.17g}", run.contact_time / steps),
            "simulation.force_dt=true"};
    sc = read_scenario_string(phase_scenario(c), "phases.toml", ".", sets);
    d = derive(sc, phase_particles(c, 1e-6, 0.0));
    for (int k = 0; k < phases; ++k)
      run.e.push_back(rebound(c, sc, d, (k + 0.5) / phases));
  }
  return run;
}

/// Every case of the table: 3 laws x 2 integrators x pair / wall x e = 0.5, 1.
inline std::vector<PhaseCase> phase_cases(bool dt_tc20) {
  std::vector<PhaseCase> out;
  for (const char* law : {"paper", "hooke", "hertz_mindlin"})
    for (const char* integ : {"gear6", "verlet"})
      for (double e : {0.5, 1.0})
        for (bool wall : {false, true})
          out.push_back({law, integ, e, wall, dt_tc20});
  return out;
}

}  // namespace demix::validation
