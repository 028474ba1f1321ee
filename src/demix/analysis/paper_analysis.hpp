// PaperAnalysis: every measure of Džiugys et al. (2005) in one object, for the
// runner to call once per sample interval of the production run. A thin layer
// over the separate measures (mixing.hpp, segregation.hpp, velocity_field.hpp,
// trajectories.hpp, histogram.hpp); it adds no arithmetic of its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>

#include "demix/analysis/histogram.hpp"
#include "demix/analysis/mixing.hpp"
#include "demix/analysis/segregation.hpp"
#include "demix/analysis/trajectories.hpp"
#include "demix/analysis/velocity_field.hpp"
#include "demix/core/vec3.hpp"

namespace demix {

/// Defaults: the paper's, or MODEL.md's where it gives none (R_V, the field cell).
struct PaperAnalysisParams {
  Vec3 box{0.2, 0.4, 0.2};              ///< box [0, box.x] x [0, box.y] x [0, box.z], m
  double r_min = 0.005, r_max = 0.015;  ///< radius range of the study, m
  double r_v = 0.03;                    ///< averaging radius R_V of Eq. 4, m
  double class_fraction = 0.2;          ///< "small"/"large": lowest/highest 20 % of the range
  double velocity_cell = 0.01;          ///< cell edge of the Fig. 4 fields, m
  std::size_t trajectory_count = 3;     ///< particles followed (Fig. 2 b)
  std::uint64_t trajectory_seed = 1;    ///< seed of their choice
  std::size_t histogram_bins = 10;      ///< bins of the radius histogram (Fig. 3)
};

/// The per-sample measures, one row of timeseries.csv.
struct PaperSample {
  double t = 0.0;  ///< s
  MixingResult mixing;
  SegregationResult segregation;
};

/// Everything that accumulates over the run: what a checkpoint saves and
/// restores (all plain data).
struct PaperAnalysisState {
  PbAccumulator pb;
  VelocityFieldAccumulator velocity;
  TrajectoryRecorder trajectories;
  RadiusHistogram histogram;
};

class PaperAnalysis {
 public:
  /// At the start of the production run (t = 0): picks the followed particles
  /// from `ids` and counts the radius histogram. Throws std::invalid_argument
  /// for inconsistent parameters.
  PaperAnalysis(const PaperAnalysisParams& params, std::span<const std::int64_t> ids,
                std::span<const double> radius);

  /// One sample at time t (s): computes Π and the segregation measures and adds
  /// the sample to P_B, the velocity fields and the trajectories. All arrays
  /// have one entry per particle, in the same (any) order.
  PaperSample sample(double t, std::span<const std::int64_t> ids, std::span<const Vec3> x,
                     std::span<const Vec3> v, std::span<const double> radius);

  /// P_B of the samples so far (Eqs. 8-9).
  PbResult pb() const { return state_.pb.result(); }

  /// velocity_field_{xy,xz,yz}.csv, trajectories.csv and radius_histogram.csv
  /// into `dir` (which must exist). Throws demix::RunError on I/O failure.
  void write_files(const std::filesystem::path& dir) const;

  const PaperAnalysisParams& params() const { return params_; }
  /// The accumulated state, for checkpoints: save it, and on restart construct
  /// a PaperAnalysis with the same params and assign the saved state.
  const PaperAnalysisState& state() const { return state_; }
  PaperAnalysisState& state() { return state_; }

 private:
  PaperAnalysisParams params_;
  MixingMeter mixing_;
  SegregationMeter segregation_;
  PaperAnalysisState state_;
};

}  // namespace demix
