// Restitution and contact duration of the paper law, exactly as implemented.
//
// For a head-on contact the overlap obeys, while the normal force is positive,
//   h'' + gamma_n h' + w0^2 h = 0,   w0^2 = k_n r_ij / m_ij,
// (the damping is per unit effective mass, the stiffness k_n r_ij). The law
// clamps the normal force at zero: the contact ends not when h returns to 0
// but earlier, when w0^2 h + gamma_n h' = 0, and the particles leave with the
// velocity of that moment. Ignoring the clamp (e = exp(-gamma pi / (2 w)))
// overestimates e: asking 0.5 that way gives about 0.55. These functions solve
// the clamped motion in closed form (under-, critically and over-damped).
#pragma once

namespace demix::contact {

/// Contact duration t_c (s) and restitution e of a head-on collision.
struct CollisionOutcome {
  double contact_time = 0;
  double restitution = 0;
};

/// Outcome for undamped angular frequency w0 (rad/s) and damping gamma_n (1/s).
CollisionOutcome paper_collision(double w0, double gamma_n);

/// The gamma_n (1/s) that gives restitution e in (0, 1] for frequency w0.
double paper_gamma_for_restitution(double w0, double restitution);

/// w0 = sqrt(k_n r_eff / m_eff) of the paper law, rad/s.
double paper_frequency(double k_n, double r_eff, double m_eff);

}  // namespace demix::contact
