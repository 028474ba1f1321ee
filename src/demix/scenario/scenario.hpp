// Scenario: every parameter of a run, as typed and defaulted structs. Each
// section describes its keys once, beside its fields, in describe() (the
// vocabulary is core/schema.hpp): key names, types, defaults (the fields'
// initial values), units, checks, where each default comes from and a line
// of documentation. That one description reads the TOML (toml_reader.cpp),
// echoes the resolved scenario as JSON (scenario_json.cpp) and generates the
// key tables of docs/scenario.md (scenario_doc.cpp). Physics never parses
// strings. A contact law's keys live with the law (contact/laws.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "demix/contact/laws.hpp"
#include "demix/core/schema.hpp"
#include "demix/core/vec3.hpp"
#include "demix/geometry/region.hpp"
#include "demix/geometry/walls.hpp"
#include "demix/integrate/integrators.hpp"

namespace demix {

inline const std::array<schema::Option<IntegratorKind>, 2> kIntegrators = {{
    {"gear6", IntegratorKind::kGear6,
     "Gear's 6-value predictor-corrector (Allen & Tildesley) for positions, the 5-value "
     "first-order Gear scheme for angular velocities"},
    {"verlet", IntegratorKind::kVerlet, "velocity Verlet"},
}};

/// "gear6" or "verlet".
inline std::string_view integrator_name(IntegratorKind k) {
  for (const auto& o : kIntegrators)
    if (o.value == k) return o.name;
  return "";
}

enum class RadiusDistribution { kUniform };
inline const std::array<schema::Option<RadiusDistribution>, 1> kRadiusDistributions = {{
    {"uniform", RadiusDistribution::kUniform, "radii drawn uniformly in [min, max] (seeded)"},
}};

/// What the subdomains of an MPI run balance (neighbor.rebalance_by).
enum class BalanceBy { kTime, kParticles };
inline const std::array<schema::Option<BalanceBy>, 2> kBalanceBy = {{
    {"time", BalanceBy::kTime,
     "the ranks' measured compute time: their steps' time without their waits for each other "
     "(the cuts follow uneven work and uneven cores; they differ from run to run)"},
    {"particles", BalanceBy::kParticles,
     "the particles each rank owns (the same cuts in every run of the scenario)"},
}};

inline const std::array<schema::Option<Motion::Type>, 4> kMotionTypes = {{
    {Motion::type_name(Motion::Type::kStatic), Motion::Type::kStatic, "at rest"},
    {Motion::type_name(Motion::Type::kTriangle), Motion::Type::kTriangle,
     "from 0 forward at `speed` to `travel`, back at the same speed, repeat (period 2 "
     "travel/speed)"},
    {Motion::type_name(Motion::Type::kSine), Motion::Type::kSine,
     "amplitude · sin(2π frequency t + phase)"},
    {Motion::type_name(Motion::Type::kRotate), Motion::Type::kRotate,
     "rotation about `axis` through `center` at `angular_velocity` (right-handed), from rest "
     "over `spin_up` if given"},
}};

/// The keys of a body's motion: every key is known whatever the type, so
/// that switching a body to "static" (e.g. with --set) keeps the scenario
/// valid; the keys the type needs are required, the others not echoed.
template <class V, class S>
void describe_motion(V& v, S& m) {
  using namespace schema;
  using T = Motion::Type;
  v.choice(m.type, {.name = "type", .origin = kFromDemix, .doc = "the motion"}, kMotionTypes);
  const bool moving = m.type != T::kStatic, tri = m.type == T::kTriangle, sine = m.type == T::kSine;
  v.key(m.direction, {.name = "direction",
                      .used = moving,
                      .origin = kFromDemix,
                      .doc = "the displacement's direction (normalised)"});
  v.rule(!moving || norm(m.direction) > 0, "direction", "must not be the zero vector");
  v.set(m.direction,
        norm(m.direction) > 0 ? m.direction * (1.0 / norm(m.direction)) : Vec3{1, 0, 0});
  v.context(tri ? "a triangle motion" : "a sine motion");
  const Bounds tri_bounds = tri ? kPositive : kAnyNumber,
               sine_bounds = sine ? kPositive : kAnyNumber;
  v.key(m.speed, {.name = "speed",
                  .unit = "m/s",
                  .bounds = tri_bounds,
                  .required = tri,
                  .used = tri,
                  .default_text = "—",
                  .doc = "`triangle`: required, > 0"});
  v.key(m.travel, {.name = "travel",
                   .unit = "m",
                   .bounds = tri_bounds,
                   .required = tri,
                   .used = tri,
                   .default_text = "—",
                   .doc = "`triangle`: required, > 0"});
  v.key(m.amplitude, {.name = "amplitude",
                      .unit = "m",
                      .bounds = sine_bounds,
                      .required = sine,
                      .used = sine,
                      .default_text = "—",
                      .doc = "`sine`: required, > 0"});
  v.key(m.frequency, {.name = "frequency",
                      .unit = "Hz",
                      .bounds = sine_bounds,
                      .required = sine,
                      .used = sine,
                      .default_text = "—",
                      .doc = "`sine`: required, > 0"});
  v.key(m.phase, {.name = "phase",
                  .unit = "rad",
                  .used = sine,
                  .origin = kFromDemix,
                  .doc = "`sine`: the phase at t = 0"});
  const bool rot = m.type == T::kRotate;
  v.context("a rotate motion");
  v.key(m.axis, {.name = "axis",
                 .used = rot,
                 .origin = kFromDemix,
                 .doc = "`rotate`: the axis's direction (normalised)"});
  v.rule(!rot || norm(m.axis) > 0, "axis", "must not be the zero vector");
  v.set(m.axis, norm(m.axis) > 0 ? m.axis * (1.0 / norm(m.axis)) : Vec3{0, 0, 1});
  v.key(m.center, {.name = "center",
                   .unit = "m",
                   .required = rot,
                   .used = rot,
                   .default_text = "—",
                   .doc = "`rotate`: required, a point of the axis"});
  v.key(m.angular_velocity, {.name = "angular_velocity",
                             .unit = "rad/s",
                             .required = rot,
                             .used = rot,
                             .default_text = "—",
                             .doc = "`rotate`: required; negative turns the other way"});
  v.key(m.spin_up, {.name = "spin_up",
                    .unit = "s",
                    .bounds = kNonNegative,
                    .used = rot,
                    .origin = kFromDemix,
                    .doc = "`rotate`: time of a uniform angular acceleration from rest up to "
                           "`angular_velocity`, 0 = at full speed from t = 0"});
}

/// The keys of a body's mesh (table form; `mesh = "file.stl"` is the same
/// with scale 1 and offset 0).
template <class V, class S>
void describe_mesh(V& v, S& m, bool given) {
  using namespace schema;
  v.context("a mesh table");
  v.path(m.file, {.name = "file",
                  .required = given,
                  .default_text = "required",
                  .doc = "the STL file (ASCII or binary), relative to the scenario file"});
  v.rule(!given || !m.file.empty(), "file", "must not be empty");
  v.key(m.scale, {.name = "scale",
                  .bounds = kPositive,
                  .origin = kFromDemix,
                  .doc = "metres per file unit (0.001 for a file in millimetres)"});
  v.key(m.offset, {.name = "offset",
                   .unit = "m",
                   .origin = kFromDemix,
                   .doc = "added to every vertex after scaling (the body frame)"});
  v.key(m.smooth_angle,
        {.name = "smooth_angle",
         .unit = "rad",
         .bounds = between(0.0, 1.5707963267948966, false, true),
         .origin = kFromDemix,
         .doc = "concave creases whose faces turn by at most this are facets of one smooth "
                "surface: a sphere there is pushed once, by the nearer face (0.5236 = 30 deg, "
                "VTK's feature angle; 0: every crease pushes once per face)"});
}

/// The keys of a rectangle of a body.
template <class V, class S>
void describe_rectangle(V& v, S& r) {
  using namespace schema;
  v.rule(v.given("origin") && v.given("u") && v.given("v"), "origin",
         "a rectangle needs origin, u and v");
  v.key(r.origin, {.name = "origin",
                   .unit = "m",
                   .default_text = "required",
                   .doc = "a corner, at displacement 0"});
  v.key(r.u, {.name = "u", .unit = "m", .default_text = "required", .doc = "an edge vector"});
  v.key(r.v, {.name = "v",
              .unit = "m",
              .default_text = "required",
              .doc = "the other edge vector, perpendicular to `u`"});
  v.rule(norm(r.u) > 0, "u", "edge vector must not be zero");
  v.rule(norm(r.v) > 0, "v", "edge vector must not be zero");
  v.rule(std::abs(dot(r.u, r.v)) <= 1e-9 * norm(r.u) * norm(r.v), "v",
         "edge vectors u and v must be perpendicular");
}

/// The keys of body k of `bodies` (whose earlier bodies are read).
template <class V, class S, class Bodies>
void describe_body(V& v, S& b, std::size_t k, const Bodies& bodies) {
  using namespace schema;
  v.set(b.name, fmt::format("body{}", k));
  v.key(b.name, {.name = "name",
                 .default_text = "\"body<k>\"",
                 .origin = kFromDemix,
                 .doc = "unique; the time series column `<name>_displacement` (`<name>_angle` "
                        "for a rotation)"});
  v.rule(!b.name.empty(), "name", "must not be empty");
  for (std::size_t j = 0; j < k && j < bodies.size(); ++j)
    v.rule(bodies[j].name != b.name, "name", fmt::format("duplicate body name \"{}\"", b.name));
  const bool has_mesh = v.given("mesh") || !b.mesh.file.empty();
  v.rule(!(has_mesh && v.given("rectangles")), "mesh",
         "a body has either rectangles or mesh, not both");
  v.tables(b.rectangles,
           TableArray{.key = Key{.name = "rectangles",
                                 .required = !has_mesh,
                                 .doc = "`[{ origin = [x,y,z], u = [..], v = [..] }, ...]`: "
                                        "rectangles at displacement 0. Contacts with a rectangle "
                                        "use its closest point (face, edge or corner); a sphere "
                                        "touching several rectangles of one body on an edge or "
                                        "corner they share is pushed once"},
                      .missing = "missing: a body needs `rectangles` or `mesh`",
                      .not_array = "must be a non-empty array of { origin, u, v } tables",
                      .not_table = "must be a table { origin = [..], u = [..], v = [..] }"},
           [](auto& t, auto& r, std::size_t) { describe_rectangle(t, r); });
  if (v.holds_string("mesh"))
    v.path(b.mesh.file, {.name = "mesh", .doc = "the STL file (scale 1, offset 0)"});
  else
    v.table(
        {.name = "mesh",
         .used = has_mesh,
         .doc =
             "a triangle mesh instead of rectangles: `\"x.stl\"` (relative to the "
             "scenario, ASCII or binary STL, metres) or `{ file, scale, offset, smooth_angle }`; "
             "contacts by the mesh rule of docs/contact-laws.md"},
        [&](auto& t) { describe_mesh(t, b.mesh, has_mesh); });
  v.rule(!v.holds_string("mesh") || !b.mesh.file.empty(), "mesh", "must not be empty");
  v.table({.name = "motion",
           .doc = "the prescribed motion; its clock is the production run's "
                  "(t = 0 after the preparation)"},
          [&](auto& t) { describe_motion(t, b.motion); });
}

/// The keys of particles.region: a box or a cylinder, inside the domain box
/// of size L. `given`: the file has a region table.
template <class V, class S>
void describe_region(V& v, S& g, bool given, const Vec3& L) {
  using namespace schema;
  using K = PlacementRegion::Kind;
  v.rule(!(v.given("box") && v.given("cylinder")), "cylinder",
         "give either box or cylinder, not both");
  v.rule(!given || v.given("box") || v.given("cylinder"), "box",
         "a region needs `box = [[x0, y0, z0], [x1, y1, z1]]` or `cylinder = { center, axis, "
         "radius, length }`");
  if (v.given("box")) v.set(g.kind, K::kBox);
  if (v.given("cylinder")) v.set(g.kind, K::kCylinder);
  const bool box = g.kind == K::kBox, cyl = g.kind == K::kCylinder;
  v.key(g.box, {.name = "box",
                .unit = "m",
                .used = box,
                .default_text = "—",
                .doc = "`[[x0, y0, z0], [x1, y1, z1]]`: the box's lowest and highest corners"});
  v.rule(!box || (g.box[0].x < g.box[1].x && g.box[0].y < g.box[1].y && g.box[0].z < g.box[1].z),
         "box", "the first corner must be below the second in x, y and z");
  v.table({.name = "cylinder",
           .used = cyl,
           .doc = "a finite cylinder: `{ center = [..], axis = [..], radius = .., length = .. }`"},
          [&](auto& t) {
            t.context("a cylinder region");
            t.key(g.center, {.name = "center",
                             .unit = "m",
                             .required = cyl,
                             .default_text = "—",
                             .doc = "the centre of the cylinder (mid-way along its axis)"});
            t.key(g.axis, {.name = "axis", .origin = kFromDemix, .doc = "its axis (normalised)"});
            t.rule(norm(g.axis) > 0, "axis", "must not be the zero vector");
            t.set(g.axis, norm(g.axis) > 0 ? g.axis * (1.0 / norm(g.axis)) : Vec3{0, 0, 1});
            t.key(g.radius, {.name = "radius",
                             .unit = "m",
                             .bounds = kPositive,
                             .required = cyl,
                             .default_text = "—",
                             .doc = "its radius"});
            t.key(g.length, {.name = "length",
                             .unit = "m",
                             .bounds = kPositive,
                             .required = cyl,
                             .default_text = "—",
                             .doc = "its length along the axis"});
          });
  const auto b = g.bounds();
  const double slack = 1e-9 * std::max({L.x, L.y, L.z});
  bool inside = true;
  for (int k = 0; k < 3; ++k)
    inside = inside && b[0][k] >= -slack && b[1][k] <= L[k] + slack;
  v.rule(g.kind == K::kNone || inside, cyl ? "cylinder" : "box",
         fmt::format("the region ([{}, {}, {}] .. [{}, {}, {}] m) must lie inside the domain "
                     "[0, {}] x [0, {}] x [0, {}] m",
                     b[0].x, b[0].y, b[0].z, b[1].x, b[1].y, b[1].z, L.x, L.y, L.z));
}

struct Scenario {
  std::string file;      ///< the scenario file ("" when read from a string)
  std::string base_dir;  ///< relative paths resolve against this folder

