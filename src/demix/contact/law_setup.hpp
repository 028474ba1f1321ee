// What every contact law's set-up shares: what it is given (LawContext) and
// what it derives besides the law itself (LawDerived). Each law's
// `set_up(settings, context, derived)` (paper_law.cpp, hertz_mindlin.cpp,
// hooke.cpp) turns its scenario keys into its parameters: the stiffness, the
// damping for the requested restitution, the time the step must resolve and
// the fastest damping rate, which the scenario's dt is checked against, and
// the reference collision on which the scenario calibrates the law's normal
// damping for the run's integrator and dt (scenario/step_calibration.hpp).
#pragma once

#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "demix/contact/step_edges.hpp"
#include "demix/core/schema.hpp"

namespace demix::contact {

/// What a law's set-up needs to know of the scenario and its particles.
struct LawContext {
  std::string_view file;        ///< the scenario file, for messages
  double density = 0;           ///< kg/m^3 (material.density)
  double friction = 0;          ///< Coulomb coefficient mu (material.friction)
  double radius_min = 0;        ///< the smallest particle's radius, m
  double reference_radius = 0;  ///< radius of the reference (mean-sized) pair, m
  /// How the run's integrator samples the forces: the laws' edge corrections
  /// (step_edges.hpp) follow it; kUncorrected leaves the edges as they fall.
  StepSampling sampling = StepSampling::kUncorrected;
};

/// A head-on collision of two spheres of one size: the one on which the
/// scenario calibrates a law's normal damping for the run's integrator and
/// dt (scenario/step_calibration.hpp).
struct ReferenceCollision {
  double radius = 0;        ///< m, of both spheres
  double density = 0;       ///< kg/m^3
  double speed = 0;         ///< closing speed, m/s
  double contact_time = 0;  ///< its duration under the continuous law, s
};

/// One parameter of a law as derived, for `demix validate` and summary.json.
/// Its unit is the law's: k_n is in Pa for "paper" and in N/m for "hooke".
struct LawValue {
  std::string name;  ///< e.g. "k_n"
  double value = 0;
  std::string unit;  ///< e.g. "N/m"; "" if dimensionless
};

/// What a law's set-up derives besides the law. Every field has one unit,
/// whatever the law.
struct LawDerived {
  std::vector<LawValue> law_values;  ///< the law's parameters, named, with their units
  double restitution = 0;            ///< e of the reference pair
  double contact_time = 0;  ///< shortest contact duration t_c, s (hertz: at the reference speed)
  /// The time the step must resolve (t_c, or the Rayleigh time t_R for
  /// hertz_mindlin without contact.impact_velocity), s; "auto" takes
  /// time_scale / auto_steps, and a dt above time_scale / min_steps is refused.
  double time_scale = 0;
  double auto_steps = 20, min_steps = 10;
  std::string time_scale_name = "t_c";  ///< as printed: "t_c" or "t_R"
  std::string time_scale_what;          ///< e.g. "the shortest contact, of two 0.005 m spheres"
  /// Fastest damping rate of a contact, 1/s (docs/contact-laws.md, "Damping
  /// and the time step").
  double damping_rate = 0;
  std::string damping_remedy;  ///< what a user can change to lower damping_rate
  /// The reference pair's collision (restitution is its e): the linear laws
  /// at any speed (their e does not depend on it), hertz_mindlin at
  /// contact.impact_velocity or at the speed whose largest overlap is 5 % of
  /// the reference radius.
  ReferenceCollision reference_collision;

  /// The law value of this name, if the law has one.
  std::optional<double> law_value(std::string_view name) const {
    for (const LawValue& v : law_values)
      if (v.name == name) return v.value;
    return std::nullopt;
  }
};

inline double sphere_mass(double r, double density) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r * density;
}

/// How much faster the slip of a sphere's contact point responds to a
/// tangential force than its centre: 1/m + r^2/I = 3.5/m (I = 2/5 m r^2).
inline constexpr double kSlipFactor = 3.5;

/// The keys of an elastic material, [material] youngs_modulus and
/// poisson_ratio: the same for every law that takes them.
struct ElasticKeys {
  double youngs_modulus = 1.0e7;  ///< E, Pa
  double poisson_ratio = 0.3;     ///< nu

  template <class V, class S>
  static void describe(V& v, S& s) {
    using namespace schema;
    v.key(s.youngs_modulus,
          {.name = "youngs_modulus",
           .unit = "Pa",
           .bounds = kPositive,
           .origin = kFromModel,
           .doc = "Young's modulus E. The paper gives none: softer than wood, as usual in DEM, "
                  "stiff enough for the bar's load"});
    v.key(s.poisson_ratio, {.name = "poisson_ratio",
                            .bounds = between(-1.0, 0.5, true, true),
                            .origin = kFromModel,
                            .doc = "Poisson's ratio ν (the paper gives none)"});
  }
};

}  // namespace demix::contact
