// `demix paper`: the paper's study end to end. Runs the scenario for the three
// friction coefficients side by side (one process each, one thread each: the
// runs share the cores without talking to each other), then draws the figures
// and the report with tools/paper_figures.py.
//
// A study is never thrown away unless asked (README.md, "demix paper"):
// DIR/study.json records the options the study was started with, its status
// and its wall time over every session. Without --overwrite, a folder that
// holds the same study is continued (runs with a checkpoint resumed, complete
// ones kept, the others started again) or, complete, left alone; a folder that
// holds another study or something else is refused (exit 2). --resume
// continues the folder's study with the options it records.
#pragma once

#include <string>
#include <vector>

namespace demix {

/// What defines a study: recorded in study.json when it starts, and what a
/// continuation must agree with.
struct StudyOptions {
  std::string scenario;                ///< the study's scenario (scenarios/paper.toml)
  bool quick = false;                  ///< a short study for a first look
  std::vector<std::string> overrides;  ///< extra --set for every run
  bool operator==(const StudyOptions&) const = default;
};

struct PaperStudyOptions {
  std::string out_dir = "out/paper";  ///< DIR: DIR/mu0.2, ..., DIR/figures, DIR/report.html
  StudyOptions study;
  /// Which of `study` the command line gave: --resume takes the others from
  /// study.json, and refuses given ones that differ from it.
  struct Given {
    bool scenario = false, quick = false, overrides = false;
  } given;
  std::vector<double> frictions{0.2, 0.5, 0.8};
  bool quiet = false;
  bool overwrite = false;  ///< replace whatever the folder holds
  /// Continue the folder's study with the options study.json records.
  bool resume = false;
  std::string executable;      ///< this program (for the child runs)
  std::string figures_script;  ///< tools/paper_figures.py
};

/// Duration and snapshot of a --quick study: half a bar period, so that the
/// bar ends at its right-most position.
inline constexpr double kQuickDuration = 10.0;

/// Runs, continues or (complete) reports the study; returns the process exit
/// code: 0 when every run and the figures succeeded, 128 + the signal when a
/// SIGINT or SIGTERM stopped it (resumable), 1 when a run or the figures
/// failed. Throws InputError (exit 2) for a folder or options it refuses.
int run_paper_study(const PaperStudyOptions& opt);

}  // namespace demix