  struct Simulation {
    double duration = 200.0;   ///< s
    std::optional<double> dt;  ///< s; empty = "auto"
    bool force_dt = false;
    double max_overlap = 0.5;
    IntegratorKind integrator = IntegratorKind::kGear6;
    std::uint64_t seed = 42;
    Vec3 gravity{0.0, -9.81, 0.0};  ///< m/s^2

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.key(s.duration, {.name = "duration",
                         .unit = "s",
                         .bounds = kPositive,
                         .origin = kFromPaper,
                         .doc = "simulated time of the production run (after the preparation)"});
      v.number_or_auto(
          s.dt,
          {.name = "dt",
           .unit = "s",
           .bounds = kPositive,
           .origin = kFromModel,
           .doc = "time step, or `\"auto\"`: t_c/20 (t_c: the shortest contact duration the "
                  "particle sizes allow, see below), lowered if the damping needs it, and "
                  "rounded down so that `output.sample_interval` is a whole number of steps"});
      v.key(s.force_dt, {.name = "force_dt",
                         .used = s.dt.has_value(),
                         .origin = kFromDemix,
                         .doc = "accept a `dt` above t_c/10 or above the damping limit (otherwise "
                                "refused with the reason)"});
      v.key(s.max_overlap,
            {.name = "max_overlap",
             .bounds = between(0.0, 2.0, true, false),
             .origin = kFromDemix,
             .doc = "stop the run (exit 3, \"blow-up\") when a contact's overlap exceeds this "
                    "fraction of the smaller radius of the pair (of the radius against a wall)"});
      v.choice(s.integrator, {.name = "integrator", .origin = kFromPaper, .doc = "the integrator"},
               kIntegrators);
      v.key(s.seed, {.name = "seed",
                     .bounds = at_least(0),
                     .origin = kFromDemix,
                     .doc = "seeds the radii, the random placement and the choice of the tracked "
                            "particles"});
      v.key(s.gravity,
            {.name = "gravity", .unit = "m/s²", .origin = kFromModel, .doc = "y is vertical"});
    }
  } simulation;

