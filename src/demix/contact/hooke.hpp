// The linear spring-dashpot law of LAMMPS's pair style gran/hooke/history
// (and fix wall/gran hooke/history), the model named "hooke": the same
// arithmetic, so that a run can be compared one to one with LAMMPS and
// LIGGGHTS (hooke/stiffness, absolute_damping off). Its force (hooke_force),
// its scenario keys and its set-up (HookeLaw, registered in laws.hpp). See
// docs/contact-laws.md.
//
//   F_n = k_n h - m* gamma_n v_n           (not clamped: LAMMPS lets it pull)
//   F_t = -(k_t xi + m* gamma_t v_t)       capped at mu |F_n|
//
// The spring xi integrates the slip v_t dt and is projected onto the current
// tangent plane (without restoring its length, as LAMMPS does). While sliding
// it is reset so that spring and damping together give the capped force:
//   xi <- (mu |F_n| / |F_t|) (xi + m* gamma_t v_t / k_t) - m* gamma_t v_t / k_t.
//
// With params.sampling set, the steps in which a contact starts or
// ends get the samples of step_edges.hpp (docs/contact-laws.md): then the
// normal force differs from LAMMPS's in those steps (LAMMPS samples the
// edges as they fall).
//
// One difference remains, in the engine, not here: demix takes lever arms
// and contact-point velocities at r - h/2 (the middle of the overlap), LAMMPS
// at the full radius r; torques differ by a relative h/(2r).
#pragma once

#include <cmath>
#include <numbers>

#include "demix/contact/contact_state.hpp"
#include "demix/contact/law_setup.hpp"
#include "demix/contact/paper_calibration.hpp"
#include "demix/contact/step_edges.hpp"
#include "demix/core/schema.hpp"

namespace demix::contact {

struct HookeParams {
  double k_n = 0;      ///< N/m, normal spring
  double k_t = 0;      ///< N/m, tangential spring (LAMMPS's NULL: 2/7 k_n)
  double gamma_n = 0;  ///< 1/s, normal damping per unit effective mass
  double gamma_t = 0;  ///< 1/s, tangential damping (LAMMPS's NULL: gamma_n / 2)
  double mu = 0;       ///< Coulomb friction coefficient
  StepSampling sampling = StepSampling::kUncorrected;  ///< for the edge corrections
};

/// The signed normal force (N) for normal velocity vn = v_rel . n. With edge
/// corrections: at first touch (h < -vn dt) the spring's kink and the
/// damping's jump get their first samples; at release, where the overlap
/// closes (the force, pulling, then jumps to zero), the last samples: the
/// spring's kink in the last one, the damping's jump over the last two
/// (step_edges.hpp).
inline double hooke_normal_force(const HookeParams& p, const ContactState& s, double vn) {
  const double elastic = p.k_n * s.overlap, damping = -s.m_eff * p.gamma_n * vn;
  const double f = elastic + damping;
  // Every candidate computed, one selected: no branch (a vectorised loop).
  const double approach = -vn * s.dt;  // m, the approach over one step
  const double x_on = std::min(1.0, s.overlap / std::max(approach, s.overlap));
  const double onset = edge_kink(elastic, x_on) + edge_jump(damping, x_on);
  const double x_off = release_steps(s.overlap, vn, f, 1.0 / s.m_eff, s.dt,
                                     p.sampling == StepSampling::kKickDrift);  // may be inf
  const double release = (x_off < 1.0 ? edge_kink(elastic, std::min(x_off, 1.0)) : elastic) +
                         edge_jump_release(damping, x_off);
  const double edge = s.overlap < approach ? onset : (vn > 0.0 ? release : f);
  return p.sampling != StepSampling::kUncorrected ? edge : f;
}

/// Evaluates the law for one contact in state s (overlap > 0) and advances its
/// tangential spring by one time step. Returns the force on i; out.normal is
/// the signed normal force (negative when the damping pulls, near the end of
/// a damped contact).
/// Always inlined: the force pass vectorises its loop over the contacts only
/// with the law inlined in it (forces.cpp).
[[gnu::always_inline]] inline ContactForce hooke_force(const HookeParams& p, const ContactState& s,
                                                       Vec3& spring) {
  const double vn = dot(s.v_rel, s.n);
  const Vec3 vt = s.v_rel - vn * s.n;

  const double fn = hooke_normal_force(p, s, vn);

  // Shear history: add the slip, then project onto the tangent plane.
  spring += vt * s.dt;
  const double spring_len = norm(spring);
  spring -= dot(spring, s.n) * s.n;

  const Vec3 damp = s.m_eff * p.gamma_t * vt;  // N
  Vec3 ft = -(p.k_t * spring + damp);
  const double fs = norm(ft);
  const double limit = p.mu * std::abs(fn);

  ContactForce out;
  out.normal = fn;
  if (fs > limit) {
    out.sliding = true;
    if (spring_len != 0.0 && p.k_t > 0.0) {
      const Vec3 d = damp * (1.0 / p.k_t);  // m
      spring = (limit / fs) * (spring + d) - d;
      ft *= limit / fs;
    } else if (spring_len != 0.0) {  // k_t = 0: no spring to reset
      ft *= limit / fs;
    } else {
      ft = Vec3{};
    }
  }
  out.force = fn * s.n + ft;
  return out;
}

/// Head-on collision of the hooke law for effective mass m* (kg): the force
/// may pull, so the contact lasts until the overlap is zero again,
///   t_c = pi / w,  e = exp(-gamma_n t_c / 2),  w = sqrt(k_n / m* - gamma_n^2 / 4),
/// LAMMPS's closed form (../shared/peers/contact.txt). An overdamped contact
/// never ends: contact_time is infinite and restitution 0.
inline CollisionOutcome hooke_collision(double k_n, double m_eff, double gamma_n) {
  const double beta = 0.5 * gamma_n;
  const double w2 = k_n / m_eff - beta * beta;
  if (!(w2 > 0.0)) return {INFINITY, 0.0};
  const double t_c = std::numbers::pi / std::sqrt(w2);
  return {t_c, std::exp(-beta * t_c)};
}

/// LAMMPS's gran/hooke/history; the same coefficients for walls, as
/// fix wall/gran takes them in the peers' input (../shared/peers/lammps).
struct HookeLaw {
  static constexpr const char* kName = "hooke";
  static constexpr const char* kDoc = "LAMMPS's gran/hooke/history (linear spring-dashpot)";

