// What a contact law is given about one contact, and what it returns.
//
// The engine reduces a particle-particle or particle-wall contact to this
// state; a law is then a pure function of (its parameters, this state, the
// contact's tangential spring). No particle arrays, no globals: every law is
// unit-testable against closed forms without running a simulation.
#pragma once

#include "demix/core/vec3.hpp"

namespace demix::contact {

struct ContactState {
  Vec3 n;              ///< unit normal, pointing towards particle i (away from j or the wall)
  double overlap = 0;  ///< h = r_i + r_j - |x_i - x_j| > 0 (wall: r_i - distance), m
  double r_eff = 0;    ///< r_i r_j / (r_i + r_j); against a wall r_i, m
  double m_eff = 0;    ///< m_i m_j / (m_i + m_j); against a wall m_i, kg
  Vec3 v_rel;          ///< velocity of i's contact point relative to j's (or the wall's), m/s
  double dt = 0;       ///< time step, s: the spring integrates v_t over it
};

struct ContactForce {
  Vec3 force;            ///< force on i, N (on j it is -force)
  double normal = 0;     ///< normal force along n, N (>= 0 except for hooke, which may pull)
  bool sliding = false;  ///< the Coulomb limit was reached
};

/// Rotates a tangential spring into the tangent plane of normal n, keeping its
/// length (the contact frame turns with the pair; the spring must stay
/// tangential). Standard treatment, e.g. LAMMPS gran/hooke/history.
inline Vec3 rotate_into_tangent_plane(const Vec3& spring, const Vec3& n) {
  const double len2 = norm2(spring);
  if (len2 == 0.0) return spring;
  Vec3 s = spring - dot(spring, n) * n;
  const double new2 = norm2(s);
  if (new2 == 0.0) return Vec3{};
  return s * std::sqrt(len2 / new2);
}

}  // namespace demix::contact
