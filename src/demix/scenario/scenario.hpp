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

  struct Contact {
    std::string model = "paper";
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
    bool enabled = true;  ///< compute the paper's measures
  } analysis;

  struct Output {
    std::string dir = "out/run";    ///< resolved path
    double sample_interval = 0.05;  ///< s
    std::vector<double> snapshots;  ///< times (s) of particles_t<time>.csv
    /// Simulated s between checkpoints (checkpoint.bin, for `demix resume`);
    /// 0 = only at the end of the preparation and when stopped by a signal.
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

/// Values derived from a scenario: what the run will actually use.
struct Derived {
  double k_n = 0, k_t = 0;          ///< law stiffness (paper: Pa)
  double gamma_n = 0, gamma_t = 0;  ///< 1/s
  double restitution = 0;           ///< e of the reference pair
  double reference_radius = 0;      ///< radius of the reference (mean-sized) pair, m
  double contact_time = 0;          ///< shortest contact duration t_c, s
  double damping_rate = 0;   ///< fastest damping rate of a contact, max(gamma_n, 3.5 gamma_t), 1/s
  double damping_limit = 0;  ///< largest damping_rate x dt the integrator takes
  double dt = 0;             ///< s
  std::uint64_t steps = 0;   ///< production steps
  std::uint64_t sample_every = 1;         ///< steps between samples
  double radius_min = 0, radius_max = 0;  ///< of the actual particles, m
  std::size_t particle_count = 0;
  std::size_t memory_bytes = 0;  ///< estimated peak memory
};

}  // namespace demix
