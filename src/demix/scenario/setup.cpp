#include "demix/scenario/setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "demix/core/error.hpp"
#include "demix/core/rng.hpp"
#include "demix/engine/force_workspace.hpp"
#include "demix/geometry/mesh_grid.hpp"
#include "demix/geometry/mesh_solid.hpp"
#include "demix/io/particle_csv.hpp"
#include "demix/scenario/step_calibration.hpp"

namespace demix {

std::vector<Plane> box_planes(const Scenario& sc) {
  const Vec3 L = sc.domain.size;
  const Plane faces[6] = {
      {{0, 0, 0}, {1, 0, 0}},    {{L.x, 0, 0}, {-1, 0, 0}}, {{0, 0, 0}, {0, 1, 0}},
      {{0, L.y, 0}, {0, -1, 0}}, {{0, 0, 0}, {0, 0, 1}},    {{0, 0, L.z}, {0, 0, -1}},
  };
  std::vector<Plane> planes;
  for (int f = 0; f < 6; ++f)
    if (sc.domain.walls[f]) planes.push_back(faces[f]);
  return planes;
}

WallSet make_walls(const Scenario& sc) {
  return WallSet(box_planes(sc), sc.bodies);
}

namespace {

/// Axis-aligned box, m.
struct Aabb {
  Vec3 lo, hi;
  bool overlaps_sphere(const Vec3& c, double r) const {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double v = std::clamp(c[k], lo[k], hi[k]) - c[k];
      d2 += v * v;
    }
    return d2 < r * r;
  }
};

Aabb body_box(const Body& b) {
  Aabb box{b.rectangles[0].origin, b.rectangles[0].origin};
  for (const Rectangle& r : b.rectangles)
    for (const Vec3& c : {r.origin, r.origin + r.u, r.origin + r.v, r.origin + r.u + r.v})
      for (int k = 0; k < 3; ++k)
        box.lo[k] = std::min(box.lo[k], c[k]), box.hi[k] = std::max(box.hi[k], c[k]);
  return box;
}

/// The radii of a distribution, drawn in id order (seeded).
std::vector<double> draw_radii(const Scenario& sc) {
  const auto& ps = sc.particles;
  Rng rng(sc.simulation.seed);
  std::vector<double> radii(std::size_t(ps.count));
  for (double& r : radii)
    r = ps.radius_min == ps.radius_max ? ps.radius_min : rng.uniform(ps.radius_min, ps.radius_max);
  const Vec3 L = sc.domain.size;
  if (2.0 * ps.radius_max > std::min(L.x, L.z))
    throw InputError(
        fmt::format("{}: particles.radius: the largest sphere ({} m) does not fit in the box",
                    sc.file, ps.radius_max));
  return radii;
}

/// Height to place in: enough for a loose random packing (solid fraction
/// 0.25, well below random sequential addition's limit), at least the box;
/// the box's height if its top is closed.
double placement_top(const Scenario& sc, const std::vector<double>& radii) {
  const Vec3 L = sc.domain.size;
  if (sc.domain.walls[3]) return L.y;
  double solid = 0.0;
  for (double r : radii)
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return std::max(L.y, solid / (0.25 * L.x * L.z) + 2.0 * sc.particles.radius_max);
}

/// The spheres placed so far, in a hash grid of cells of the largest
/// diameter, and the bodies' bounding boxes they must stay out of.
class PlacementGrid {
 public:
  PlacementGrid(const Scenario& sc, const std::vector<double>& radii)
      : radii_(radii), cell_(2.0 * sc.particles.radius_max) {
    for (const Body& b : sc.bodies) {
      if (!b.shape) {
        bodies_.push_back(body_box(b));
        continue;
      }
      const MeshClosure closure = mesh_closure(b.shape->mesh);
      meshes_.push_back({&b.shape->mesh, b.motion.pose(0.0), MeshGrid(b.shape->mesh, cell_),
                         closure == MeshClosure::kSolid, closure == MeshClosure::kContainer});
    }
    positions.reserve(radii.size());
  }

