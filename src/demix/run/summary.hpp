// summary.json of a run (README.md, "Outputs"): built in one place, from the
// record of a complete run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "demix/analysis/paper_analysis.hpp"
#include "demix/analysis/phase_lock.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/json.hpp"
#include "demix/parallel/share.hpp"
#include "demix/run/checkpoint.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

/// The threads of the run's last session (summary.json's `threads`).
struct ThreadRecord {
  int max = 1;                          ///< the count asked for (--threads, or every core)
  bool tuned = false;                   ///< chosen while running (no --threads)
  std::vector<std::uint64_t> steps_at;  ///< steps run with 1, 2, ... threads
  int switches = 0;                     ///< times the tuner changed its choice
  std::vector<double> rates;            ///< steps per wall s measured by count (tuned only)
};

/// Everything summary.json reports, at the end of a complete run.
struct RunRecord {
  const Scenario& scenario;
  const std::string& dir;  ///< the folder written (echoed as output.dir)
  const Derived& derived;
  const RunProgress& progress;                  ///< the preparation's results, overlaps, wall times
  const Simulation& sim;                        ///< the final state
  const PaperAnalysis* analysis = nullptr;      ///< the paper's measures, or null
  const std::vector<VtkMoment>* vtk = nullptr;  ///< the ParaView series, or null
  const PhaseLock* phase_lock = nullptr;        ///< the bodies' common period, or null
  ThreadRecord threads;
  double wall_seconds = 0.0;  ///< of the whole run, over every session
  /// Under mpirun: the ranks, and max/mean particles per rank over this
  /// session's list rebuilds (null: a serial run, one rank holding all).
  int ranks = 1;
  const parallel::Imbalance* imbalance = nullptr;
  const parallel::RankTimes* rank_times = nullptr;  ///< under mpirun
};

Json run_summary(const RunRecord& r);

}  // namespace demix
