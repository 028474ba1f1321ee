#include "demix/scenario/law_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "demix/contact/hertz_calibration.hpp"
#include "demix/contact/paper_calibration.hpp"
#include "demix/core/error.hpp"
#include "demix/scenario/step_calibration.hpp"

namespace demix {

namespace {

double sphere_mass(double r, double density) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r * density;
}

/// How much faster the slip of a sphere's contact point responds to a
/// tangential force than its centre: 1/m + r^2/I = 3.5/m (I = 2/5 m r^2).
constexpr double kSlipFactor = 3.5;

/// How the run's integrator samples the forces, for the laws' edge
/// corrections (contact/step_edges.hpp).
contact::StepSampling step_sampling(const Scenario& sc) {
  return sc.simulation.integrator == IntegratorKind::kVerlet ? contact::StepSampling::kKickDrift
                                                             : contact::StepSampling::kPredicted;
}

// ---- paper (Dziugys et al. 2005, Eq. 2) ----

void derive_paper(const Scenario& sc, Derived& d) {
  const auto& m = sc.material;
  const double rho = m.density;
  const contact::PaperParams stiff = contact::paper_stiffness(m.youngs_modulus, m.poisson_ratio);
  d.k_n = stiff.k_n;
  d.k_t = stiff.k_t;
  // Equal pair of radius r: r_eff = r/2, m_eff = m/2; the same frequency as
  // one sphere on a wall (r_eff = r, m_eff = m).
  const auto pair_frequency = [&](double r) {
    return contact::paper_frequency(d.k_n, 0.5 * r, 0.5 * sphere_mass(r, rho));
  };
  const double w_ref = pair_frequency(d.reference_radius);
  d.gamma_n = m.gamma_n ? *m.gamma_n : contact::paper_gamma_for_restitution(w_ref, *m.restitution);
  // Tangential damping: by default 2/7 of the normal one, so that the slip of
  // a contact is damped at the same rate as its overlap. The slip of a sphere
  // accelerates 7/2 times more than its centre (1/m + r^2/I = 3.5/m), so
  // gamma_t = gamma_n would damp the slip 3.5 times faster, and Gear-6 is
  // unstable there at dt = t_c/20 (docs/contact-laws.md, "Damping and the
  // time step").
  d.gamma_t = m.gamma_t ? *m.gamma_t : 2.0 / 7.0 * d.gamma_n;
  d.restitution = contact::paper_collision(w_ref, d.gamma_n).restitution;
  const double w_small_pair = pair_frequency(d.radius_min);
  const double w_small_wall =
      contact::paper_frequency(d.k_n, d.radius_min, sphere_mass(d.radius_min, rho));
  d.contact_time = std::min(contact::paper_collision(w_small_pair, d.gamma_n).contact_time,
                            contact::paper_collision(w_small_wall, d.gamma_n).contact_time);
  d.time_scale = d.contact_time;
  d.time_scale_what = fmt::format("the shortest contact, of two {:.4g} m spheres", d.radius_min);
  d.damping_rate = std::max(d.gamma_n, kSlipFactor * d.gamma_t);

  contact::PaperLaw law;
  law.params.k_n = d.k_n;
  law.params.k_t = d.k_t;
  law.params.gamma_n = d.gamma_n;
  law.params.gamma_t = d.gamma_t;
  law.params.mu = m.friction;
  law.params.sampling = step_sampling(sc);
  d.law = law;
  d.law_values = {{"k_n", d.k_n, "Pa"},
                  {"k_t", d.k_t, "Pa"},
                  {"gamma_n", d.gamma_n, "1/s"},
                  {"gamma_t", d.gamma_t, "1/s"},
                  {"mu", m.friction, ""}};
}

// ---- hertz_mindlin ----

/// Without contact.impact_velocity, the damping rate is taken at this overlap
/// relative to the smallest radius: about the largest a run should see (the
/// runner reports the largest). The rate grows as h^{1/4} only: at a tenth
/// of this overlap it is 1.8 times lower.
constexpr double kHertzReferenceOverlap = 0.05;

void derive_hertz(const Scenario& sc, Derived& d) {
  const auto& m = sc.material;
  const double rho = m.density;
  contact::HertzMindlinLaw law;
  law.pair_params = contact::hertz_moduli(m.youngs_modulus, m.poisson_ratio, false);
  law.wall_params = contact::hertz_moduli(m.youngs_modulus, m.poisson_ratio, true);
  const double zeta = contact::hertz_damping_for_restitution(*m.restitution);
  const double kappa = sc.contact.tangential_damping;
  for (contact::HertzMindlinParams* p : {&law.pair_params, &law.wall_params}) {
    p->damping_n = zeta;
    p->damping_t = kappa;
    p->mu = m.friction;
    p->sampling = step_sampling(sc);
  }
  const contact::HertzCollision unit = contact::hertz_collision(zeta);
  d.restitution = unit.restitution;  // the same for every size, speed and wall
  d.k_n = law.pair_params.e_star;
  d.k_t = law.pair_params.g_star;
  d.gamma_n = zeta;
  d.gamma_t = kappa * zeta;

  // The two fastest contacts: two of the smallest spheres, one on a wall.
  const double r = d.radius_min, mass = sphere_mass(r, rho);
  struct Contact {
    const contact::HertzMindlinParams* p;
    double r_eff, m_eff;
    const char* what;
  };
  const Contact contacts[2] = {{&law.pair_params, 0.5 * r, 0.5 * mass, "two"},
                               {&law.wall_params, r, mass, "a wall and a"}};
  const bool given = sc.contact.impact_velocity.has_value();
  d.contact_time = INFINITY;
  d.damping_rate = 0.0;
  d.impact_velocity = INFINITY;
  for (const Contact& c : contacts) {
    // The reference collision: at the stated speed, or the one whose largest
    // overlap is kHertzReferenceOverlap of the radius.
    const double v =
        given ? *sc.contact.impact_velocity
              : contact::hertz_speed_for_length(c.p->e_star, c.r_eff, c.m_eff,
                                                kHertzReferenceOverlap * r / unit.max_overlap);
    const contact::HertzScales u = contact::hertz_scales(c.p->e_star, c.r_eff, c.m_eff, v);
    const double t_c = unit.contact_time * u.time;
    if (t_c < d.contact_time) {
      d.contact_time = t_c;
      if (given)
        d.time_scale_what =
            fmt::format("the shortest contact, of {} {:.4g} m spheres at {:.4g} m/s", c.what, r, v);
    }
    d.impact_velocity = std::min(d.impact_velocity, v);
    // c_n / m* at the largest overlap; the slip is damped kSlipFactor kappa
    // times faster.
    const double h = unit.max_overlap * u.length;
    const double s_n = 2.0 * c.p->e_star * std::sqrt(c.r_eff * h);
    const double rate = 2.0 * zeta * std::sqrt(s_n / c.m_eff);
    d.damping_rate = std::max(d.damping_rate, std::max(1.0, kSlipFactor * kappa) * rate);
  }
  if (given) {
    d.time_scale = d.contact_time;
  } else {
    const double shear = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
    d.time_scale = contact::rayleigh_time(r, rho, shear, m.poisson_ratio);
    d.time_scale_name = "t_R";
    d.auto_steps = 10;
    d.min_steps = 5;
    d.time_scale_what = fmt::format("the Rayleigh time of a {:.4g} m sphere", r);
  }
  d.law = law;
  d.law_values = {{"E*_pair", law.pair_params.e_star, "Pa"},
                  {"G*_pair", law.pair_params.g_star, "Pa"},
                  {"E*_wall", law.wall_params.e_star, "Pa"},
                  {"G*_wall", law.wall_params.g_star, "Pa"},
                  {"zeta_n", zeta, ""},
                  {"c_t/c_n", kappa, ""},
                  {"mu", m.friction, ""},
                  {"reference_speed", d.impact_velocity, "m/s"}};
  if (!given) d.law_values.push_back({"rayleigh_time", d.time_scale, "s"});
}

// ---- hooke (LAMMPS gran/hooke/history) ----

void derive_hooke(const Scenario& sc, Derived& d) {
  const auto& c = sc.contact;
  const double rho = sc.material.density;
  d.k_n = c.k_n;
  d.k_t = c.k_t;
  d.gamma_n = c.gamma_n;
  d.gamma_t = c.gamma_t;
  const double m_ref = sphere_mass(d.reference_radius, rho);
  d.restitution = contact::hooke_collision(c.k_n, 0.5 * m_ref, c.gamma_n).restitution;
  // The lightest contact, two of the smallest spheres, is the shortest (a
  // wall contact has twice the effective mass).
  const double m_small = sphere_mass(d.radius_min, rho);
  d.contact_time = contact::hooke_collision(c.k_n, 0.5 * m_small, c.gamma_n).contact_time;
  if (!std::isfinite(d.contact_time))
    throw InputError(fmt::format(
        "{}: contact.gamma_n: {:.6g} 1/s overdamps every contact (it must stay below "
        "2 sqrt(k_n / m_eff) = {:.6g} 1/s for two {:.4g} m spheres): the spheres would never "
        "separate",
        sc.file, c.gamma_n, 2.0 * std::sqrt(c.k_n / (0.5 * m_small)), d.radius_min));
  d.time_scale = d.contact_time;
  d.time_scale_what = fmt::format("the shortest contact, of two {:.4g} m spheres", d.radius_min);
  d.damping_rate = std::max(c.gamma_n, kSlipFactor * c.gamma_t);

  contact::HookeLaw law;
  law.params = {c.k_n, c.k_t, c.gamma_n, c.gamma_t, sc.material.friction, step_sampling(sc)};
  d.law = law;
  d.law_values = {{"k_n", c.k_n, "N/m"},
                  {"k_t", c.k_t, "N/m"},
                  {"gamma_n", c.gamma_n, "1/s"},
                  {"gamma_t", c.gamma_t, "1/s"},
                  {"mu", sc.material.friction, ""}};
}

// ---- the normal damping calibrated for the run's integrator and dt ----

/// Above this many steps per reference collision the discretisation's bias
/// of the mean restitution is below 1e-4 (it falls as dt) and the
/// calibration is skipped (it would also take long: 16 collisions per try).
constexpr double kCalibrationMaxSteps = 2000;
constexpr int kCalibrationPhases = 16;

/// The law's normal damping: gamma_n (paper, hooke, 1/s) or zeta_n
/// (hertz_mindlin, the same for pairs and walls), and a setter.
double normal_damping(const contact::ContactLaw& law) {
  if (const auto* h = std::get_if<contact::HertzMindlinLaw>(&law)) return h->pair_params.damping_n;
  if (const auto* p = std::get_if<contact::PaperLaw>(&law)) return p->params.gamma_n;
  return std::get<contact::HookeLaw>(law).params.gamma_n;
}

void set_normal_damping(contact::ContactLaw& law, double value) {
  if (auto* h = std::get_if<contact::HertzMindlinLaw>(&law))
    h->pair_params.damping_n = h->wall_params.damping_n = value;
  else if (auto* p = std::get_if<contact::PaperLaw>(&law))
    p->params.gamma_n = value;
  else
    std::get<contact::HookeLaw>(law).params.gamma_n = value;
}

/// The reference collision (two spheres of the reference radius) and its
/// duration for the continuous law, s. The linear laws' restitution does not
/// depend on the speed (their equations, discrete ones included, are
/// homogeneous in it); hertz_mindlin's collision is the one at
/// contact.impact_velocity, or the one whose largest overlap is
/// kHertzReferenceOverlap of the reference radius.
std::pair<ReferenceCollision, double> reference_collision(const Scenario& sc, const Derived& d) {
  const double r = d.reference_radius, rho = sc.material.density;
  const double m_eff = 0.5 * sphere_mass(r, rho), r_eff = 0.5 * r;
  ReferenceCollision c{r, rho, 1.0};
  const contact::ContactLaw& law = d.law;
  if (const auto* p = std::get_if<contact::PaperLaw>(&law)) {
    const double w = contact::paper_frequency(p->params.k_n, r_eff, m_eff);
    return {c, contact::paper_collision(w, p->params.gamma_n).contact_time};
  }
  if (const auto* h = std::get_if<contact::HookeLaw>(&law))
    return {c, contact::hooke_collision(h->params.k_n, m_eff, h->params.gamma_n).contact_time};
  const contact::HertzMindlinParams& p = std::get<contact::HertzMindlinLaw>(law).pair_params;
  const contact::HertzCollision unit = contact::hertz_collision(p.damping_n);
  c.speed = sc.contact.impact_velocity
                ? *sc.contact.impact_velocity
                : contact::hertz_speed_for_length(p.e_star, r_eff, m_eff,
                                                  kHertzReferenceOverlap * r / unit.max_overlap);
  return {c, unit.contact_time * contact::hertz_scales(p.e_star, r_eff, m_eff, c.speed).time};
}

}  // namespace