  struct Domain {
    Vec3 size{0.2, 0.4, 0.2};  ///< box [0,Lx] x [0,Ly] x [0,Lz], m
    /// Faces that are walls, in the order x-, x+, y-, y+, z-, z+.
    std::array<bool, 6> walls{true, true, true, false, true, true};

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.key(s.size, {.name = "size",
                     .unit = "m",
                     .origin = kFromPaper,
                     .doc = "the box [0, Lx] × [0, Ly] × [0, Lz]"});
      v.rule(s.size.x > 0 && s.size.y > 0 && s.size.z > 0, "size", "every size must be > 0");
      v.faces(s.walls, {.name = "walls",
                        .origin = kFromModel,
                        .doc = "the faces that are walls (infinite planes), from `\"x-\"`, "
                               "`\"x+\"`, `\"y-\"`, `\"y+\"`, `\"z-\"`, `\"z+\"`; `[]` for none. "
                               "The top is open by default: particles may start above the box"});
    }
  } domain;

  /// The contact law and its keys (contact/laws.hpp); they are read in
  /// [contact] and [material], and a key of another law is refused, naming it.
  struct Contact {
    contact::LawSettings law;  ///< the first law of the registry ("paper") by default

    /// The settings of law L (which the scenario must hold).
    template <class L>
    typename L::Settings& settings() {
      return std::get<typename L::Settings>(law);
    }
    template <class L>
    const typename L::Settings& settings() const {
      return std::get<typename L::Settings>(law);
    }

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.law(s.law,
            {.name = "model",
             .origin = kFromPaper,
             .doc = "the contact law (equations in `docs/contact-laws.md`; its keys below)"});
      v.law_keys(s.law, "contact");
    }
  } contact;

  struct Material {
    double density = 700.0;  ///< kg/m^3
    double friction = 0.5;   ///< Coulomb coefficient mu

    template <class V, class S, class L>
    static void describe(V& v, S& s, L& law) {
      using namespace schema;
      v.key(s.density, {.name = "density",
                        .unit = "kg/m³",
                        .bounds = kPositive,
                        .origin = kFromPaper,
                        .doc = "mass 4/3 π r³ ρ, moment of inertia 2/5 m r²"});
      v.key(s.friction, {.name = "friction",
                         .bounds = kNonNegative,
                         .origin = kFromPaper,
                         .doc = "Coulomb coefficient μ (the paper runs 0.2, 0.5 and 0.8)"});
      v.law_keys(law, "material");
    }
  } material;

  struct Neighbor {
    double skin = 1.0e-3;  ///< m
    double rebalance_imbalance = 1.03;
    BalanceBy rebalance_by = BalanceBy::kTime;

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.key(s.skin, {.name = "skin",
                     .unit = "m",
                     .bounds = kPositive,
                     .origin = kFromDemix,
                     .doc = "Verlet skin: pairs whose surfaces are closer than this are listed; "
                            "the lists are rebuilt when a particle has moved more than half the "
                            "skin (or a particle and a moving body together more than the skin)"});
      v.key(s.rebalance_imbalance,
            {.name = "rebalance_imbalance",
             .bounds = at_least(1.0),
             .origin = kFromDemix,
             .doc = "Under mpirun: at a list rebuild where the largest load of a rank (see "
                    "rebalance_by) exceeds this many times the mean, the subdomains are cut anew "
                    "(Zoltan RCB) to balance the loads (docs/scaling.md); no effect on the "
                    "results, which are the same bits for any decomposition"});
      v.choice(s.rebalance_by,
               {.name = "rebalance_by",
                .origin = kFromDemix,
                .doc = "under mpirun, a rank's load: its compute time per particle, estimated "
                       "over the list rebuilds, times its particles; or its particles"},
               kBalanceBy);
    }
  } neighbor;

  struct ParticleSource {
    std::int64_t count = 1600;
    RadiusDistribution distribution = RadiusDistribution::kUniform;
    double radius_min = 0.005;  ///< m
    double radius_max = 0.015;  ///< m
    std::string file;           ///< CSV of particles (replaces count/radius), resolved path
    PlacementRegion region;     ///< where random placement puts the spheres (none: the box)

    template <class V, class S>
    static void describe(V& v, S& s, const Vec3& domain_size) {
      using namespace schema;
      v.path(s.file, {.name = "file",
                      .used = !s.file.empty(),
                      .default_text = "—",
                      .doc = "a CSV of particles instead of `count` and `radius` (below)"});
      v.rule(!(v.given("file") && s.file.empty()), "file", "must not be empty");
      if (!s.file.empty()) {
        v.rule(!v.given("count") && !v.given("radius"), "file",
               "give either file or count/radius, not both");
        v.rule(!v.given("region"), "file",
               "give either file or region (for random placement), not both");
        v.set(s.count, 0);
        return;
      }
      v.key(s.count, {.name = "count",
                      .bounds = at_least(1),
                      .origin = kFromPaper,
                      .doc = "number of spheres"});
      v.rule(s.count <= 100'000'000, "count", "is too large (limit 1e8)");
      const bool region = v.given("region");
      v.table({.name = "region",
               .used = s.region.kind != PlacementRegion::Kind::kNone,
               .doc = "where the random placement puts the spheres, each wholly inside: `{ box = "
                      "[[x0, y0, z0], [x1, y1, z1]] }` or `{ cylinder = { center, axis, radius, "
                      "length } }`, inside the domain box; none: anywhere in the box (and above "
                      "an open top). Never across a mesh nor inside a closed solid body"},
              [&](auto& t) { describe_region(t, s.region, region, domain_size); });
      if (v.holds_number("radius")) {  // equal spheres
        double r = 0;
        v.key(r, {.name = "radius", .unit = "m", .bounds = kPositive});
        v.set(s.radius_min, r);
        v.set(s.radius_max, r);
        return;
      }
      v.table({.name = "radius", .doc = "the radii: this table, or a number for equal spheres"},
              [&](auto& t) {
                t.choice(s.distribution,
                         {.name = "distribution", .origin = kFromPaper, .doc = "the distribution"},
                         kRadiusDistributions);
                t.key(s.radius_min, {.name = "min",
                                     .unit = "m",
                                     .bounds = kPositive,
                                     .origin = kFromPaper,
                                     .doc = "the smallest radius"});
                t.key(s.radius_max, {.name = "max",
                                     .unit = "m",
                                     .bounds = kPositive,
                                     .origin = kFromPaper,
                                     .doc = "the largest radius, ≥ `min`"});
                t.rule(s.radius_max >= s.radius_min, "max", "must be >= min");
              });
    }
  } particles;

  std::vector<Body> bodies;

  struct Preparation {
    bool settle = false;
    double min_time = 0.5;         ///< s
    double max_time = 5.0;         ///< s
    double kinetic_energy = 1e-7;  ///< J per particle
    double check_interval = 0.05;  ///< s

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.key(s.settle, {.name = "settle",
                       .origin = kFromDemix,
                       .doc = "let the placed particles settle under gravity before t = 0, bodies "
                              "at rest at their t = 0 position"});
      const bool used = s.settle;
      v.key(s.min_time, {.name = "min_time",
                         .unit = "s",
                         .bounds = kNonNegative,
                         .used = used,
                         .origin = kFromDemix,
                         .doc = "of settling at least"});
      v.key(s.max_time, {.name = "max_time",
                         .unit = "s",
                         .bounds = kPositive,
                         .used = used,
                         .origin = kFromDemix,
                         .doc = "at most (if the bed is not at rest by then, the run goes on and "
                                "says so); ≥ `min_time`"});
      v.rule(s.max_time >= s.min_time, "max_time", "must be >= min_time");
      v.key(s.kinetic_energy,
            {.name = "kinetic_energy",
             .unit = "J",
             .bounds = kPositive,
             .used = used,
             .origin = kFromDemix,
             .doc = "per particle: the bed is at rest when the mean kinetic energy falls below "
                    "this (checked every `check_interval` after `min_time`)"});
      v.key(s.check_interval, {.name = "check_interval",
                               .unit = "s",
                               .bounds = kPositive,
                               .used = used,
                               .origin = kFromDemix,
                               .doc = "between checks"});
    }
  } preparation;

  struct Analysis {
    double averaging_radius = 0.03;  ///< R_V of Eq. 4, m
    double field_cell = 0.01;        ///< m
    int histogram_bins = 10;
    int trajectories = 3;
    /// Edge of the Lacey index's sample cells, m; empty = "auto" (about 16
    /// particles per cell: docs/analysis.md, "Lacey index").
    std::optional<double> lacey_cell;
    int lacey_min_particles = 8;  ///< cells with fewer particles are not counted
    bool enabled = true;

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.key(s.enabled, {.name = "enabled",
                        .origin = kFromDemix,
                        .doc = "compute Π, P_B, ⟨y⟩, H_PB, ⟨Y⟩, the velocity fields, trajectories "
                               "and the radius histogram"});
      const bool used = s.enabled;
      v.key(s.averaging_radius,
            {.name = "averaging_radius",
             .unit = "m",
             .bounds = kPositive,
             .used = used,
             .origin = kFromModel,
             .doc = "R_V of Eq. 4, which sets the size of Π and P_B. The paper gives no R_V: "
                    "MODEL.md takes twice the largest radius"});
      v.key(s.field_cell, {.name = "field_cell",
                           .unit = "m",
                           .bounds = kPositive,
                           .used = used,
                           .origin = kFromModel,
                           .doc = "cell of the time-averaged velocity fields"});
      v.key(s.histogram_bins, {.name = "histogram_bins",
                               .bounds = between(1, 100000, false, false),
                               .used = used,
                               .origin = kFromDemix,
                               .doc = "bins of the radius histogram"});
      v.key(s.trajectories,
            {.name = "trajectories",
             .bounds = between(0, 1000, false, false),
             .used = used,
             .origin = kFromPaper,
             .doc = "particles whose paths are recorded (chosen with `simulation.seed`), at most "
                    "the number of particles"});
      v.number_or_auto(
          s.lacey_cell,
          {.name = "lacey_cell",
           .unit = "m",
           .bounds = kPositive,
           .used = used,
           .origin = kFromDemix,
           .doc = "edge of the Lacey index's sample cells, or `\"auto\"`: cubes "
                  "holding about 16 particles of the mean volume at a solid fraction of 0.6 "
                  "(docs/analysis.md)"});
      v.key(s.lacey_min_particles,
            {.name = "lacey_min_particles",
             .bounds = between(1, 1000000, false, false),
             .used = used,
             .origin = kFromDemix,
             .doc = "sample cells holding fewer particles are left out of the Lacey index"});
    }
  } analysis;

  struct Output {
    std::string dir = "out/run";        ///< resolved path
    double sample_interval = 0.05;      ///< s
    std::vector<double> snapshots;      ///< s
    double vtk_interval = 0.0;          ///< s; 0 = none
    double checkpoint_interval = 10.0;  ///< simulated s; 0 = none at intervals

    template <class V, class S>
    static void describe(V& v, S& s) {
      using namespace schema;
      v.path(s.dir, {.name = "dir",
                     .origin = kFromDemix,
                     .doc = "the run folder (`demix run --out` replaces it)"});
      v.rule(!s.dir.empty(), "dir", "must not be empty");
      v.key(s.sample_interval, {.name = "sample_interval",
                                .unit = "s",
                                .bounds = kPositive,
                                .origin = kFromModel,
                                .doc = "between samples (time series and measures)"});
      v.key(s.snapshots, {.name = "snapshots",
                          .unit = "s",
                          .origin = kFromDemix,
                          .doc = "times at which to write `particles_t<time>.csv`"});
      bool non_negative = true;
      for (double t : s.snapshots)
        non_negative = non_negative && t >= 0;
      v.rule(non_negative, "snapshots", "times must be >= 0");
      v.key(s.vtk_interval,
            {.name = "vtk_interval",
             .unit = "s",
             .bounds = kNonNegative,
             .origin = kFromDemix,
             .doc = "between ParaView files, 0 = none: `vtk/particles_<k>.vtu` (radius, id, "
                    "velocity, angular velocity, force), `vtk/bodies_<k>.vtp` (the bodies' "
                    "rectangles and mesh triangles at their pose) and the collection "
                    "`paraview.pvd`, from t = 0 of the production run"});
      v.key(s.checkpoint_interval,
            {.name = "checkpoint_interval",
             .unit = "s",
             .bounds = kNonNegative,
             .origin = kFromDemix,
             .doc = "simulated time between checkpoints (`checkpoint.bin` in the run folder); "
                    "0: none at intervals (see below)"});
    }
  } output;

  /// Every section, in the order they are read and echoed.
  template <class V, class S>
  static void describe(V& v, S& sc) {
    using namespace schema;
    v.table({.name = "simulation"}, [&](auto& t) { Simulation::describe(t, sc.simulation); });
    v.table({.name = "domain"}, [&](auto& t) { Domain::describe(t, sc.domain); });
    v.table({.name = "contact"}, [&](auto& t) { Contact::describe(t, sc.contact); });
    v.table({.name = "material"},
            [&](auto& t) { Material::describe(t, sc.material, sc.contact.law); });
    v.table({.name = "neighbor"}, [&](auto& t) { Neighbor::describe(t, sc.neighbor); });
    v.table({.name = "particles"},
            [&](auto& t) { ParticleSource::describe(t, sc.particles, sc.domain.size); });
    v.tables(sc.bodies,
             TableArray{.key = Key{.name = "body", .doc = "a rigid body"},
                        .not_array = "must be an array of tables: write [[body]]",
                        .not_table = "must be a table"},
             [&](auto& t, auto& b, std::size_t k) { describe_body(t, b, k, sc.bodies); });
    v.table({.name = "preparation"}, [&](auto& t) { Preparation::describe(t, sc.preparation); });
    v.table({.name = "analysis"}, [&](auto& t) { Analysis::describe(t, sc.analysis); });
    v.table({.name = "output"}, [&](auto& t) { Output::describe(t, sc.output); });
  }
};