  /// Whether a sphere of radius r at c overlaps no body and no placed sphere:
  /// it touches no rectangle body's bounding box and no mesh triangle, lies
  /// outside every closed solid mesh and inside every closed container.
  bool fits(const Vec3& c, double r) const {
    for (const Aabb& b : bodies_)
      if (b.overlaps_sphere(c, r)) return false;
    for (const MeshObstacle& m : meshes_) {
      const Vec3 q = m.pose.to_body(c);
      near_.clear();
      m.grid.query(*m.mesh, q, r, near_, scratch_);
      if (!near_.empty()) return false;
      if (!m.solid && !m.container) continue;
      const double w = std::abs(winding_number(*m.mesh, q));
      if (m.solid ? w > 0.5 : w < 0.5) return false;
    }
    const int cx = cell(c.x), cy = cell(c.y), cz = cell(c.z);
    for (int a = cx - 1; a <= cx + 1; ++a)
      for (int b = cy - 1; b <= cy + 1; ++b)
        for (int d = cz - 1; d <= cz + 1; ++d) {
          auto it = grid_.find(key(a, b, d));
          if (it == grid_.end()) continue;
          for (std::uint32_t j : it->second) {
            const double rs = r + radii_[j];
            if (norm2(c - positions[j]) < rs * rs) return false;
          }
        }
    return true;
  }

  /// Places the next sphere (in id order) at c.
  void add(const Vec3& c) {
    grid_[key(cell(c.x), cell(c.y), cell(c.z))].push_back(std::uint32_t(positions.size()));
    positions.push_back(c);
  }

  std::vector<Vec3> positions;  ///< m, in id order

 private:
  int cell(double x) const { return int(std::floor(x / cell_)); }
  static std::int64_t key(int cx, int cy, int cz) {
    return (std::int64_t(cx) * 1000003 + cy) * 1000003 + cz;
  }

  /// A mesh body at its pose at t = 0, binned for the placement's queries.
  struct MeshObstacle {
    const TriangleMesh* mesh;
    Pose pose;
    MeshGrid grid;
    bool solid, container;
  };

