// The Hertz-Mindlin law, the model named "hertz_mindlin": its force
// (hertz_mindlin_force), its scenario keys and its set-up (HertzMindlinLaw,
// registered in laws.hpp). See docs/contact-laws.md for the equations,
// parameters and their calibration.
//
// With a = sqrt(R* h) the radius of the contact area (m), for overlap h,
// effective radius R* and effective mass m* of the contact:
//
//   S_n = 2 E* a                   normal contact stiffness dF_n/dh, N/m
//   F_n = (2/3) S_n h - c_n v_n    = (4/3) E* sqrt(R*) h^{3/2} - c_n v_n  (clamped at >= 0)
//   c_n = 2 zeta_n sqrt(m* S_n)    viscous damping, kg/s
//   k_t = 8 G* a                   Mindlin's no-slip tangential stiffness, N/m
//   F_t = -t min( mu |F_n| , | kappa c_n v_t + k_t xi | )
//
// E*, G* are the effective moduli of the contact (against a rigid wall
// E* = E/(1-nu^2), G* = G/(2-nu); between two spheres of one material half of
// that). The damping coefficient grows as h^{1/4}, so that the restitution
// depends on zeta_n alone, not on the impact velocity, the size or the
// material (Tsuji et al. 1992); hertz_calibration.hpp maps e <-> zeta_n for
// this law as implemented (with its clamp at zero force). xi is the
// tangential spring (integrated slip, kept in the tangent plane, shortened
// while sliding), exactly as in the paper law; kappa = c_t / c_n (default 2/7,
// so that the slip of a sphere is damped at the rate of its overlap). With
// params.sampling set, the steps in which a contact starts or ends get
// the samples of step_edges.hpp (docs/contact-laws.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "demix/contact/contact_state.hpp"
#include "demix/contact/coulomb.hpp"
#include "demix/contact/law_setup.hpp"
#include "demix/contact/step_edges.hpp"
#include "demix/core/schema.hpp"

namespace demix::contact {

struct HertzMindlinParams {
  double e_star = 0;     ///< Pa, effective Young's modulus of the contact
  double g_star = 0;     ///< Pa, effective shear modulus of the contact
  double damping_n = 0;  ///< zeta_n (dimensionless): c_n = 2 zeta_n sqrt(m* S_n)
  double damping_t = 0;  ///< kappa = c_t / c_n (dimensionless)
  double mu = 0;         ///< Coulomb friction coefficient
  StepSampling sampling = StepSampling::kUncorrected;  ///< for the edge corrections
};

/// Effective moduli for two spheres of one material (`wall` = false) or a
/// sphere on a rigid wall (`wall` = true), from E (Pa) and Poisson's ratio nu.
inline HertzMindlinParams hertz_moduli(double youngs_modulus, double poisson_ratio, bool wall) {
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  const double share = wall ? 1.0 : 0.5;  // 1/E* = (1-nu^2)/E per body; a rigid body adds 0
  HertzMindlinParams p;
  p.e_star = share * youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
  p.g_star = share * shear_modulus / (2.0 - poisson_ratio);
  return p;
}

/// The normal force (N, >= 0) for normal velocity vn, contact stiffness s_n
/// (N/m) and damping coefficient c_n (kg/s) at this overlap. With edge
/// corrections: at first touch (h < -vn dt) the elastic force (as s^{3/2} of
/// the time s since the touch) and the damping (as s^{1/4}) get their first
/// samples; at release, the elastic force's last sample before the overlap
/// closes, if it closes within the next step (step_edges.hpp). The damping
/// makes the force vanish before that (the clamp), where it has a kink; that
/// one is left as it falls: its sample would need the force's curvature
/// over the step, and the release's error is small beside the onset's (docs/
/// contact-laws.md).
inline double hertz_normal_force(const HertzMindlinParams& p, const ContactState& s, double vn,
                                 double s_n, double c_n) {
  const double elastic = 2.0 / 3.0 * s_n * s.overlap, damping = -c_n * vn;
  const double f = elastic + damping;
  // Every candidate computed, one selected: no branch (a vectorised loop).
  // The forces at the overlap of one step, d: g / x^p = a (d)^p of the edge's
  // terms, with d = u dt at first touch (the approach of one step) and
  // d = h / x at release.
  const auto at = [&](double d, double speed) {  // {elastic, damping} at overlap d
    const double a = std::sqrt(s.r_eff * d), sn = 2.0 * p.e_star * a;
    return std::pair{2.0 / 3.0 * sn * d, 2.0 * p.damping_n * std::sqrt(s.m_eff * sn) * speed};
  };
  const double approach = -vn * s.dt;  // m, the approach over one step
  const double x_on = std::min(1.0, s.overlap / std::max(approach, s.overlap));
  const auto [e_on, d_on] = at(std::max(approach, s.overlap), -vn);
  const double onset = hurwitz_w32(x_on) * e_on + hurwitz_w14(x_on) * d_on;
  const double x_off = std::min(1.0, release_steps(s.overlap, vn, std::max(0.0, f), 1.0 / s.m_eff,
                                                   s.dt, p.sampling == StepSampling::kKickDrift));
  const double release = hurwitz_w32(x_off) * at(s.overlap / x_off, vn).first + damping;
  const double edge = s.overlap < approach ? onset : (vn > 0.0 && x_off < 1.0 ? release : f);
  const double out = p.sampling != StepSampling::kUncorrected ? edge : f;
  return out > 0.0 ? out : 0.0;
}

/// Evaluates the law for one contact in state s (overlap > 0) and advances its
/// tangential spring by one time step. Returns the force on i.
/// Always inlined: the force pass vectorises its loop over the contacts only
/// with the law inlined in it (forces.cpp).
[[gnu::always_inline]] inline ContactForce hertz_mindlin_force(const HertzMindlinParams& p,
                                                               const ContactState& s,
                                                               Vec3& spring) {
  const double vn = dot(s.v_rel, s.n);
  const Vec3 vt = s.v_rel - vn * s.n;

  const double a = std::sqrt(s.r_eff * s.overlap);                  // m
  const double s_n = 2.0 * p.e_star * a;                            // N/m
  const double c_n = 2.0 * p.damping_n * std::sqrt(s.m_eff * s_n);  // kg/s
  const double fn = hertz_normal_force(p, s, vn, s_n, c_n);         // N

  spring = rotate_into_tangent_plane(spring, s.n) + vt * s.dt;
  const double k_t = 8.0 * p.g_star * a;                       // N/m
  const Vec3 trial = (p.damping_t * c_n) * vt + k_t * spring;  // N

  ContactForce out;
  out.normal = fn;
  const Vec3 ft = coulomb_cap(trial, k_t, p.mu * fn, spring, out.sliding);
  out.force = fn * s.n + ft;
  return out;
}

/// Walls are rigid, so a wall contact has its own moduli.
struct HertzMindlinLaw {
  static constexpr const char* kName = "hertz_mindlin";
  static constexpr const char* kDoc =
      "Hertz's normal force, Mindlin's no-slip tangential stiffness, damping ∝ h^{1/4}";

