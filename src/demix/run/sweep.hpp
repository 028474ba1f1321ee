// Studies: a scenario run over a grid of values × seeds, one `demix run`
// process per run, a few at a time, recorded in DIR/study.json and never
// thrown away (README.md, "Studies"). `demix sweep` is the general form
// (any keys, `--vary key=v1,v2,...`); `demix paper` (paper_study.hpp) is the
// sweep of material.friction over the paper's three values with the paper's
// figures on top.
//
// Seeds: with --seeds K > 1, run k (k = 0 ... K-1) of a grid point has
// simulation.seed = S + k, S the seed of the point's scenario (its file and
// --set; 42 by default), in DIR/<point>/seed<k>/. The same k means the same
// seed at every point (the same radii and placement: paired realisations).
// --seeds 1 keeps the scenario's seed, in DIR/<point>/.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace demix {

/// One --vary: a scenario key and the values it takes (each in TOML syntax,
/// as --set takes it).
struct Vary {
  std::string key;
  std::vector<std::string> values;
  bool operator==(const Vary&) const = default;
};

/// Parses "section.key=v1,v2,..."; commas inside [], {} or quotes do not
/// split ("output.snapshots=[1,2],[3]" is two values). InputError for a
/// missing key or '=', an empty list or an empty or repeated value.
Vary parse_vary(const std::string& text);

/// What defines a study: recorded in study.json when it starts, and what a
/// continuation must agree with.
struct StudyOptions {
  std::string command = "paper";       ///< "paper" or "sweep"
  std::string scenario;                ///< the study's scenario file
  bool quick = false;                  ///< paper: a short study for a first look
  std::vector<std::string> overrides;  ///< extra --set for every run
  int seeds = 1;                       ///< realisations per grid point
  std::vector<Vary> vary;              ///< sweep: the grid (paper: its own, not recorded)
  bool operator==(const StudyOptions&) const = default;
};

/// A `demix paper` or `demix sweep` command line.
struct StudyRequest {
  std::string out_dir;  ///< DIR: the run folders, study.json, logs/, figures/ ...
  StudyOptions study;
  /// Which of `study` the command line gave: --resume takes the others from
  /// study.json, and refuses given ones that differ from it.
  struct Given {
    bool scenario = false, quick = false, overrides = false, seeds = false, vary = false;
  } given;
  bool quiet = false;
  bool overwrite = false;  ///< replace whatever the folder holds
  bool resume = false;     ///< continue the folder's study with the options it records
  int jobs = 0;            ///< runs at a time; 0: automatic (schedule_runs)
  int threads = 0;         ///< OpenMP threads per run; 0: cores / jobs, at least 1
  std::string executable;  ///< this program (for the child runs)
  std::string tools_dir;   ///< tools/: paper_figures.py, sweep_figures.py
};

/// A point of the grid.
struct GridPoint {
  std::string label;                                        ///< its folder, e.g. "mu0.2"
  std::vector<std::pair<std::string, std::string>> values;  ///< key, value (TOML text)
};

/// The Cartesian product of the --vary lists, the first key varying slowest;
/// a point's label is its "key=value" pairs joined by ',' (characters other
/// than letters, digits and ._+- in a value written as '_'; a label already
/// taken gets "~<index>").
std::vector<GridPoint> sweep_grid(const std::vector<Vary>& vary);

/// One run of a study.
struct StudyRun {
  std::size_t point = 0;          ///< index into the grid
  int seed_index = 0;             ///< k
  std::uint64_t seed = 0;         ///< its simulation.seed
  std::string name;               ///< its folder in DIR: "mu0.2" or "mu0.2/seed1"
  std::vector<std::string> sets;  ///< the --set of its `demix run`, in order
};

/// Runs at a time and threads per run.
struct Schedule {
  int jobs = 1;
  int threads = 1;
  int cores = 1;
};

/// The cores this process may run on (its affinity mask), at least 1.
int available_cores();

/// The schedule of `runs` equal runs on `cores` cores. jobs (0: automatic)
/// and threads (0: cores / jobs, at least 1) as asked. Automatic: every run
/// alone with the cores shared among them when runs <= cores; otherwise
/// one-thread runs, the fewest at a time (at least `cores`) that leave no core
/// idle at the end: the smallest J >= cores with runs mod J = 0 or >= cores
/// (3 runs on 2 cores: 3 at once; 6: 2; 15: 3). This is the shortest makespan
/// if one-thread processes sharing a core lose nothing and a run on t threads
/// is less than t times faster (README.md, "Studies": the lead of a machine
/// measures it there).
Schedule schedule_runs(std::size_t runs, int cores, int jobs = 0, int threads = 0);

/// What a kind of study adds to the sweep mechanism.
struct StudyDesign {
  std::vector<GridPoint> points;
  std::vector<std::string> extra_sets;  ///< after the point's values, before --set (paper --quick)
  std::vector<std::string> report;      ///< the command drawing the figures (python3 ...)
  bool report_after_failure = false;    ///< draw from the complete runs when some failed
  std::string describe;                 ///< for the progress line, e.g. "quick: 10 s each"
};

/// The runs of a study: every point × seed, seed-major (every point of seed 0
/// first). Reads each run's scenario: InputError (exit 2) for any bad value,
/// before anything starts.
std::vector<StudyRun> plan_runs(const StudyOptions& o, const StudyDesign& design);

/// Runs, continues or (complete) reports a study whose design follows from
/// its options (those of study.json when continuing); returns the process
/// exit code: 0 when every run and the figures succeeded, 128 + the signal
/// when a SIGINT or SIGTERM stopped it (resumable), 1 when a run or the
/// figures failed. Throws InputError (exit 2) for a folder or options it
/// refuses, or a bad scenario value in any run.
int run_study(const StudyRequest& req,
              const std::function<StudyDesign(const StudyOptions&)>& design_of);

/// `demix sweep`: the grid of study.vary × seeds, then tools/sweep_figures.py
/// (DIR/sweep.json and a figure of each measure against each key).
int run_sweep(const StudyRequest& req);

}  // namespace demix
