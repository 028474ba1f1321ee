// The contact law of the paper (Dziugys et al. 2005, Eq. 2), the model named
// "paper". See docs/contact-laws.md for the derivation and ../MODEL.md.
//
//   F_n = k_n r_ij h n - m_ij gamma_n v_n                       (clamped at >= 0)
//   F_t = -t min( mu |F_n| , | gamma_t m_ij v_t + k_t sqrt(r_ij h) xi | )
//
// with t the unit vector of (gamma_t m_ij v_t + k_t sqrt(r_ij h) xi) and xi
// the tangential spring: the slip integrated over the contact's life, kept in
// the current tangent plane. When the Coulomb limit is reached the spring is
// shortened so that its force alone equals the limit (Cundall & Strack).
#pragma once

#include <algorithm>
#include <cmath>

#include "demix/contact/contact_state.hpp"
#include "demix/contact/coulomb.hpp"

namespace demix::contact {

struct PaperParams {
  double k_n = 0;      ///< Pa: normal force k_n r_ij h, k_n = (4/3) E / (2 (1 - nu))
  double k_t = 0;      ///< Pa: spring force k_t sqrt(r_ij h) xi, k_t = (8/3) G / (2 - nu)
  double gamma_n = 0;  ///< 1/s: normal damping per unit effective mass
  double gamma_t = 0;  ///< 1/s: tangential damping per unit effective mass
  double mu = 0;       ///< Coulomb friction coefficient
};

/// k_n and k_t of the paper from Young's modulus E (Pa) and Poisson's ratio nu.
inline PaperParams paper_stiffness(double youngs_modulus, double poisson_ratio) {
  PaperParams p;
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  p.k_n = 4.0 / 3.0 * youngs_modulus / (2.0 * (1.0 - poisson_ratio));
  p.k_t = 8.0 / 3.0 * shear_modulus / (2.0 - poisson_ratio);
  return p;
}

/// Evaluates the law for one contact in state s (overlap > 0) and advances its
/// tangential spring by one time step. Returns the force on i.
inline ContactForce paper_force(const PaperParams& p, const ContactState& s, Vec3& spring) {
  const double vn = dot(s.v_rel, s.n);
  const Vec3 vt = s.v_rel - vn * s.n;

  // Normal: linear in r_ij h, viscous damping, no tension.
  const double fn = std::max(0.0, p.k_n * s.r_eff * s.overlap - s.m_eff * p.gamma_n * vn);

  // Tangential spring: keep it in the tangent plane, integrate the slip.
  spring = rotate_into_tangent_plane(spring, s.n) + vt * s.dt;
  const double k_spring = p.k_t * std::sqrt(s.r_eff * s.overlap);   // N/m
  const Vec3 trial = s.m_eff * p.gamma_t * vt + k_spring * spring;  // N
  const double limit = p.mu * fn;

  ContactForce out;
  out.normal = fn;
  const Vec3 ft = coulomb_cap(trial, k_spring, limit, spring, out.sliding);
  out.force = fn * s.n + ft;
  return out;
}

}  // namespace demix::contact
