#include "demix/analysis/paper_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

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
      mixing_(params.r_v),
      segregation_(segregation_params(params, radius)) {
  if (!radius.empty()) radius_lo_ = *std::min_element(radius.begin(), radius.end());
  for (const double r : radius) {
    n_small_ += segregation_.is_small(r);
    n_large_ += segregation_.is_large(r);
  }
  state_.velocity = VelocityFieldAccumulator(params.box, params.velocity_cell);
  state_.trajectories = TrajectoryRecorder(ids, std::min(params.trajectory_count, ids.size()),
                                           params.trajectory_seed);
  state_.histogram = radius_histogram(radius, params.r_min, params.r_max, params.histogram_bins);
}

PaperSample PaperAnalysis::sample(double t, std::span<const std::int64_t> ids,
                                  std::span<const Vec3> x, std::span<const Vec3> v,
                                  std::span<const double> radius) {
  PaperSample s;
  s.t = t;
  s.mixing = mixing_.measure(x, v);
  s.segregation = segregation_.measure(x, radius);
  state_.pb.add(t, s.mixing);
  state_.velocity.add(x, v);
  state_.trajectories.record(t, ids, x);
  return s;
}

Json PaperAnalysis::report() const {
  const SizeClasses& c = size_classes();
  Json classes = Json::object();
  classes["rule"] = std::string(c.rule_name());
  classes["distinct_radii"] = std::uint64_t(distinct_radii_);
  classes["small"] = c.defined() ? class_json(c.small_min, c.small_max, n_small_) : Json();
  classes["large"] = c.defined() ? class_json(c.large_min, c.large_max, n_large_) : Json();

  // Each measure that is NaN in every row of timeseries.csv, with the reason.
  Json undefined = Json::object();
  const auto both = [&](const char* cls, const std::string& why) {
    undefined[fmt::format("y_{}", cls)] = why;
    undefined[fmt::format("Y_{}", cls)] = why;
  };
  if (!c.defined()) {
    const std::string why =
        particles_ == 0
            ? std::string("no particles")
            : fmt::format("one radius ({:g} m): no small or large particles", radius_lo_);
    both("small", why);
    both("large", why);
  } else {
    const auto empty = [](const char* cls, double lo, double hi) {
      return fmt::format("no particle has a radius in the {} class [{:g}, {:g}] m", cls, lo, hi);
    };
    if (n_small_ == 0) both("small", empty("small", c.small_min, c.small_max));
    if (n_large_ == 0) both("large", empty("large", c.large_min, c.large_max));
  }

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

  Json r = Json::object();
  r["size_classes"] = classes;
  r["undefined"] = undefined;
  r["notes"] = notes;
  return r;
}

void PaperAnalysis::write_files(const std::filesystem::path& dir) const {
  write_velocity_fields_csv(state_.velocity, dir);
  write_trajectories_csv(state_.trajectories, dir / "trajectories.csv");
  write_radius_histogram_csv(state_.histogram, dir / "radius_histogram.csv");
}

}  // namespace demix
