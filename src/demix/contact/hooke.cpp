// The set-up of the hooke law (LAMMPS's gran/hooke/history) from its scenario keys.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "demix/contact/hooke.hpp"
#include "demix/core/error.hpp"

namespace demix::contact {

HookeLaw HookeLaw::set_up(const Settings& s, const LawContext& c, LawDerived& d) {
  const double m_ref = sphere_mass(c.reference_radius, c.density);
  const CollisionOutcome reference = hooke_collision(s.k_n, 0.5 * m_ref, s.gamma_n);
  d.restitution = reference.restitution;
  // Its e does not depend on the speed: any will do.
  d.reference_collision = {c.reference_radius, c.density, 1.0, reference.contact_time};
  // The lightest contact, two of the smallest spheres, is the shortest (a
  // wall contact has twice the effective mass).
  const double m_small = sphere_mass(c.radius_min, c.density);
  d.contact_time = hooke_collision(s.k_n, 0.5 * m_small, s.gamma_n).contact_time;
  if (!std::isfinite(d.contact_time))
    throw InputError(fmt::format(
        "{}: contact.gamma_n: {:.6g} 1/s overdamps every contact (it must stay below "
        "2 sqrt(k_n / m_eff) = {:.6g} 1/s for two {:.4g} m spheres): the spheres would never "
        "separate",
        c.file, s.gamma_n, 2.0 * std::sqrt(s.k_n / (0.5 * m_small)), c.radius_min));
  d.time_scale = d.contact_time;
  d.time_scale_what = fmt::format("the shortest contact, of two {:.4g} m spheres", c.radius_min);
  d.damping_rate = std::max(s.gamma_n, kSlipFactor * s.gamma_t);
  d.damping_remedy = "lower contact.gamma_n or contact.gamma_t";
  d.law_values = {{"k_n", s.k_n, "N/m"},
                  {"k_t", s.k_t, "N/m"},
                  {"gamma_n", s.gamma_n, "1/s"},
                  {"gamma_t", s.gamma_t, "1/s"},
                  {"mu", c.friction, ""}};
  HookeLaw law;
  law.params = {s.k_n, s.k_t, s.gamma_n, s.gamma_t, c.friction, c.sampling};
  return law;
}

}  // namespace demix::contact