  const std::vector<double>& radii_;
  double cell_;
  std::vector<Aabb> bodies_;
  std::vector<MeshObstacle> meshes_;
  mutable std::vector<std::uint32_t> near_, scratch_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid_;
};

/// Where sphere centres are drawn: the box [r, L - r] in x and z and
/// [r, top - r] in y, or the region's bounds shrunk by r.
std::array<Vec3, 2> draw_box(const Scenario& sc, double r, double top) {
  const PlacementRegion& region = sc.particles.region;
  if (region.kind == PlacementRegion::Kind::kNone)
    return {Vec3{r, r, r}, Vec3{sc.domain.size.x - r, top - r, sc.domain.size.z - r}};
  std::array<Vec3, 2> b = region.bounds();
  b[0] += Vec3{r, r, r};
  b[1] -= Vec3{r, r, r};
  return b;
}

/// Places sphere i of radius r at the first random position that fits (in
/// particles.region, if given). After 2000 misses the column grows by 10 %
/// (an open top, no region: the loose particles need more room); a closed
/// box or a region that cannot hold them is refused.
void place_one(const Scenario& sc, PlacementGrid& grid, std::size_t i, double r, Rng& rng,
               double& top) {
  const PlacementRegion& region = sc.particles.region;
  const bool in_region = region.kind != PlacementRegion::Kind::kNone;
  for (int attempts = 0;;) {
    const std::array<Vec3, 2> b = draw_box(sc, r, top);
    const Vec3 c{rng.uniform(b[0].x, b[1].x), rng.uniform(b[0].y, b[1].y),
                 rng.uniform(b[0].z, b[1].z)};
    if (region.holds_sphere(c, r) && grid.fits(c, r)) {
      grid.add(c);
      return;
    }
    if (++attempts < 2000) continue;
    if (in_region)
      throw InputError(fmt::format(
          "{}: particles.count: cannot place {} particles in particles.region (placed {}); "
          "enlarge the region or place fewer particles",
          sc.file, sc.particles.count, i));
    if (sc.domain.walls[3])
      throw InputError(fmt::format(
          "{}: particles.count: cannot place {} particles in the closed box (placed {}); "
          "open the top (remove \"y+\" from domain.walls) or enlarge domain.size",
          sc.file, sc.particles.count, i));
    top *= 1.1;
    attempts = 0;
  }
}

/// Random sequential placement without overlap.
Particles place_random(const Scenario& sc) {
  const std::vector<double> radii = draw_radii(sc);
  double top = placement_top(sc, radii);
  PlacementGrid grid(sc, radii);
  Rng rng(sc.simulation.seed ^ 0x5bd1e9955bd1e995ULL);
  for (std::size_t i = 0; i < radii.size(); ++i)
    place_one(sc, grid, i, radii[i], rng, top);
  Particles p;
  for (std::size_t i = 0; i < radii.size(); ++i)
    p.add(std::int64_t(i + 1), radii[i], sc.material.density, grid.positions[i]);
  return p;
}

/// Checks particles read from a file against the walls and each other.
void check_particles(const Scenario& sc, const Particles& p) {
  const std::string& file = sc.particles.file;
  const Vec3 L = sc.domain.size;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    for (int axis = 0; axis < 3; ++axis) {
      const double c = p.x[i][axis];
      const char name = "xyz"[axis];
      // Beyond an open face a particle may start anywhere sensible, but not
      // so far that the extent of the bed overflows (1e308 m).
      if (std::abs(c - 0.5 * L[axis]) > 1e3 * L[axis])
        throw InputError(fmt::format(
            "{}: particle {} is too far from the box ({} = {} m; centres must lie within 1000 "
            "box sizes of it)",
            file, p.id[i], name, c));
      const double gaps[2] = {c, L[axis] - c};
      for (int side = 0; side < 2; ++side) {
        if (!sc.domain.walls[2 * axis + side]) continue;
        if (gaps[side] < 0.0)
          throw InputError(
              fmt::format("{}: particle {} is outside the box ({} = {} m, box [0, {}] m)", file,
                          p.id[i], name, c, L[axis]));
        if (r - gaps[side] > 0.05 * r)
          throw InputError(
              fmt::format("{}: particle {} overlaps the {}{} wall by {:.3g} % of its radius "
                          "(limit 5 %)",
                          file, p.id[i], name, side ? '+' : '-', 100.0 * (r - gaps[side]) / r));
      }
    }
  }
  // Pair overlaps with a neighbour search on a copy (no skin).
  Particles copy = p;
  NeighborSearch nb(0.0);
  nb.rebuild(copy, WallSet{});
  for (std::uint32_t i = 0; i < copy.size(); ++i)
    for (std::uint32_t e = nb.pairs.row_start[i]; e < nb.pairs.row_start[i + 1]; ++e) {
      const std::uint32_t j = nb.pairs.partner[e];
      const double h = copy.radius[i] + copy.radius[j] - norm(copy.x[i] - copy.x[j]);
      const double rmin = std::min(copy.radius[i], copy.radius[j]);
      if (h > 0.05 * rmin)
        throw InputError(
            fmt::format("{}: particles {} and {} overlap by {:.3g} % of the smaller radius "
                        "(limit 5 %)",
                        file, std::min(copy.id[i], copy.id[j]), std::max(copy.id[i], copy.id[j]),
                        100.0 * h / rmin));
    }
}

/// Every mass and moment of inertia a positive, finite number: a radius so
/// small (or large) that m = 4/3 pi r^3 rho or I = 2/5 m r^2 under- or
/// overflows would give infinite accelerations, not an error.
void check_masses(const Scenario& sc, const Particles& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool ok = std::isnormal(p.mass[i]) && std::isnormal(p.inv_mass[i]) &&
                    std::isnormal(p.inv_inertia[i]) && std::isnormal(1.0 / p.inv_inertia[i]);
    if (ok) continue;
    const std::string what = fmt::format(
        "radius {} m and density {} kg/m^3 give a mass of {} kg and a moment of inertia of {} "
        "kg m^2, out of the range of numbers",
        p.radius[i], sc.material.density, p.mass[i], 1.0 / p.inv_inertia[i]);
    if (sc.particles.file.empty())
      throw InputError(fmt::format("{}: particles.radius: {}", sc.file, what));
    throw InputError(fmt::format("{}: particle {}: {}", sc.particles.file, p.id[i], what));
  }
}

