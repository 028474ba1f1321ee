// The contact law of the paper (Dziugys et al. 2005, Eq. 2), the model named
// "paper": its force (paper_force), its scenario keys and its set-up
// (PaperLaw, registered in laws.hpp). See docs/contact-laws.md for the
// derivation and ../MODEL.md.
//
//   F_n = k_n r_ij h n - m_ij gamma_n v_n                       (clamped at >= 0)
//   F_t = -t min( mu |F_n| , | gamma_t m_ij v_t + k_t sqrt(r_ij h) xi | )
//
// with t the unit vector of (gamma_t m_ij v_t + k_t sqrt(r_ij h) xi) and xi
// the tangential spring: the slip integrated over the contact's life, kept in
// the current tangent plane. When the Coulomb limit is reached the spring is
// shortened so that its force alone equals the limit (Cundall & Strack).
// With params.sampling set, the steps in which a contact starts or
// ends get the sample of step_edges.hpp (docs/contact-laws.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include "demix/contact/contact_state.hpp"
#include "demix/contact/coulomb.hpp"
#include "demix/contact/law_setup.hpp"
#include "demix/contact/step_edges.hpp"
#include "demix/core/schema.hpp"

namespace demix::contact {

struct PaperParams {
  double k_n = 0;      ///< Pa: normal force k_n r_ij h, k_n = (4/3) E / (2 (1 - nu))
  double k_t = 0;      ///< Pa: spring force k_t sqrt(r_ij h) xi, k_t = (8/3) G / (2 - nu)
  double gamma_n = 0;  ///< 1/s: normal damping per unit effective mass
  double gamma_t = 0;  ///< 1/s: tangential damping per unit effective mass
  double mu = 0;       ///< Coulomb friction coefficient
  StepSampling sampling = StepSampling::kUncorrected;  ///< for the edge corrections
};

/// k_n and k_t of the paper from Young's modulus E (Pa) and Poisson's ratio nu.
inline PaperParams paper_stiffness(double youngs_modulus, double poisson_ratio) {
  PaperParams p;
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  p.k_n = 4.0 / 3.0 * youngs_modulus / (2.0 * (1.0 - poisson_ratio));
  p.k_t = 8.0 / 3.0 * shear_modulus / (2.0 - poisson_ratio);
  return p;
}

/// The normal force (N, >= 0) for normal velocity vn = v_rel . n: linear in
/// r_ij h, viscous damping, no tension. With edge corrections: at first touch
/// (within the last step: h < -vn dt) the spring's kink and the damping's
/// jump get their first samples (step_edges.hpp); at release, the force's
/// kink where the clamp sets in, if it falls within the next step, gets its
/// last sample. The unclamped force f = k_n r_ij h - m_ij gamma_n vn falls at
/// the rate R = -f' = k_n r_ij v + gamma_n f (f' = k_n r_ij h' + m_ij gamma_n
/// h'', h' = -v, m_ij h'' = -f), v the separation speed: with kick-drift the
/// one after this step's kick, vn + dt f / m_ij, constant until the next
/// force, and the clamp is t = f / R ahead. Gear-6's predicted state moves
/// smoothly: t is the root of f - R t + f'' t^2 / 2, with f'' = gamma_n R -
/// k_n r_ij f / m_ij (from m_ij h''' = -f').
inline double paper_normal_force(const PaperParams& p, const ContactState& s, double vn) {
  const double elastic = p.k_n * s.r_eff * s.overlap, damping = -s.m_eff * p.gamma_n * vn;
  const double f = elastic + damping;
  // Every candidate is computed and one selected (three divisions):
  // no branch, so that the force pass's loop stays vectorised.
  const double approach = -vn * s.dt;  // m, the approach over one step
  const double x_on = std::min(1.0, s.overlap / std::max(approach, s.overlap));
  const double onset = edge_kink(elastic, x_on) + edge_jump(damping, x_on);
  const bool kd = p.sampling == StepSampling::kKickDrift;
  const double inv_m = 1.0 / s.m_eff;
  const double v = kd ? vn + s.dt * f * inv_m : vn;
  const double rate = p.k_n * s.r_eff * v + p.gamma_n * f;  // N/s
  // Steps to the clamp: q = f / (rate dt); with Gear-6 refined by the
  // curvature, the root of f - rate t + curv t^2 = 0 to second order,
  // t = f/rate + curv f^2/rate^3 (taken only within two steps of the clamp,
  // q < 2, where the series holds).
  const double curv = kd ? 0.0 : 0.5 * (p.gamma_n * rate - p.k_n * s.r_eff * f * inv_m);
  const double inv = 1.0 / (rate * s.dt), q = f * inv;
  const double x_series = q * (1.0 + curv * q * s.dt * s.dt * inv);
  const double x_off = q < 2.0 ? x_series : INFINITY;
  const double release = edge_kink(f, std::min(1.0, x_off));
  const bool in_onset = s.overlap < approach;
  const bool in_release = vn > 0.0 && f > 0.0 && x_off < 1.0;
  const double edge = in_onset ? onset : (in_release ? release : f);
  const double out = p.sampling != StepSampling::kUncorrected ? edge : f;
  return out > 0.0 ? out : 0.0;
}

/// Evaluates the law for one contact in state s (overlap > 0) and advances its
/// tangential spring by one time step. Returns the force on i.
/// Always inlined: the force pass vectorises its loop over the contacts only
/// with the law inlined in it (forces.cpp).
[[gnu::always_inline]] inline ContactForce paper_force(const PaperParams& p, const ContactState& s,
                                                       Vec3& spring) {
  const double vn = dot(s.v_rel, s.n);
  const Vec3 vt = s.v_rel - vn * s.n;

  const double fn = paper_normal_force(p, s, vn);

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

struct PaperLaw {
  static constexpr const char* kName = "paper";
  static constexpr const char* kDoc = "Eq. 2 of the paper: linear in R* h, viscous damping";

  /// The scenario's keys of this law.
  struct Settings : ElasticKeys {
    std::optional<double> restitution = 0.5;  ///< e of the reference pair; none with gamma_n
    std::optional<double> gamma_n;            ///< 1/s, instead of restitution
    std::optional<double> gamma_t;            ///< 1/s; none: 2/7 gamma_n

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.section("material", [&](auto& m) {
        ElasticKeys::describe(m, s);
        m.key(s.restitution,
              {.name = "restitution",
               .bounds = between(0.0, 1.0, true, false),
               .origin = kFromModel,
               .doc = "coefficient of restitution e of a head-on collision of two mean-sized "
                      "spheres (radius (r_min + r_max)/2 of the distribution, or the mean radius "
                      "of a particle file); sets γ_n exactly for the law as implemented, clamp "
                      "included"});
        m.key(s.gamma_n, {.name = "gamma_n",
                          .unit = "1/s",
                          .bounds = kNonNegative,
                          .default_text = "—",
                          .doc = "normal damping per unit effective mass, instead of "
                                 "`restitution` (give one, not both)"});
        m.rule(!(m.given("restitution") && s.gamma_n), "gamma_n",
               "give either restitution or gamma_n, not both");
        if (s.gamma_n) m.set(s.restitution, std::nullopt);
        m.key(s.gamma_t, {.name = "gamma_t",
                          .unit = "1/s",
                          .bounds = kNonNegative,
                          .default_text = "2/7 γ_n",
                          .origin = kFromModel,
                          .doc = "tangential damping. The default damps the slip at the rate γ_n "
                                 "damps the overlap; γ_t = γ_n makes Gear-6 unstable at t_c/20 "
                                 "(docs/contact-laws.md)"});
      });
    }
  };

  PaperParams params;

  ContactForce pair(const ContactState& s, Vec3& spring) const {
    return paper_force(params, s, spring);
  }
  ContactForce wall(const ContactState& s, Vec3& spring) const {
    return paper_force(params, s, spring);
  }

  /// The normal damping the scenario calibrates for the run's integrator and
  /// dt (scenario/step_calibration.hpp), named as in the law's values.
  static constexpr const char* kDampingName = "gamma_n";
  double normal_damping() const { return params.gamma_n; }
  void set_normal_damping(double gamma_n) { params.gamma_n = gamma_n; }

  /// The law for these settings: k_n, k_t from E and nu, gamma_n for the
  /// restitution of the reference pair, the contact time of the smallest
  /// pair and the smallest sphere on a wall; the edge corrections of
  /// c.sampling.
  static PaperLaw set_up(const Settings& s, const LawContext& c, LawDerived& d);
};

}  // namespace demix::contact
