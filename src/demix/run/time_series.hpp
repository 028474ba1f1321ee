// What a run samples: the rows of timeseries.csv (energies, contacts and
// overlap, the position of every moving body, and, when analysis is on, the
// paper's measures), and the paper analysis' parameters for a scenario.
#pragma once

#include <string>
#include <vector>

#include "demix/analysis/paper_analysis.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

/// The rows of timeseries.csv.
class Sampler {
 public:
  /// analysis: the paper's measures (fed a sample at each row), or null.
  Sampler(const WallSet& walls, PaperAnalysis* analysis);

  std::string header(const WallSet& walls) const;

  /// Samples the state (feeding the analysis' accumulators) and formats a row;
  /// max_overlap: the largest relative overlap since the previous row.
  std::string row(const Simulation& sim, double max_overlap);

 private:
  PaperAnalysis* analysis_;
  std::vector<int> moving_;
};

/// The paper's measures for this scenario: the box, the radius range of the
/// distribution (or of the particles read), R_V, grids and seed.
PaperAnalysisParams analysis_params(const Scenario& sc, const Derived& d);

}  // namespace demix
