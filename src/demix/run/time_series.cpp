#include "demix/run/time_series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace demix {

namespace {

constexpr const char* kStateColumns = "kinetic_energy,rotational_energy,contacts";
constexpr const char* kMeasureColumns =
    ",Pi_x,Pi_y,Pi_z,Pi,y_small,y_large,y_all,H_PB,Y_small,Y_large,Y_all"
    ",M_lacey,S_y,S_com,Z_pp,Z_pw,phi_bed";
/// With an axis (a rotating body): the radial segregation measure.
constexpr const char* kRadialColumns = ",r_axis_small,r_axis_large,r_axis_all";

/// A moving body's column: its rotation angle (rad) if it rotates, else its
/// displacement along its direction (m).
std::string body_column(const WallSet& walls, int b) {
  const Body& body = walls.bodies()[std::size_t(b)];
  return fmt::format(",{}_{}", body.name, walls.body_rotates(b) ? "angle" : "displacement");
}

}  // namespace

Sampler::Sampler(const WallSet& walls, PaperAnalysis* analysis) : analysis_(analysis) {
  for (std::size_t b = 0; b < walls.bodies().size(); ++b)
    if (walls.bodies()[b].motion.type != Motion::Type::kStatic) moving_.push_back(int(b));
}

std::string Sampler::header(const WallSet& walls) const {
  std::string h = fmt::format("t,{},max_relative_overlap", kStateColumns);
  for (int b : moving_)
    h += body_column(walls, b);
  return h + measure_header() + "\n";
}

std::string Sampler::phase_header(const WallSet& walls) const {
  std::string h = fmt::format("period,t,{}", kStateColumns);
  for (int b : moving_)
    h += body_column(walls, b);
  return h + measure_header() + "\n";
}

std::string Sampler::measure_header() const {
  if (!analysis_) return "";
  return std::string(kMeasureColumns) + (analysis_->params().axis ? kRadialColumns : "");
}

std::string Sampler::state_columns(const Simulation& sim) const {
  const Particles& p = sim.particles();
  return fmt::format("{:.17g},{:.17g},{}", p.kinetic_energy(), p.rotational_energy(),
                     sim.last_forces().contacts());
}

std::string Sampler::body_columns(const Simulation& sim) const {
  std::string r;
  const WallSet& walls = sim.walls();
  for (int b : moving_) {
    const Body& body = walls.bodies()[std::size_t(b)];
    r += fmt::format(",{:.17g}", walls.body_rotates(b)
                                     ? walls.body_angle(b)
                                     : dot(walls.body_offset(b), body.motion.direction));
  }
  return r;
}

std::string Sampler::measure_columns(const PaperSample& s) const {
  const auto& m = s.mixing;
  const auto& g = s.segregation;
  const auto& x = s.indices;
  std::string r = fmt::format(
      ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}",
      m.pi_x, m.pi_y, m.pi_z, m.pi, g.y_small, g.y_large, g.y_all, g.h_pb, g.Y_small, g.Y_large,
      g.Y_all);
  r += fmt::format(",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", x.lacey.m, x.com.s_y,
                   x.com.s_com, x.coordination.pp, x.coordination.pw, x.solid_fraction);
  if (analysis_->params().axis)
    r +=
        fmt::format(",{:.17g},{:.17g},{:.17g}", s.radial.r_small, s.radial.r_large, s.radial.r_all);
  return r;
}

SampleContext Sampler::context(const Simulation& sim) const {
  SampleContext c;
  const ForceStats& f = sim.last_forces();
  c.pair_contacts = f.pair_contacts;
  c.wall_contacts = f.wall_contacts;
  const WallSet& walls = sim.walls();
  for (std::size_t b = 0; b < walls.bodies().size(); ++b) {
    const Vec3 offset = walls.body_offset(int(b));
    double lo = INFINITY, hi = -INFINITY;
    for (const Rectangle& r : walls.bodies()[b].rectangles)
      for (const Vec3& corner : {r.origin, r.origin + r.u, r.origin + r.v, r.origin + r.u + r.v}) {
        lo = std::min(lo, corner.y + offset.y);
        hi = std::max(hi, corner.y + offset.y);
      }
    if (lo <= hi) c.body_heights.push_back({lo, hi});
  }
  return c;
}

std::string Sampler::row(const Simulation& sim, double max_overlap) {
  std::string r = fmt::format("{:.12g},{},{:.17g}", sim.time(), state_columns(sim), max_overlap);
  r += body_columns(sim);
  if (analysis_) {
    const Particles& p = sim.particles();
    r += measure_columns(analysis_->sample(sim.time(), p.id, p.x, p.v, p.radius, context(sim)));
  }
  return r + "\n";
}

std::string Sampler::phase_row(const Simulation& sim, std::uint64_t k) {
  std::string r = fmt::format("{},{:.12g},{}", k, sim.time(), state_columns(sim));
  r += body_columns(sim);
  if (analysis_) {
    const Particles& p = sim.particles();
    r += measure_columns(analysis_->measure(sim.time(), p.x, p.v, p.radius, context(sim)));
  }
  return r + "\n";
}

PaperAnalysisParams analysis_params(const Scenario& sc, const Derived& d) {
  PaperAnalysisParams a;
  a.box = sc.domain.size;
  const bool from_file = !sc.particles.file.empty();
  a.r_min = from_file ? d.radius_min : sc.particles.radius_min;
  a.r_max = from_file ? d.radius_max : sc.particles.radius_max;
  a.r_v = sc.analysis.averaging_radius;
  a.velocity_cell = sc.analysis.field_cell;
  a.trajectory_count = std::size_t(sc.analysis.trajectories);
  a.trajectory_seed = sc.simulation.seed;
  a.histogram_bins = std::size_t(sc.analysis.histogram_bins);
  a.lacey_cell = sc.analysis.lacey_cell.value_or(0.0);
  a.lacey_min_particles = std::size_t(sc.analysis.lacey_min_particles);
  for (const Body& b : sc.bodies)
    if (b.motion.type == Motion::Type::kRotate) {
      a.axis = Axis{b.motion.center, b.motion.axis};
      break;
    }
  return a;
}

std::vector<std::uint64_t> phase_locked_steps(const PhaseLock& lock, const Derived& d,
                                              double duration) {
  std::vector<std::uint64_t> steps;
  for (const double t : phase_locked_times(lock, duration)) {
    const auto k = std::uint64_t(std::llround(t / d.dt));
    if (k <= d.steps && (steps.empty() || k > steps.back())) steps.push_back(k);
  }
  return steps;
}

}  // namespace demix
