#include "demix/run/paper_study.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "demix/run/study_folder.hpp"

namespace demix {

StudyDesign paper_design(const StudyOptions& o, const StudyRequest& req) {
  StudyDesign d;
  for (double mu : kPaperFrictions)
    d.points.push_back({run_label(mu), {{"material.friction", fmt::format("{}", mu)}}});
  if (o.quick) {
    d.extra_sets = {fmt::format("simulation.duration={}", kQuickDuration),
                    fmt::format("output.snapshots=[{}]", kQuickDuration)};
    d.describe = fmt::format("quick: {:g} s each", kQuickDuration);
  }
  d.report = {"/usr/bin/python3",
              (std::filesystem::path(req.tools_dir) / "paper_figures.py").string(), req.out_dir};
  if (o.quick) d.report.push_back("--quick");
  return d;
}

int run_paper_study(const StudyRequest& req) {
  return run_study(req, [&req](const StudyOptions& o) { return paper_design(o, req); });
}

}  // namespace demix
