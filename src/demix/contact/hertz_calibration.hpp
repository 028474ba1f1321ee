// Collisions of the hertz_mindlin law, exactly as implemented: restitution,
// contact duration, peak overlap and peak force, and the damping for a
// requested restitution.
//
// Head-on, the overlap h of a contact of effective mass m*, radius R* and
// modulus E* obeys, while the normal force is positive,
//   m* h'' = -K h^{3/2} - c_n(h) h',   K = (4/3) E* sqrt(R*),
//   c_n = 2 zeta sqrt(m* S_n),  S_n = 2 E* sqrt(R* h) = (3/2) K h^{1/2}.
// In the units L = (m* v0^2 / K)^{2/5} of overlap and T = L / v0 of time (v0
// the normal impact speed) this is, for x = h / L,
//   x'' = -x^{3/2} - 2 sqrt(3/2) zeta x^{1/4} x',   x(0) = 0, x'(0) = 1:
// zeta alone sets the restitution. The law clamps the force at zero: the
// contact ends where x^{3/2} + 2 sqrt(3/2) zeta x^{1/4} x' = 0 (before x
// returns to 0; the damping term dominates as x -> 0) and the spheres leave
// with the velocity of that moment. No closed form exists: the equation is
// integrated numerically (adaptive Dormand-Prince 5(4), relative tolerance
// 1e-12), and inverted by bisection.
//
// The usual closed form (Tsuji et al. 1992, LIGGGHTS, EDEM),
//   zeta = sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2),
// comes from the linear spring and is only approximate for Hertz, more so
// with the clamp: docs/contact-laws.md gives the e it actually yields.
#pragma once

namespace demix::contact {

/// A head-on collision in the units L (overlap), T (time) and K L^{3/2}
/// (force) above.
struct HertzCollision {
  double contact_time = 0;  ///< while the normal force is positive, T
  double restitution = 0;   ///< rebound over impact normal speed
  double max_overlap = 0;   ///< L
  double max_force = 0;     ///< K L^{3/2}
};

/// The collision for damping ratio zeta >= 0. With clamp = false the force
/// may pull (the contact then lasts until the overlap is zero again), to
/// measure closed forms derived for an unclamped law.
HertzCollision hertz_collision(double zeta, bool clamp = true);

/// The zeta that gives restitution e in (0, 1] for the clamped law.
double hertz_damping_for_restitution(double restitution);

/// zeta of the Tsuji / LIGGGHTS closed form for restitution e in (0, 1].
double tsuji_damping(double restitution);

/// The units of a collision at normal impact speed v0 (m/s) for effective
/// modulus E* (Pa), radius R* (m) and mass m* (kg).
struct HertzScales {
  double length = 0;  ///< L, m
  double time = 0;    ///< T, s
  double force = 0;   ///< K L^{3/2}, N
};
HertzScales hertz_scales(double e_star, double r_eff, double m_eff, double impact_speed);

/// The impact speed (m/s) at which the unit of overlap L is `length` (m):
/// the speed of the collision whose largest overlap is length x max_overlap.
double hertz_speed_for_length(double e_star, double r_eff, double m_eff, double length);

/// Rayleigh time (s) of a sphere of radius r (m), density rho (kg/m^3), shear
/// modulus G (Pa) and Poisson's ratio nu: the time a Rayleigh wave takes to
/// cross half of it, t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius, double density, double shear_modulus, double poisson_ratio);

}  // namespace demix::contact