  /// The scenario's keys of this law: pair_style gran/hooke/history
  /// k_n k_t gamma_n gamma_t mu 1 (mu is material.friction).
  struct Settings {
    double k_n = 0;      ///< N/m, required
    double k_t = 0;      ///< N/m; default 2/7 k_n (LAMMPS's NULL)
    double gamma_n = 0;  ///< 1/s, required
    double gamma_t = 0;  ///< 1/s; default gamma_n / 2 (LAMMPS's NULL)

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.section("contact", [&](auto& c) {
        c.key(s.k_n, {.name = "k_n",
                      .unit = "N/m",
                      .bounds = kPositive,
                      .required = true,
                      .default_text = "required",
                      .doc = "normal spring (LAMMPS's kn)"});
        c.set(s.k_t, 2.0 / 7.0 * s.k_n);
        c.key(s.k_t, {.name = "k_t",
                      .unit = "N/m",
                      .bounds = kNonNegative,
                      .default_text = "2/7 k_n",
                      .origin = kFromLammps,
                      .doc = "tangential spring (LAMMPS's kt; the default is its `NULL`)"});
        c.key(s.gamma_n, {.name = "gamma_n",
                          .unit = "1/s",
                          .bounds = kNonNegative,
                          .required = true,
                          .default_text = "required",
                          .doc = "normal damping per unit effective mass (LAMMPS's gamman)"});
        c.set(s.gamma_t, 0.5 * s.gamma_n);
        c.key(s.gamma_t, {.name = "gamma_t",
                          .unit = "1/s",
                          .bounds = kNonNegative,
                          .default_text = "γ_n/2",
                          .origin = kFromLammps,
                          .doc = "tangential damping (LAMMPS's gammat; the default is its `NULL`, "
                                 "0 is its `dampflag 0`)"});
      });
    }
  };

  HookeParams params;

  ContactForce pair(const ContactState& s, Vec3& spring) const {
    return hooke_force(params, s, spring);
  }
  ContactForce wall(const ContactState& s, Vec3& spring) const {
    return hooke_force(params, s, spring);
  }

  /// The normal damping the scenario calibrates for the run's integrator and
  /// dt (scenario/step_calibration.hpp), named as in the law's values.
  static constexpr const char* kDampingName = "gamma_n";
  double normal_damping() const { return params.gamma_n; }
  void set_normal_damping(double gamma_n) { params.gamma_n = gamma_n; }

  /// The law for these settings: the restitution of the reference pair, the
  /// contact time of the lightest (refused if it is overdamped); the edge
  /// corrections of c.sampling.
  static HookeLaw set_up(const Settings& s, const LawContext& c, LawDerived& d);
};

}  // namespace demix::contact