void derive_law(const Scenario& sc, Derived& d) {
  const std::string& model = sc.contact.model;
  if (model == contact::PaperLaw::kName)
    derive_paper(sc, d);
  else if (model == contact::HertzMindlinLaw::kName)
    derive_hertz(sc, d);
  else if (model == contact::HookeLaw::kName)
    derive_hooke(sc, d);
  else
    throw InputError(fmt::format("{}: contact.model: unknown model \"{}\"", sc.file, model));
}

void calibrate_law_for_step(const Scenario& sc, Derived& d) {
  const double continuous = normal_damping(d.law);
  if (!(continuous > 0.0)) return;  // undamped: nothing to calibrate
  const auto [collision, contact_time] = reference_collision(sc, d);
  if (!(contact_time / d.dt <= kCalibrationMaxSteps)) return;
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
  const bool hertz = std::holds_alternative<contact::HertzMindlinLaw>(d.law);
  d.law_values.push_back({hertz ? "zeta_n_run" : "gamma_n_run", x1, hertz ? "" : "1/s"});
}

std::string damping_remedy(const Scenario& sc) {
  const std::string& model = sc.contact.model;
  if (model == contact::HertzMindlinLaw::kName)
    return "raise material.restitution or lower contact.tangential_damping";
  if (model == contact::HookeLaw::kName) return "lower contact.gamma_n or contact.gamma_t";
  return "lower material.gamma_t";
}

}  // namespace demix
