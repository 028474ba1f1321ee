#include "demix/analysis/paper_analysis.hpp"

#include "demix/analysis/csv_output.hpp"

namespace demix {

namespace {

SegregationParams segregation_params(const PaperAnalysisParams& p) {
  SegregationParams s;
  s.box_x = p.box.x;
  s.box_z = p.box.z;
  s.r_min = p.r_min;
  s.r_max = p.r_max;
  s.class_fraction = p.class_fraction;
  return s;
}

}  // namespace

PaperAnalysis::PaperAnalysis(const PaperAnalysisParams& params, std::span<const std::int64_t> ids,
                             std::span<const double> radius)
    : params_(params), mixing_(params.r_v), segregation_(segregation_params(params)) {
  state_.velocity = VelocityFieldAccumulator(params.box, params.velocity_cell);
  state_.trajectories = TrajectoryRecorder(ids, params.trajectory_count, params.trajectory_seed);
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

void PaperAnalysis::write_files(const std::filesystem::path& dir) const {
  write_velocity_fields_csv(state_.velocity, dir);
  write_trajectories_csv(state_.trajectories, dir / "trajectories.csv");
  write_radius_histogram_csv(state_.histogram, dir / "radius_histogram.csv");
}

}  // namespace demix
