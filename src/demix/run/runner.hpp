// Running a scenario end to end: set up, settle the bed (if asked), run the
// production phase, sample, write every output. The CLI's `demix run` is a
// thin call of run_scenario().
//
// Outputs in the run folder (documented in README.md):
//   summary.json, timeseries.csv, particles_initial.csv, particles_final.csv,
//   particles_t<time>.csv (snapshots), checkpoint.bin (for `demix resume`).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "demix/io/json.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

struct ScenarioSource;

struct RunOptions {
  std::string out_dir;     ///< empty: the scenario's output.dir
  int threads = 0;         ///< OpenMP threads; 0 = the default
  bool quiet = false;      ///< no progress display
  bool overwrite = false;  ///< replace the outputs of an earlier run
  /// How the scenario was given (toml_reader.hpp): kept in checkpoints, so
  /// that `demix resume` reads it again. None: no checkpoints are written.
  const ScenarioSource* source = nullptr;
};

/// The scenario of `demix run FILE --set ...` (load_scenario_source). Under
/// mpirun rank 0 alone reads the file and checks it (ScenarioSource::read),
/// then hands its source to the other ranks, so that a bad scenario is
/// reported once: rank 0 throws the InputError, the others get nothing and
/// stop without a word.
std::optional<ScenarioSource> load_scenario_for_ranks(const std::string& file,
                                                      const std::vector<std::string>& sets);

/// Runs the scenario and returns the summary that was written. Throws
/// InputError (bad scenario or particle file) or RunError (the run failed:
/// output not writable, blow-up with exit code kExitBlowUp).
Json run_scenario(const Scenario& sc, const RunOptions& opt);

/// Continues the run in `dir` from its latest checkpoint (checkpoint.bin)
/// to the end, with the same outputs, byte for byte, as a run that never
/// stopped; opt.out_dir and opt.source are ignored. Nothing (no value) when
/// the run is complete already. Throws InputError for a folder without a
/// usable checkpoint.
std::optional<Json> resume_run(const std::string& dir, const RunOptions& opt);

}  // namespace demix
