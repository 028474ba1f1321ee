// What a run samples: the rows of timeseries.csv (energies, contacts and
// overlap, the position of every moving body, and, when analysis is on, the
// paper's measures and the standard indices), the phase-locked rows of
// phase_locked.csv, and the paper analysis' parameters for a scenario.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "demix/analysis/paper_analysis.hpp"
#include "demix/analysis/phase_lock.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

/// The rows of timeseries.csv and phase_locked.csv.
class Sampler {
 public:
  /// analysis: the paper's measures (fed a sample at each row), or null.
  Sampler(const WallSet& walls, PaperAnalysis* analysis);

  std::string header(const WallSet& walls) const;

  /// Samples the state (feeding the analysis' accumulators) and formats a row;
  /// max_overlap: the largest relative overlap since the previous row.
  std::string row(const Simulation& sim, double max_overlap);

  /// phase_locked.csv: `period`, then the columns of timeseries.csv but
  /// max_relative_overlap (a maximum between rows).
  std::string phase_header(const WallSet& walls) const;
  /// A phase-locked row of period k: the same measures as a row of
  /// timeseries.csv, accumulating nothing.
  std::string phase_row(const Simulation& sim, std::uint64_t k);

 private:
  std::string state_columns(const Simulation& sim) const;
  std::string body_columns(const Simulation& sim) const;
  std::string measure_header() const;
  std::string measure_columns(const PaperSample& s) const;
  SampleContext context(const Simulation& sim) const;

  PaperAnalysis* analysis_;
  std::vector<int> moving_;
};

/// The paper's measures for this scenario: the box, the radius range of the
/// distribution (or of the particles read), R_V, grids and seed.
PaperAnalysisParams analysis_params(const Scenario& sc, const Derived& d);

/// The steps of the phase-locked instants of a run (the instant's time over
/// dt, rounded), those of its production phase (at most d.steps).
std::vector<std::uint64_t> phase_locked_steps(const PhaseLock& lock, const Derived& d,
                                              double duration);

}  // namespace demix
