// `demix paper`: the paper's study end to end. The sweep (sweep.hpp) of
// material.friction over 0.2, 0.5 and 0.8, each with --seeds realisations,
// into DIR/mu0.2, ... (DIR/mu0.2/seed0, ... with --seeds > 1), then the
// figures, the claims and the report with tools/paper_figures.py.
//
// A study is never thrown away unless asked (README.md, "Studies"):
// DIR/study.json records the options the study was started with, its status
// and its wall time over every session. Without --overwrite, a folder that
// holds the same study is continued (runs with a checkpoint resumed, complete
// ones kept, the others started again) or, complete, left alone; a folder that
// holds another study or something else is refused (exit 2). --resume
// continues the folder's study with the options study.json records.
#pragma once

#include <string>
#include <vector>

#include "demix/run/sweep.hpp"

namespace demix {

/// The friction coefficients of the paper's study.
inline const std::vector<double> kPaperFrictions{0.2, 0.5, 0.8};

/// Duration and snapshot of a --quick study: half a bar period, so that the
/// bar ends at its right-most position.
inline constexpr double kQuickDuration = 10.0;

/// The paper's grid (labels mu0.2, ...), the --quick settings and the report.
StudyDesign paper_design(const StudyOptions& o, const StudyRequest& req);

/// Runs, continues or (complete) reports the study (run_study).
int run_paper_study(const StudyRequest& req);

}  // namespace demix
