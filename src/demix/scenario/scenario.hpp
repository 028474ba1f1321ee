// Scenario: every parameter of a run, as typed and defaulted structs with
// units. The TOML reader (toml_reader.cpp) only fills these; physics never
// parses strings. Defaults are those of ../shared/design/MODEL.md and are
// documented key by key in docs/scenario.md.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "demix/contact/laws.hpp"
#include "demix/core/vec3.hpp"
#include "demix/geometry/walls.hpp"
#include "demix/integrate/integrators.hpp"

namespace demix {

struct Scenario {
  std::string file;      ///< the scenario file ("" when read from a string)
  std::string base_dir;  ///< relative paths resolve against this folder

  struct Simulation {
    double duration = 200.0;   ///< production time, s
    std::optional<double> dt;  ///< s; empty = "auto" (t_c / 20)
    bool force_dt = false;     ///< accept dt > t_c / 10
    /// Stop the run (blow-up, exit 3) when an overlap exceeds this fraction
    /// of the smaller radius of a pair (of the radius against a wall).
    double max_overlap = 0.5;
    IntegratorKind integrator = IntegratorKind::kGear6;
    std::uint64_t seed = 42;
    Vec3 gravity{0.0, -9.81, 0.0};  ///< m/s^2
  } simulation;

  struct Domain {
    Vec3 size{0.2, 0.4, 0.2};  ///< box [0,Lx] x [0,Ly] x [0,Lz], m
    /// Faces that are walls, in the order x-, x+, y-, y+, z-, z+.
    std::array<bool, 6> walls{true, true, true, false, true, true};
  } domain;

  struct Material {
    double density = 700.0;         ///< kg/m^3
    double youngs_modulus = 1.0e7;  ///< Pa
    double poisson_ratio = 0.3;
    double friction = 0.5;              ///< Coulomb coefficient mu
    std::optional<double> restitution;  ///< target e for a mean-sized pair
    std::optional<double> gamma_n;      ///< 1/s, instead of restitution
    std::optional<double> gamma_t;      ///< 1/s; default gamma_n
  } material;

  /// The contact law and the keys only it takes (docs/contact-laws.md). The
  /// reader refuses a key that does not belong to the chosen model.
  struct Contact {
    std::string model = "paper";  ///< "paper", "hertz_mindlin" or "hooke"
    // hertz_mindlin
    std::optional<double> impact_velocity;  ///< m/s: dt from t_c at this speed, else from t_R
    double tangential_damping = 2.0 / 7.0;  ///< c_t / c_n
    // hooke (LAMMPS gran/hooke/history)
    double k_n = 0;      ///< N/m, required
    double k_t = 0;      ///< N/m; default 2/7 k_n (LAMMPS's NULL)
    double gamma_n = 0;  ///< 1/s, required
    double gamma_t = 0;  ///< 1/s; default gamma_n / 2 (LAMMPS's NULL)
  } contact;

  struct Neighbor {
    double skin = 1.0e-3;  ///< Verlet skin, m
  } neighbor;

  struct ParticleSource {
    std::int64_t count = 1600;
    std::string distribution = "uniform";
    double radius_min = 0.005;  ///< m
    double radius_max = 0.015;  ///< m
    std::string file;           ///< CSV of particles (replaces count/radius), resolved path
  } particles;

  std::vector<Body> bodies;

  struct Preparation {
    bool settle = false;           ///< let the placed particles settle before t = 0
    double min_time = 0.5;         ///< s of settling at least
    double max_time = 5.0;         ///< s of settling at most
    double kinetic_energy = 1e-7;  ///< settled when KE per particle (J) stays below this
    double check_interval = 0.05;  ///< s between checks
  } preparation;