/// Largest (damping rate x dt) at which a packed bed stays at rest with each
/// integrator. Gear-6's predictor-corrector is stable for x'' = -g x' only
/// up to g dt = 0.163; a particle with several contacts is damped faster than
/// one contact, and a settled 1600-particle bed jitters above about 0.05
/// (measured, docs/contact-laws.md). Velocity Verlet's limit is near 2.
inline constexpr double kGearDampingLimit = 0.04;
inline constexpr double kVerletDampingLimit = 0.5;

using contact::LawValue;

/// Values derived from a scenario: what the run will actually use. Those of
/// the contact law (its parameters, restitution, time scale, damping rate:
/// contact::LawDerived) come from the law's set-up; every field has one unit.
struct Derived : contact::LawDerived {
  contact::ContactLaw law;                ///< the law with its derived parameters
  double reference_radius = 0;            ///< radius of the reference (mean-sized) pair, m
  double damping_limit = 0;               ///< largest damping_rate x dt the integrator takes
  double dt = 0;                          ///< s
  std::uint64_t steps = 0;                ///< production steps
  std::uint64_t sample_every = 1;         ///< steps between samples
  double radius_min = 0, radius_max = 0;  ///< of the actual particles, m
  std::size_t particle_count = 0;
  std::size_t memory_bytes = 0;  ///< estimated peak memory
};

}  // namespace demix
