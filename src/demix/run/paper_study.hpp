// `demix paper`: the paper's study end to end. Runs the scenario for the three
// friction coefficients side by side (one process each, one thread each: the
// runs share the cores without talking to each other), then draws the figures
// and the report with tools/paper_figures.py.
#pragma once

#include <string>
#include <vector>

namespace demix {

struct PaperStudyOptions {
  std::string scenario;               ///< the study's scenario (scenarios/paper.toml)
  std::string out_dir = "out/paper";  ///< DIR: DIR/mu0.2, ..., DIR/figures, DIR/report.html
  std::vector<double> frictions{0.2, 0.5, 0.8};
  bool quick = false;  ///< a short study for a first look
  bool quiet = false;
  bool overwrite = false;
  /// Continue a stopped or killed study: runs with a checkpoint are resumed
  /// (`demix resume`), complete runs kept, runs that never reached their
  /// first checkpoint started again. Give the same options as the first time.
  bool resume = false;
  std::vector<std::string> overrides;  ///< extra --set for every run
  std::string executable;              ///< this program (for the child runs)
  std::string figures_script;          ///< tools/paper_figures.py
};

/// Duration and snapshot of a --quick study: half a bar period, so that the
/// bar ends at its right-most position.
inline constexpr double kQuickDuration = 10.0;

/// Runs the study; returns the process exit code (0 when every run and the
/// figures succeeded).
int run_paper_study(const PaperStudyOptions& opt);

}  // namespace demix