  struct Analysis {
    double averaging_radius = 0.03;  ///< R_V of Eq. 4, m
    double field_cell = 0.01;        ///< velocity-field grid cell, m
    int histogram_bins = 10;
    int trajectories = 3;
    /// Edge of the Lacey index's sample cells, m; empty = "auto" (about 16
    /// particles per cell: docs/analysis.md, "Lacey index").
    std::optional<double> lacey_cell;
    int lacey_min_particles = 8;  ///< cells with fewer particles are not counted
    bool enabled = true;          ///< compute the paper's measures
  } analysis;

  struct Output {
    std::string dir = "out/run";    ///< resolved path
    double sample_interval = 0.05;  ///< s
    std::vector<double> snapshots;  ///< times (s) of particles_t<time>.csv
    double vtk_interval = 0.0;      ///< s between ParaView files (vtk/, paraview.pvd); 0 = none
    /// Simulated s between checkpoints (checkpoint.bin, for `demix resume`);
    /// 0 = none at intervals (still at the start of each phase and on a signal).
    double checkpoint_interval = 10.0;
  } output;
};

/// Largest (damping rate x dt) at which a packed bed stays at rest with each
/// integrator. Gear-6's predictor-corrector is stable for x'' = -g x' only
/// up to g dt = 0.163; a particle with several contacts is damped faster than
/// one contact, and a settled 1600-particle bed jitters above about 0.05
/// (measured, docs/contact-laws.md). Velocity Verlet's limit is near 2.
inline constexpr double kGearDampingLimit = 0.04;
inline constexpr double kVerletDampingLimit = 0.5;

/// One derived parameter of the contact law, for validate and summary.json.
struct LawValue {
  std::string name;  ///< e.g. "k_n"
  double value = 0;
  std::string unit;  ///< e.g. "N/m"; "" if dimensionless
};

/// Values derived from a scenario: what the run will actually use.
struct Derived {
  contact::ContactLaw law;           ///< the law with its derived parameters (make_law returns it)
  std::vector<LawValue> law_values;  ///< the law's parameters, named, with units
  // The law's main coefficients, by model:
  //   paper:         k_n, k_t in Pa; gamma_n, gamma_t in 1/s
  //   hooke:         k_n, k_t in N/m; gamma_n, gamma_t in 1/s
  //   hertz_mindlin: k_n = E*, k_t = G* of a pair, in Pa; gamma_n = zeta_n and
  //                  gamma_t = kappa zeta_n, dimensionless damping ratios
  double k_n = 0, k_t = 0;
  double gamma_n = 0, gamma_t = 0;
  double restitution = 0;       ///< e of the reference pair
  double reference_radius = 0;  ///< radius of the reference (mean-sized) pair, m
  double contact_time = 0;  ///< shortest contact duration t_c, s (hertz: at the reference speed)
  /// The time the step must resolve (t_c, or the Rayleigh time t_R for
  /// hertz_mindlin without contact.impact_velocity), s; "auto" takes
  /// time_scale / auto_steps, and a dt above time_scale / min_steps is refused.
  double time_scale = 0;
  double auto_steps = 20, min_steps = 10;
  std::string time_scale_name = "t_c";  ///< as printed: "t_c" or "t_R"
  std::string time_scale_what;          ///< e.g. "the shortest contact, of two 0.005 m spheres"
  double impact_velocity = 0;           ///< hertz: the normal speed of the reference collision, m/s
  /// Fastest damping rate of a contact, 1/s: paper and hooke max(gamma_n,
  /// 3.5 gamma_t); hertz_mindlin max(1, 3.5 kappa) c_n / m* at the largest
  /// overlap of the reference collision.
  double damping_rate = 0;
  double damping_limit = 0;               ///< largest damping_rate x dt the integrator takes
  double dt = 0;                          ///< s
  std::uint64_t steps = 0;                ///< production steps
  std::uint64_t sample_every = 1;         ///< steps between samples
  double radius_min = 0, radius_max = 0;  ///< of the actual particles, m
  std::size_t particle_count = 0;
  std::size_t memory_bytes = 0;  ///< estimated peak memory
};

}  // namespace demix
