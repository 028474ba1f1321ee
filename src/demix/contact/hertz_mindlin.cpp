// The set-up of the Hertz-Mindlin law from its scenario keys.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "demix/contact/hertz_calibration.hpp"
#include "demix/contact/hertz_mindlin.hpp"

namespace demix::contact {

namespace {

/// Without contact.impact_velocity, the damping rate is taken at this overlap
/// relative to the smallest radius: about the largest a run should see (the
/// runner reports the largest). The rate grows as h^{1/4} only: at a tenth
/// of this overlap it is 1.8 times lower.
constexpr double kReferenceOverlap = 0.05;

/// Two spheres of the reference radius r head-on: at contact.impact_velocity,
/// or at the speed whose largest overlap is kReferenceOverlap of r.
ReferenceCollision reference_collision(const HertzMindlinLaw::Settings& s, const LawContext& c,
                                       const HertzMindlinParams& pair, const HertzCollision& unit) {
  const double r = c.reference_radius, r_eff = 0.5 * r;
  const double m_eff = 0.5 * sphere_mass(r, c.density);
  const double v = s.impact_velocity
                       ? *s.impact_velocity
                       : hertz_speed_for_length(pair.e_star, r_eff, m_eff,
                                                kReferenceOverlap * r / unit.max_overlap);
  const double t_c = unit.contact_time * hertz_scales(pair.e_star, r_eff, m_eff, v).time;
  return {r, c.density, v, t_c};
}

}  // namespace

HertzMindlinLaw HertzMindlinLaw::set_up(const Settings& s, const LawContext& c, LawDerived& d) {
  HertzMindlinLaw law;
  law.pair_params = hertz_moduli(s.youngs_modulus, s.poisson_ratio, false);
  law.wall_params = hertz_moduli(s.youngs_modulus, s.poisson_ratio, true);
  const double zeta = hertz_damping_for_restitution(s.restitution);
  const double kappa = s.tangential_damping;
  for (HertzMindlinParams* p : {&law.pair_params, &law.wall_params}) {
    p->damping_n = zeta;
    p->damping_t = kappa;
    p->mu = c.friction;
    p->sampling = c.sampling;
  }
  const HertzCollision unit = hertz_collision(zeta);
  d.restitution = unit.restitution;  // the same for every size, speed and wall

  // The two fastest contacts: two of the smallest spheres, one on a wall.
  const double r = c.radius_min, mass = sphere_mass(r, c.density);
  struct Contact {
    const HertzMindlinParams* p;
    double r_eff, m_eff;
    const char* what;
  };
  const Contact contacts[2] = {{&law.pair_params, 0.5 * r, 0.5 * mass, "two"},
                               {&law.wall_params, r, mass, "a wall and a"}};
  const bool given = s.impact_velocity.has_value();
  d.contact_time = INFINITY;
  d.damping_rate = 0.0;
  double reference_speed = INFINITY;  // m/s
  for (const Contact& k : contacts) {
    // The reference collision: at the stated speed, or the one whose largest
    // overlap is kReferenceOverlap of the radius.
    const double v = given ? *s.impact_velocity
                           : hertz_speed_for_length(k.p->e_star, k.r_eff, k.m_eff,
                                                    kReferenceOverlap * r / unit.max_overlap);
    const HertzScales u = hertz_scales(k.p->e_star, k.r_eff, k.m_eff, v);
    const double t_c = unit.contact_time * u.time;
    if (t_c < d.contact_time) {
      d.contact_time = t_c;
      if (given)
        d.time_scale_what =
            fmt::format("the shortest contact, of {} {:.4g} m spheres at {:.4g} m/s", k.what, r, v);
    }
    reference_speed = std::min(reference_speed, v);
    // c_n / m* at the largest overlap; the slip is damped kSlipFactor kappa
    // times faster.
    const double h = unit.max_overlap * u.length;
    const double s_n = 2.0 * k.p->e_star * std::sqrt(k.r_eff * h);
    const double rate = 2.0 * zeta * std::sqrt(s_n / k.m_eff);
    d.damping_rate = std::max(d.damping_rate, std::max(1.0, kSlipFactor * kappa) * rate);
  }
  if (given) {
    d.time_scale = d.contact_time;
  } else {
    const double shear = s.youngs_modulus / (2.0 * (1.0 + s.poisson_ratio));
    d.time_scale = rayleigh_time(r, c.density, shear, s.poisson_ratio);
    d.time_scale_name = "t_R";
    d.auto_steps = 10;
    d.min_steps = 5;
    d.time_scale_what = fmt::format("the Rayleigh time of a {:.4g} m sphere", r);
  }
  d.reference_collision = reference_collision(s, c, law.pair_params, unit);
  d.damping_remedy = "raise material.restitution or lower contact.tangential_damping";
  d.law_values = {{"E*_pair", law.pair_params.e_star, "Pa"},
                  {"G*_pair", law.pair_params.g_star, "Pa"},
                  {"E*_wall", law.wall_params.e_star, "Pa"},
                  {"G*_wall", law.wall_params.g_star, "Pa"},
                  {"zeta_n", zeta, ""},
                  {"c_t/c_n", kappa, ""},
                  {"mu", c.friction, ""},
                  {"reference_speed", reference_speed, "m/s"}};
  if (!given) d.law_values.push_back({"rayleigh_time", d.time_scale, "s"});
  return law;
}

}  // namespace demix::contact