  /// The scenario's keys of this law.
  struct Settings : ElasticKeys {
    double restitution = 0.5;               ///< e of every collision
    std::optional<double> impact_velocity;  ///< m/s: dt from t_c at this speed, else from t_R
    double tangential_damping = 2.0 / 7.0;  ///< kappa = c_t / c_n

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.section("material", [&](auto& m) {
        ElasticKeys::describe(m, s);
        m.key(s.restitution, {.name = "restitution",
                              .bounds = between(0.0, 1.0, true, false),
                              .origin = kFromModel,
                              .doc = "coefficient of restitution e of every collision (any "
                                     "size, speed, or a wall): sets ζ_n"});
      });
      v.section("contact", [&](auto& c) {
        c.key(s.impact_velocity,
              {.name = "impact_velocity",
               .unit = "m/s",
               .bounds = kPositive,
               .default_text = "—",
               .doc = "the normal speed of the fastest collision expected; `dt = \"auto\"` is "
                      "then t_c/20 of that collision (smallest pair and smallest sphere on a "
                      "wall). Without it, `dt = \"auto\"` is t_R/10, t_R the Rayleigh time of "
                      "the smallest sphere, and a `dt` above t_R/5 is refused"});
        c.key(s.tangential_damping,
              {.name = "tangential_damping",
               .bounds = kNonNegative,
               .default_text = "2/7",
               .origin = kFromDemix,
               .doc = "κ = c_t / c_n, the tangential damping coefficient relative to the normal "
                      "one; 2/7 damps the slip at the rate of the overlap "
                      "(docs/contact-laws.md)"});
      });
    }
  };

  HertzMindlinParams pair_params;  ///< two spheres of the material
  HertzMindlinParams wall_params;  ///< a sphere on a rigid wall

  ContactForce pair(const ContactState& s, Vec3& spring) const {
    return hertz_mindlin_force(pair_params, s, spring);
  }
  ContactForce wall(const ContactState& s, Vec3& spring) const {
    return hertz_mindlin_force(wall_params, s, spring);
  }

  /// The normal damping the scenario calibrates for the run's integrator and
  /// dt (scenario/step_calibration.hpp), named as in the law's values: zeta_n,
  /// the same for pairs and walls.
  static constexpr const char* kDampingName = "zeta_n";
  double normal_damping() const { return pair_params.damping_n; }
  void set_normal_damping(double zeta_n) { pair_params.damping_n = wall_params.damping_n = zeta_n; }

  /// The law for these settings: the moduli of pairs and walls, zeta_n for
  /// the restitution, the reference collisions (at contact.impact_velocity,
  /// or those reaching 5 % of the smallest radius), the time scale (their
  /// contact time, or the Rayleigh time) and the damping rate; the edge
  /// corrections of c.sampling.
  static HertzMindlinLaw set_up(const Settings& s, const LawContext& c, LawDerived& d);
};

}  // namespace demix::contact