/// The arrays at their size: grown one particle at a time they hold up to
/// twice as much (75 bytes a particle on average). One array is copied at a
/// time.
Particles fitted(Particles p) {
  p.for_each_field([](std::string_view, auto& v) { v.shrink_to_fit(); });
  return p;
}

}  // namespace

Particles make_particles(const Scenario& sc) {
  if (sc.particles.file.empty()) {
    // The extreme radii first: placement divides by them.
    Particles extremes;
    for (double r : {sc.particles.radius_min, sc.particles.radius_max})
      extremes.add(0, r, sc.material.density, {});
    check_masses(sc, extremes);
    const Vec3 L = sc.domain.size;
    if (std::max({L.x, L.y, L.z}) / (2.0 * sc.particles.radius_max) > 1e9)
      throw InputError(fmt::format(
          "{}: particles.radius: the box is more than 1e9 particle diameters wide ({} m for "
          "spheres of {} m)",
          sc.file, std::max({L.x, L.y, L.z}), sc.particles.radius_max));
    return fitted(place_random(sc));
  }
  Particles p = fitted(read_particle_csv(sc.particles.file, sc.material.density));
  check_masses(sc, p);
  check_particles(sc, p);
  return p;
}

namespace {

/// The particles' size range, and the reference (mean-sized) pair for the
/// restitution: the middle of the size range of a distribution, or the mean
/// radius of a given packing.
void measure_sizes(const Scenario& sc, const Particles& p, Derived& d) {
  d.particle_count = p.size();
  d.radius_min = *std::min_element(p.radius.begin(), p.radius.end());
  d.radius_max = *std::max_element(p.radius.begin(), p.radius.end());
  if (sc.particles.file.empty()) {
    d.reference_radius = 0.5 * (sc.particles.radius_min + sc.particles.radius_max);
  } else {
    double sum = 0.0;
    for (double r : p.radius)
      sum += r;
    d.reference_radius = sum / double(p.size());
  }
}

/// How the run's integrator samples the forces, for the laws' edge
/// corrections (contact/step_edges.hpp).
contact::StepSampling step_sampling(const Scenario& sc) {
  return sc.simulation.integrator == IntegratorKind::kVerlet ? contact::StepSampling::kKickDrift
                                                             : contact::StepSampling::kPredicted;
}

/// The contact law with its parameters, restitution, time scale and damping
/// rate (the law's own set-up, contact/laws.hpp), its edge corrections those
/// of the run's integrator.
void set_up_contact_law(const Scenario& sc, Derived& d) {
  const contact::LawContext context{.file = sc.file,
                                    .density = sc.material.density,
                                    .friction = sc.material.friction,
                                    .radius_min = d.radius_min,
                                    .reference_radius = d.reference_radius,
                                    .sampling = step_sampling(sc)};
  d.law = contact::set_up_law(sc.contact.law, context, d);
}

/// The time step: the scenario's, refused if it is too large for the damping
/// or the time scale (unless forced), or "auto".
void choose_dt(const Scenario& sc, Derived& d) {
  // Damping is a velocity-dependent force, integrated explicitly: the
  // largest damping rate of a contact times dt must stay inside the
  // integrator's stability region, with a margin for the several contacts of
  // a particle in a packed bed (measured: a bed at rest jitters above it).
  const bool gear = sc.simulation.integrator == IntegratorKind::kGear6;
  d.damping_limit = gear ? kGearDampingLimit : kVerletDampingLimit;
  const double stable_dt = d.damping_rate > 0 ? d.damping_limit / d.damping_rate : INFINITY;
  if (!sc.simulation.dt) {
    // time_scale / auto_steps (t_c / 20), rounded down so that the sample
    // interval is a whole number of steps: samples then fall on multiples of
    // the interval (the bar's period of 20 s is exactly 400 samples of
    // 0.05 s). Smaller if the damping needs it.
    const double interval = sc.output.sample_interval;
    d.dt = interval / std::ceil(interval / std::min(d.time_scale / d.auto_steps, stable_dt) - 1e-9);
    return;
  }
  d.dt = *sc.simulation.dt;
  if (sc.simulation.force_dt) return;
  if (d.dt > stable_dt)
    throw InputError(fmt::format(
        "{}: simulation.dt: {:.4g} s is too large for the damping: the fastest damping rate of a "
        "contact is {:.4g} 1/s (its normal damping, or 3.5 times its tangential one: "
        "docs/contact-laws.md), and {} is stable in a packed bed only for rate x dt <= {:g}, "
        "i.e. dt <= {:.4g} s. Use dt = \"auto\", {}, or set simulation.force_dt = true",
        sc.file, d.dt, d.damping_rate, integrator_name(sc.simulation.integrator), d.damping_limit,
        stable_dt, d.damping_remedy));
  const double coarsest = d.time_scale / d.min_steps;
  if (d.dt > coarsest)
    throw InputError(fmt::format(
        "{}: simulation.dt: {:.4g} s is above {}/{:g} = {:.4g} s ({} = {:.4g} s, {}): a "
        "collision would take too few steps and be resolved wrongly. Use dt = \"auto\" "
        "({}/{:g}) or set simulation.force_dt = true",
        sc.file, d.dt, d.time_scale_name, d.min_steps, coarsest, d.time_scale_name, d.time_scale,
        d.time_scale_what, d.time_scale_name, d.auto_steps));
}

/// The production steps and the steps between samples. Numbers out of range
/// (a radius or a stiffness so extreme that the time scale underflows, a dt
/// of 1e-300 s) stop here, not as a run of 1e300 steps.
void count_steps(const Scenario& sc, Derived& d) {
  if (!(std::isfinite(d.damping_rate) && d.time_scale > 0.0 && std::isfinite(d.time_scale) &&
        d.dt > 0.0 && std::isfinite(d.dt)))
    throw InputError(fmt::format(
        "{}: the contact parameters are out of range ({} = {:.3g} s, damping rate {:.3g} 1/s, dt "
        "= {:.3g} s): check material.youngs_modulus, material.density, the damping and the radii",
        sc.file, d.time_scale_name, d.time_scale, d.damping_rate, d.dt));
  constexpr double kMaxSteps = 1e12;
  const std::pair<const char*, double> spans[] = {
      {"simulation.duration", sc.simulation.duration},
      {"output.sample_interval", sc.output.sample_interval},
      {"preparation.max_time", sc.preparation.settle ? sc.preparation.max_time : 0.0},
      {"preparation.check_interval", sc.preparation.settle ? sc.preparation.check_interval : 0.0}};
  for (const auto& [key, span] : spans)
    if (span / d.dt > kMaxSteps)
      throw InputError(
          fmt::format("{}: {}: {:g} s is {:.3g} steps of dt = {:.4g} s; the limit is "
                      "{:g} steps",
                      sc.file, key, span, span / d.dt, d.dt, kMaxSteps));
  d.sample_every =
      std::max<std::uint64_t>(1, std::uint64_t(std::llround(sc.output.sample_interval / d.dt)));
  d.steps = std::uint64_t(std::llround(sc.simulation.duration / d.dt));
  if (std::abs(double(d.steps) * d.dt - sc.simulation.duration) > 1e-9 * sc.simulation.duration)
    d.steps = std::uint64_t(std::ceil(sc.simulation.duration / d.dt));
}

/// The whole process's peak resident memory, as bench/run-memory measures
/// it (max RSS of `demix run` on a packed bed: 15.4 MB at 1 600 spheres,
/// 831 bytes a sphere more at 160 000), in the named parts that heaptrack
/// finds at the peak (bench/README.md, "Memory"), bytes per sphere:
/// the particle fields (id, 4 doubles, 5 vectors; Gear-6's 8 derivative
/// vectors); the lists (reference positions, row offsets, the cell sort,
/// wall entries, and per pair entry its partner, spring, transposed entry
/// and row: 36); the force pass (a reaction slot and its index per pair
/// entry: 52, and the particle records of the AVX-512 kernels); the paper's
/// measures (Π's cell order, V_i and counts: 36, and 4 per cell of its grid;
/// the velocity fields: 72 per cell of their three planes, a function of
/// the box, not of the count). A packed bed has 2.3 entries per sphere
/// without skin; the skin s adds the shell of width s around the mean
/// radius: 2.3 (1 + s / 2 r)^3 (2.8 for the paper's 1 mm, 3.4 for 3 mm).
/// A rebuild's spare arrays (40) are held only while the force pass's
/// buffers are freed, so they are not part of the peak. The program, its
/// libraries and the first pages of its heap take 14 MB.
void estimate_memory(const Scenario& sc, const Particles& p, Derived& d) {
  const bool gear = sc.simulation.integrator == IntegratorKind::kGear6;
  const double n = double(p.size());
  double mean_r = 0.0;
  for (double r : p.radius)
    mean_r += r / n;
  const double entries = 2.3 * std::pow(1.0 + sc.neighbor.skin / (2.0 * mean_r), 3);
  const double fields = 8 + 4 * 8 + 5 * 24 + (gear ? 8 * 24 : 0);
  const double lists = 24 + 8 + 12 + 14 + entries * 36;
  const double force_pass = entries * 52 + double(ForceWorkspace::record_bytes_per_particle());
  double analysis_bytes = 0.0;
  if (sc.analysis.enabled) {
    const Vec3& box = sc.domain.size;
    const auto cells = [&](int k, double edge) { return std::max(1.0, std::ceil(box[k] / edge)); };
    const double c = sc.analysis.field_cell;
    const double plane_cells =
        cells(0, c) * cells(1, c) + cells(0, c) * cells(2, c) + cells(1, c) * cells(2, c);
    const double rv = sc.analysis.averaging_radius;
    const double meter_cells = std::min(4.0 * n + 64.0, cells(0, rv) * cells(1, rv) * cells(2, rv));
    analysis_bytes = 36.0 * n + 4.0 * meter_cells + 72.0 * plane_cells;
  }
  d.memory_bytes =
      std::size_t(n * (fields + lists + force_pass) + analysis_bytes) + (std::size_t(14) << 20);
}

/// What the paper's measures need of the scenario and its particles
/// (analysis/), refused here so that validate refuses it as run would.
void check_analysis(const Scenario& sc) {
  const auto& a = sc.analysis;
  if (!a.enabled) return;
  // More trajectories than particles is no error: all of them are followed
  // (summary.json's analysis notes it; docs/analysis.md).
  // The velocity fields' grid (VelocityFieldAccumulator): at most 1e6 cells
  // along an axis of the box.
  for (int k = 0; k < 3; ++k)
    if (std::ceil(sc.domain.size[k] / a.field_cell - 1e-9) > 1e6)
      throw InputError(fmt::format(
          "{}: analysis.field_cell: {:g} m cuts the box ({:g} m along {}) into more than 1e6 "
          "cells along an axis",
          sc.file, a.field_cell, sc.domain.size[k], "xyz"[k]));
}

}  // namespace

Derived derive(const Scenario& sc, const Particles& p) {
  Derived d;
  measure_sizes(sc, p, d);
  set_up_contact_law(sc, d);
  choose_dt(sc, d);
  count_steps(sc, d);
  calibrate_for_step(sc, d);  // the normal damping for this integrator and dt
  estimate_memory(sc, p, d);
  return d;
}

Prepared prepare(const Scenario& sc) {
  Prepared out{make_particles(sc), {}};
  out.derived = derive(sc, out.particles);
  check_analysis(sc);
  return out;
}

contact::ContactLaw make_law(const Scenario&, const Derived& d) {
  return d.law;
}

SimulationConfig make_config(const Scenario& sc, const Derived& d) {
  SimulationConfig c;
  c.dt = d.dt;
  c.gravity = sc.simulation.gravity;
  c.integrator = sc.simulation.integrator;
  c.skin = sc.neighbor.skin;
  c.law = make_law(sc, d);
  return c;
}

}  // namespace demix
