// The set-up of the paper law (Dziugys et al. 2005, Eq. 2) from its scenario keys.
#include <fmt/format.h>

#include <algorithm>

#include "demix/contact/paper_calibration.hpp"
#include "demix/contact/paper_law.hpp"

namespace demix::contact {

PaperLaw PaperLaw::set_up(const Settings& s, const LawContext& c, LawDerived& d) {
  PaperLaw law;
  PaperParams& p = law.params;
  p = paper_stiffness(s.youngs_modulus, s.poisson_ratio);
  p.mu = c.friction;
  p.sampling = c.sampling;
  // Equal pair of radius r: r_eff = r/2, m_eff = m/2; the same frequency as
  // one sphere on a wall (r_eff = r, m_eff = m).
  const auto pair_frequency = [&](double r) {
    return paper_frequency(p.k_n, 0.5 * r, 0.5 * sphere_mass(r, c.density));
  };
  const double w_ref = pair_frequency(c.reference_radius);
  p.gamma_n = s.gamma_n ? *s.gamma_n : paper_gamma_for_restitution(w_ref, *s.restitution);
  // Tangential damping: by default 2/7 of the normal one, so that the slip of
  // a contact is damped at the same rate as its overlap. The slip of a sphere
  // accelerates 7/2 times more than its centre (1/m + r^2/I = 3.5/m), so
  // gamma_t = gamma_n would damp the slip 3.5 times faster, and Gear-6 is
  // unstable there at dt = t_c/20 (docs/contact-laws.md, "Damping and the
  // time step").
  p.gamma_t = s.gamma_t ? *s.gamma_t : 2.0 / 7.0 * p.gamma_n;
  const CollisionOutcome reference = paper_collision(w_ref, p.gamma_n);
  d.restitution = reference.restitution;
  // Its e does not depend on the speed: any will do.
  d.reference_collision = {c.reference_radius, c.density, 1.0, reference.contact_time};
  const double w_small_pair = pair_frequency(c.radius_min);
  const double w_small_wall =
      paper_frequency(p.k_n, c.radius_min, sphere_mass(c.radius_min, c.density));
  d.contact_time = std::min(paper_collision(w_small_pair, p.gamma_n).contact_time,
                            paper_collision(w_small_wall, p.gamma_n).contact_time);
  d.time_scale = d.contact_time;
  d.time_scale_what = fmt::format("the shortest contact, of two {:.4g} m spheres", c.radius_min);
  d.damping_rate = std::max(p.gamma_n, kSlipFactor * p.gamma_t);
  d.damping_remedy = "lower material.gamma_t";
  d.law_values = {{"k_n", p.k_n, "Pa"},
                  {"k_t", p.k_t, "Pa"},
                  {"gamma_n", p.gamma_n, "1/s"},
                  {"gamma_t", p.gamma_t, "1/s"},
                  {"mu", p.mu, ""}};
  return law;
}

}  // namespace demix::contact
