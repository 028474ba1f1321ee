#include "demix/analysis/paper_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "demix/analysis/csv_output.hpp"

namespace demix {

namespace {

SegregationParams segregation_params(const PaperAnalysisParams& p, std::span<const double> radius) {
  SegregationParams s;
  s.box_x = p.box.x;
  s.box_z = p.box.z;
  s.r_max = p.r_max;
  s.classes = choose_size_classes(radius, p.r_min, p.r_max, p.class_fraction, p.max_species);
  return s;
}

/// The Lacey cells' edge: given, or auto_lacey_cell of the radii (any edge
/// without particles: there is no index then).
double lacey_cell(const PaperAnalysisParams& p, std::span<const double> radius) {
  if (p.lacey_cell > 0.0) return p.lacey_cell;
  return radius.empty() ? std::min({p.box.x, p.box.y, p.box.z}) : auto_lacey_cell(radius);
}

/// The floor of the solid fraction's control volume: the highest top of the
/// bodies wholly below the bed's top, or 0.
double bed_floor(const SampleContext& c, double bed_height) {
  double floor = 0.0;
  for (const auto& h : c.body_heights)
    if (h[1] < bed_height) floor = std::max(floor, h[1]);
  return floor;
}

/// A class in summary.json: its bounds and how many particles it holds.
Json class_json(double lo, double hi, std::size_t count) {
  Json c = Json::object();
  c["r_min"] = lo;
  c["r_max"] = hi;
  c["particles"] = std::uint64_t(count);
  return c;
}

}  // namespace

PaperAnalysis::PaperAnalysis(const PaperAnalysisParams& params, std::span<const std::int64_t> ids,
                             std::span<const double> radius)
    : params_(params),
      particles_(radius.size()),
      distinct_radii_(distinct_radii(radius)),
      lacey_cell_auto_(!(params.lacey_cell > 0.0)),
      mixing_(params.r_v),
      segregation_(segregation_params(params, radius)),
      lacey_(params.box, lacey_cell(params, radius), params.lacey_min_particles) {
  if (!radius.empty()) radius_lo_ = *std::min_element(radius.begin(), radius.end());
  for (const double r : radius) {
    n_small_ += segregation_.is_small(r);
    n_large_ += segregation_.is_large(r);
  }
  n_rest_ = particles_ - n_small_;
  state_.velocity = VelocityFieldAccumulator(params.box, params.velocity_cell);
  state_.trajectories = TrajectoryRecorder(ids, std::min(params.trajectory_count, ids.size()),
                                           params.trajectory_seed);
  state_.histogram = radius_histogram(radius, params.r_min, params.r_max, params.histogram_bins);
}

PaperSample PaperAnalysis::measure(double t, std::span<const Vec3> x, std::span<const Vec3> v,
                                   std::span<const double> radius, const SampleContext& context) {
  PaperSample s;
  s.t = t;
  s.mixing = mixing_.measure(x, v);
  s.segregation = segregation_.measure(x, radius);
  const SizeClasses& c = size_classes();
  const double h = s.segregation.h_pb;
  IndexResult& ix = s.indices;
  ix.lacey = lacey_.measure(x, radius, c);
  ix.com = com_segregation(x, radius, c, h);
  ix.coordination = coordination(x.size(), context.pair_contacts, context.wall_contacts);
  ix.control_volume = bed_control_volume(params_.box, h, bed_floor(context, h), params_.r_max);
  ix.solid_fraction = solid_fraction(x, radius, ix.control_volume);
  if (params_.axis) s.radial = radial_segregation(x, radius, c, *params_.axis);
  return s;
}

PaperSample PaperAnalysis::sample(double t, std::span<const std::int64_t> ids,
                                  std::span<const Vec3> x, std::span<const Vec3> v,
                                  std::span<const double> radius, const SampleContext& context) {
  PaperSample s = measure(t, x, v, radius, context);
  state_.pb.add(t, s.mixing);
  state_.velocity.add(x, v, radius);
  state_.trajectories.record(t, ids, x);
  IndexCounts& n = state_.counts;
  ++n.samples;
  n.lacey_nan += std::isnan(s.indices.lacey.m);
  n.phi_nan += std::isnan(s.indices.solid_fraction);
  return s;
}

Json PaperAnalysis::undefined_json() const {
  // Each measure that is NaN in every row of timeseries.csv, with the reason.
  const SizeClasses& c = size_classes();
  Json undefined = Json::object();
  const auto set = [&](std::initializer_list<const char*> columns, const std::string& why) {
    for (const char* col : columns)
      if (!undefined.find(col)) undefined[col] = why;
  };
  if (!c.defined()) {
    const std::string why =
        particles_ == 0
            ? std::string("no particles")
            : fmt::format("one radius ({:g} m): no small or large particles", radius_lo_);
    set({"y_small", "Y_small", "y_large", "Y_large", "M_lacey", "S_y", "S_com"}, why);
    return with_radial(std::move(undefined));
  }
  const auto empty = [](const char* cls, double lo, double hi) {
    return fmt::format("no particle has a radius in the {} class [{:g}, {:g}] m", cls, lo, hi);
  };
  if (n_small_ == 0)
    set({"y_small", "Y_small", "M_lacey", "S_y", "S_com"},
        empty("small", c.small_min, c.small_max));
  if (n_large_ == 0)
    set({"y_large", "Y_large", "S_y", "S_com"}, empty("large", c.large_min, c.large_max));
  if (n_rest_ == 0) set({"M_lacey"}, "every particle is small: nothing to mix them with");
  return with_radial(std::move(undefined));
}

Json PaperAnalysis::with_radial(Json undefined) const {
  // The radial measure's classes are undefined when the vertical ones are.
  if (!params_.axis) return undefined;
  for (const auto& [from, to] : {std::pair{"y_small", "r_axis_small"}, {"y_large", "r_axis_large"}})
    if (const Json* why = undefined.find(from)) {
      Json copy = *why;  // (inserting may move what `why` points to)
      undefined[to] = std::move(copy);
    }
  return undefined;
}

Json PaperAnalysis::notes_json(const Json& undefined) const {
  Json notes = Json::array();
  const RadiusHistogram& h = state_.histogram;
  if (h.counts.size() < params_.histogram_bins)
    notes.push_back(fmt::format("radius_histogram.csv: one radius, a single bin [{:g}, {:g}] m",
                                h.r_min, h.r_max));
  const std::size_t followed = state_.trajectories.chosen.size();
  if (followed < params_.trajectory_count)
    notes.push_back(fmt::format(
        "trajectories.csv: {} particle(s) followed of the {} requested (the run has {})", followed,
        params_.trajectory_count, particles_));
  // Indices that exist for these particles but were NaN in some samples.
  const IndexCounts& n = state_.counts;
  if (n.lacey_nan > 0 && !undefined.find("M_lacey"))
    notes.push_back(fmt::format(
        "M_lacey: NaN in {} of {} samples (fewer than two cells with at least {} particles, or "
        "the cells counted held no small particle or only small ones)",
        n.lacey_nan, n.samples, lacey_.min_particles()));
  if (n.phi_nan > 0)
    notes.push_back(fmt::format(
        "phi_bed: NaN in {} of {} samples (the control volume was empty: the bed was thinner "
        "than two boundary layers of {:g} m above the bodies in it)",
        n.phi_nan, n.samples, params_.r_max));
  return notes;
}

Json PaperAnalysis::indices_json() const {
  Json lacey = Json::object();
  const Vec3& h = lacey_.cell_size();
  const auto& n = lacey_.cells();
  lacey["cell_rule"] = lacey_cell_auto_ ? "auto" : "given";
  lacey["cell"] = h;
  lacey["cells"] =
      Json::Array{Json(std::uint64_t(n[0])), Json(std::uint64_t(n[1])), Json(std::uint64_t(n[2]))};
  lacey["min_particles"] = std::uint64_t(lacey_.min_particles());
  Json phi = Json::object();
  phi["boundary_layer"] = params_.r_max;
  Json j = Json::object();
  j["lacey"] = lacey;
  j["solid_fraction"] = phi;
  return j;
}

Json PaperAnalysis::report() const {
  const SizeClasses& c = size_classes();
  Json classes = Json::object();
  classes["rule"] = std::string(c.rule_name());
  classes["distinct_radii"] = std::uint64_t(distinct_radii_);
  classes["small"] = c.defined() ? class_json(c.small_min, c.small_max, n_small_) : Json();
  classes["large"] = c.defined() ? class_json(c.large_min, c.large_max, n_large_) : Json();
  const Json undefined = undefined_json();
  Json r = Json::object();
  r["size_classes"] = classes;
  r["undefined"] = undefined;
  r["notes"] = notes_json(undefined);
  r["indices"] = indices_json();
  return r;
}

void PaperAnalysis::write_files(const std::filesystem::path& dir) const {
  write_velocity_fields_csv(state_.velocity, dir);
  write_trajectories_csv(state_.trajectories, dir / "trajectories.csv");
  write_radius_histogram_csv(state_.histogram, dir / "radius_histogram.csv");
}

}  // namespace demix
