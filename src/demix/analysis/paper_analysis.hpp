// PaperAnalysis: every measure of Džiugys et al. (2005), and the standard
// indices of the literature (the Lacey index, a segregation index, the
// coordination number and the solid fraction), in one object, for the runner
// to call once per sample interval of the production run. A thin layer over
// the separate measures (mixing.hpp, segregation.hpp, velocity_field.hpp,
// trajectories.hpp, histogram.hpp, lacey.hpp, segregation_index.hpp,
// packing.hpp, radial_segregation.hpp); it adds no arithmetic of its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>

#include <array>
#include <optional>
#include <vector>

#include "demix/analysis/histogram.hpp"
#include "demix/analysis/lacey.hpp"
#include "demix/analysis/mixing.hpp"
#include "demix/analysis/packing.hpp"
#include "demix/analysis/radial_segregation.hpp"
#include "demix/analysis/segregation.hpp"
#include "demix/analysis/segregation_index.hpp"
#include "demix/analysis/size_classes.hpp"
#include "demix/analysis/trajectories.hpp"
#include "demix/analysis/velocity_field.hpp"
#include "demix/core/vec3.hpp"
#include "demix/io/json.hpp"

namespace demix {

/// Where each default comes from: (paper) Džiugys et al. 2005; (MODEL.md) a
/// model decision of shared/design/MODEL.md, "Measures", the paper giving no
/// value; (ours) docs/analysis.md.
struct PaperAnalysisParams {
  Vec3 box{0.2, 0.4, 0.2};              ///< box [0, box.x] x [0, box.y] x [0, box.z], m (paper)
  double r_min = 0.005, r_max = 0.015;  ///< radius range of the study, m (paper)
  /// Averaging radius R_V of Eq. 4, m (MODEL.md: twice the largest radius; the
  /// paper gives none). It sets the size of Π and P_B.
  double r_v = 0.03;
  double class_fraction = 0.2;  ///< "small"/"large": lowest/highest 20 % of the range (paper)
  /// Up to this many distinct radii, "small" and "large" are the smallest and
  /// largest species present (ours: choose_size_classes, docs/analysis.md).
  std::size_t max_species = 5;
  double velocity_cell = 0.01;        ///< cell edge of the Fig. 4 fields, m (MODEL.md)
  std::size_t trajectory_count = 3;   ///< particles followed (Fig. 2 b) (paper)
  std::uint64_t trajectory_seed = 1;  ///< seed of their choice (ours; a run uses its seed)
  std::size_t histogram_bins = 10;    ///< bins of the radius histogram (Fig. 3) (ours)
  /// Edge of the Lacey index's sample cells, m; 0: auto_lacey_cell of the
  /// radii (ours: ~16 particles per cell; docs/analysis.md, "Lacey index").
  double lacey_cell = 0.0;
  /// Cells holding fewer particle centres are not counted (ours).
  std::size_t lacey_min_particles = 8;
  /// The axis of the radial segregation measure (a drum's: the first
  /// rotating body's), or none: no radial measure (ours).
  std::optional<Axis> axis;
};

/// What a sample needs beyond the particle arrays.
struct SampleContext {
  /// Contacts of the force pass at the sample's state.
  std::uint64_t pair_contacts = 0, wall_contacts = 0;
  /// The lowest and highest y of each body at the sample, m: those wholly
  /// below the bed's top raise the floor of the solid fraction's control volume.
  std::vector<std::array<double, 2>> body_heights;
};

/// The standard indices of one sample (docs/analysis.md).
struct IndexResult {
  LaceyResult lacey;
  ComSegregation com;
  Coordination coordination;
  AxisBox control_volume;  ///< of the solid fraction
  double solid_fraction = 0.0;
};

/// The per-sample measures, one row of timeseries.csv.
struct PaperSample {
  double t = 0.0;  ///< s
  MixingResult mixing;
  SegregationResult segregation;
  IndexResult indices;
  RadialSegregation radial;  ///< NaN without PaperAnalysisParams::axis
};

/// Samples in which an index that exists for the run's particles was NaN
/// (plain data, for checkpoints).
struct IndexCounts {
  std::uint64_t samples = 0;
  std::uint64_t lacey_nan = 0;  ///< M_lacey (too few cells counted, a class gone from them)
  std::uint64_t phi_nan = 0;    ///< phi_bed (an empty control volume: the bed too thin)
};

/// Everything that accumulates over the run: what a checkpoint saves and
/// restores (all plain data).
struct PaperAnalysisState {
  PbAccumulator pb;
  VelocityFieldAccumulator velocity;
  TrajectoryRecorder trajectories;
  RadiusHistogram histogram;
  IndexCounts counts;
};

class PaperAnalysis {
 public:
  /// At the start of the production run (t = 0): chooses the size classes
  /// from the radii (choose_size_classes), picks the followed particles from
  /// `ids` (all of them if there are fewer than trajectory_count) and counts
  /// the radius histogram. Works for any radii, one particle included. Throws
  /// std::invalid_argument for inconsistent parameters.
  PaperAnalysis(const PaperAnalysisParams& params, std::span<const std::int64_t> ids,
                std::span<const double> radius);

  /// One sample at time t (s): computes Π, the segregation measures and the
  /// standard indices, and adds the sample to P_B, the velocity fields, the
  /// trajectories and the counts of undefined indices. All arrays have one
  /// entry per particle, in the same (any) order.
  PaperSample sample(double t, std::span<const std::int64_t> ids, std::span<const Vec3> x,
                     std::span<const Vec3> v, std::span<const double> radius,
                     const SampleContext& context = {});

  /// The same measures at time t, accumulating nothing (phase-locked rows).
  PaperSample measure(double t, std::span<const Vec3> x, std::span<const Vec3> v,
                      std::span<const double> radius, const SampleContext& context = {});

  /// P_B of the samples so far (Eqs. 8-9).
  PbResult pb() const { return state_.pb.result(); }

  /// velocity_field_{xy,xz,yz}.csv, trajectories.csv and radius_histogram.csv
  /// into `dir` (which must exist). Throws demix::RunError on I/O failure.
  void write_files(const std::filesystem::path& dir) const;

  /// The "small" and "large" classes in use (fixed at construction).
  const SizeClasses& size_classes() const { return segregation_.params().classes; }

  /// What the measures are for these particles, and which of them are
  /// undefined and why: the "analysis" object of summary.json
  /// (docs/analysis.md, "summary.json").
  Json report() const;

  const PaperAnalysisParams& params() const { return params_; }
  /// The accumulated state, for checkpoints: save it, and on restart construct
  /// a PaperAnalysis with the same params and assign the saved state.
  const PaperAnalysisState& state() const { return state_; }
  PaperAnalysisState& state() { return state_; }

 private:
  Json undefined_json() const;
  Json with_radial(Json undefined) const;
  Json notes_json(const Json& undefined) const;
  Json indices_json() const;

  PaperAnalysisParams params_;
  std::size_t particles_ = 0, distinct_radii_ = 0;  ///< at t = 0
  std::size_t n_small_ = 0, n_large_ = 0;           ///< class sizes, at t = 0
  double radius_lo_ = 0.0;                          ///< smallest radius, m
  std::size_t n_rest_ = 0;                          ///< particles not small, at t = 0
  bool lacey_cell_auto_ = false;
  MixingMeter mixing_;
  SegregationMeter segregation_;
  LaceyMeter lacey_;
  PaperAnalysisState state_;
};

}  // namespace demix
