// demix: the command line. A thin layer over the library: parse the
// arguments, read the scenario, call the runner, map errors to exit codes.
//
//   demix run SCENARIO.toml [--out DIR] [--set k=v]... [--threads N] [--quiet] [--overwrite]
//   demix validate SCENARIO.toml [--set k=v]...
//   demix resume DIR [--threads N] [--quiet]
//   demix paper [--out DIR] [--quick] [--seeds K] [--jobs N] [--threads T] [--quiet]
//               [--overwrite | --resume] [--set k=v]...
//               (continues the folder's study, or leaves a complete one alone)
//   demix sweep SCENARIO.toml --vary k=v1,v2,... [--vary ...] [--seeds K] [--set k=v]...
//               --out DIR [--jobs N] [--threads T] [--quiet] [--overwrite | --resume]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/parallel/comm.hpp"
#include "demix/parallel/decomposition.hpp"
#include "demix/run/paper_study.hpp"
#include "demix/run/runner.hpp"
#include "demix/run/sweep.hpp"
#include "demix/run/wait_policy.hpp"
#include "demix/scenario/meshes.hpp"
#include "demix/scenario/scenario_doc.hpp"
#include "demix/scenario/scenario_json.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace {

using namespace demix;

/// Path of this executable, for the runs `demix paper` starts.
std::string fs_self() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("demix") : p.string();
}

/// The decomposition `ranks` ranks would use at the run's start.
void print_decomposition(const Prepared& prepared, const Scenario& sc, int ranks) {
  const Particles& p = prepared.particles;
  const double r_max = prepared.derived.radius_max, skin = sc.neighbor.skin;
  const auto plan = parallel::plan_decomposition(p.x, p.radius, r_max, skin, ranks);
  std::size_t most = 0;
  for (const auto& r : plan)
    most = std::max(most, r.particles);
  const double mean = double(p.size()) / double(ranks);
  fmt::print(
      "decomposition {} ranks, Zoltan RCB on particle counts: max/mean particles {:.4g}; "
      "ghosts within r + {:.4g} m\n",
      ranks, mean > 0.0 ? double(most) / mean : 1.0, parallel::ghost_reach(0.0, r_max, skin));
  const auto side = [](double v) {
    return std::abs(v) > 1e300 ? std::string(v < 0 ? "-inf" : "inf") : fmt::format("{:.4g}", v);
  };
  for (std::size_t r = 0; r < plan.size(); ++r)
    fmt::print("  rank {:<4} {:>9} particles {:>9} ghosts  x [{}, {}] y [{}, {}] z [{}, {}] m\n", r,
               plan[r].particles, plan[r].ghosts, side(plan[r].lo.x), side(plan[r].hi.x),
               side(plan[r].lo.y), side(plan[r].hi.y), side(plan[r].lo.z), side(plan[r].hi.z));
}

int validate(const std::string& file, const std::vector<std::string>& sets, int ranks) {
  const Scenario sc = read_scenario_file(file, sets);
  const Prepared prepared = prepare(sc);  // everything run checks before its first step
  const Particles& p = prepared.particles;
  const Derived& d = prepared.derived;
  fmt::print("scenario      {}\n", file);
  fmt::print(
      "particles     {} (radius {:.4g} .. {:.4g} m){}\n", p.size(), d.radius_min, d.radius_max,
      !sc.particles.file.empty() ? fmt::format(", from {}", sc.particles.file)
      : sc.particles.region.kind == PlacementRegion::Kind::kBox ? ", placed at random in a box"
      : sc.particles.region.kind == PlacementRegion::Kind::kCylinder
          ? ", placed at random in a cylinder"
          : ", placed at random");
  std::string law;
  for (const LawValue& v : d.law_values)
    law += fmt::format("{}{} = {:.6g}{}{}", law.empty() ? "" : ", ", v.name, v.value,
                       v.unit.empty() ? "" : " ", v.unit);
  fmt::print("contact law   {}: {}\n", contact::law_name(d.law), law);
  fmt::print("restitution   e = {:.6g} for a pair of radius {:.4g} m\n", d.restitution,
             d.reference_radius);
  fmt::print("contact time  t_c = {:.6g} s (shortest)\n", d.contact_time);
  if (d.time_scale_name != "t_c")
    fmt::print("time scale    {} = {:.6g} s, {}\n", d.time_scale_name, d.time_scale,
               d.time_scale_what);
  fmt::print("time step     dt = {:.6g} s = {} / {:.4g}{}\n", d.dt, d.time_scale_name,
             d.time_scale / d.dt, sc.simulation.dt ? "" : " (auto)");
  fmt::print("damping       fastest rate {:.6g} 1/s: rate x dt = {:.3g} (stable up to {:g})\n",
             d.damping_rate, d.damping_rate * d.dt, d.damping_limit);
  fmt::print("steps         {} for {:g} s, a sample every {} steps\n", d.steps,
             sc.simulation.duration, d.sample_every);
  fmt::print("memory        about {:.1f} MB\n", double(d.memory_bytes) / 1e6);
  for (const std::string& line : mesh_summaries(sc))
    fmt::print("mesh          {}\n", line);
  for (const std::string& w : mesh_warnings(sc))
    fmt::print(stderr, "warning: {}\n", w);
  if (ranks > 0) print_decomposition(prepared, sc, ranks);
  fmt::print("resolved scenario and derived values:\n");
  Json j = Json::object();
  j["scenario_file"] = sc.file;
  j["scenario"] = scenario_json(sc);
  j["derived"] = derived_json(d);
  fmt::print("{}", j.dump());
  return kExitOk;
}

/// Rewrites the generated key tables of each document (scenario_doc.hpp).
int update_key_tables(const std::vector<std::string>& docs) {
  for (const std::string& doc : docs) {
    std::ifstream in(doc, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot read the document", doc));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> tables;
    std::string updated;
    try {
      updated = with_key_tables(text, &tables);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: {}", doc, e.what()));
    }
    if (updated != text) write_file_atomically(doc, updated);
    fmt::print("{}: {} key tables, {}\n", doc, tables.size(),
               updated == text ? "up to date" : "updated");
  }
  return kExitOk;
}

int run(const std::string& file, const std::vector<std::string>& sets, RunOptions opt) {
  // The scenario's text is kept in the run's checkpoints, for demix resume.
  const std::optional<ScenarioSource> source = load_scenario_for_ranks(file, sets);
  if (!source) return kExitBadInput;  // under mpirun: rank 0 said why
  const Scenario sc = source->read();
  opt.source = &*source;
  const Json summary = run_scenario(sc, opt);
  if (!opt.quiet)
    fmt::print("done: outputs in {}\n", opt.out_dir.empty() ? sc.output.dir : opt.out_dir);
  return kExitOk;
}

int resume(const std::string& dir, const RunOptions& opt) {
  if (!resume_run(dir, opt)) {
    fmt::print("{}: the run is complete (summary.json exists); nothing to resume\n", dir);
    return kExitOk;
  }
  if (!opt.quiet) fmt::print("done: outputs in {}\n", dir);
  return kExitOk;
}

/// `demix run`, filling file, sets and opt.
CLI::App* add_run(CLI::App& app, std::string& file, std::vector<std::string>& sets,
                  RunOptions& opt) {
  CLI::App* cmd = app.add_subcommand("run", "Run a scenario");
  cmd->add_option("scenario", file, "Scenario file (TOML)")->required();
  cmd->add_option("--out", opt.out_dir, "Output folder (default: the scenario's output.dir)");
  cmd->add_option("--set", sets, "Override a scenario key: section.key=value (repeatable)");
  cmd->add_option("--threads", opt.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--quiet", opt.quiet, "No progress display");
  cmd->add_flag("--overwrite", opt.overwrite,
                "Replace the outputs of an earlier run in the folder");
  return cmd;
}

CLI::App* add_resume(CLI::App& app, std::string& dir, RunOptions& opt) {
  CLI::App* cmd = app.add_subcommand(
      "resume", "Continue a stopped or killed run from its latest checkpoint, to the same end");
  cmd->add_option("dir", dir, "The run's output folder")->required();
  cmd->add_option("--threads", opt.threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--quiet", opt.quiet, "No progress display");
  return cmd;
}

/// The options `demix paper` and `demix sweep` share: --seeds, --set, the
/// schedule, --quiet, --overwrite, --resume. Returns the options whose
/// presence `given` records (seeds, set).
std::pair<CLI::Option*, CLI::Option*> add_study_options(CLI::App* cmd, StudyRequest& req) {
  CLI::Option* seeds =
      cmd->add_option("--seeds", req.study.seeds,
                      "Realisations per run, with simulation.seed = seed + 0, 1, ... (default 1: "
                      "the scenario's seed); more than a study's own add seeds to it")
          ->check(CLI::Range(1, 100000));
  CLI::Option* sets = cmd->add_option("--set", req.study.overrides,
                                      "Override a scenario key in every run (repeatable)")
                          ->allow_extra_args(false);
  cmd->add_option("--jobs", req.jobs,
                  "Runs at a time (default: automatic, README \"Studies\": as many as the cores, "
                  "or a few more so that no core idles at the end)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--threads", req.threads,
                  "OpenMP threads per run (default: the cores / --jobs, at least 1)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--quiet", req.quiet, "No progress display");
  CLI::Option* overwrite = cmd->add_flag("--overwrite", req.overwrite,
                                         "Replace whatever the folder holds with a new study");
  cmd->add_flag("--resume", req.resume,
                "Continue the folder's study with the options it was started with (recorded in "
                "study.json)")
      ->excludes(overwrite);
  return {seeds, sets};
}

/// `demix paper`; once parsed, paper.given says which study options were given.
CLI::App* add_paper(CLI::App& app, StudyRequest& paper) {
  paper.out_dir = "out/paper";
  paper.study.command = "paper";
  paper.study.scenario = DEMIX_SOURCE_DIR "/scenarios/paper.toml";
  paper.tools_dir = DEMIX_SOURCE_DIR "/tools";
  CLI::App* cmd = app.add_subcommand(
      "paper",
      "Run the paper's study (mu = 0.2, 0.5, 0.8), draw its figures and report; continue the "
      "folder's study if it holds one, do nothing if it is complete");
  cmd->add_option("--out", paper.out_dir, "Output folder")->capture_default_str();
  CLI::Option* scenario =
      cmd->add_option("--scenario", paper.study.scenario, "The study's scenario")
          ->capture_default_str();
  CLI::Option* quick = cmd->add_flag("--quick", paper.study.quick,
                                     "A short study for a first look (10 s of stirring per run)");
  const auto [seeds, sets] = add_study_options(cmd, paper);
  cmd->callback([&paper, scenario, quick, seeds = seeds, sets = sets] {
    paper.given = {scenario->count() > 0, quick->count() > 0, sets->count() > 0, seeds->count() > 0,
                   false};
  });
  return cmd;
}

/// `demix sweep`; the --vary texts are parsed into sweep.study.vary.
CLI::App* add_sweep(CLI::App& app, StudyRequest& sweep, std::vector<std::string>& vary) {
  sweep.study.command = "sweep";
  sweep.tools_dir = DEMIX_SOURCE_DIR "/tools";
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a scenario over a grid of values x seeds, with each measure's ensemble mean and 95 % "
      "interval (sweep.json) and its figures; continue the folder's sweep if it holds one");
  CLI::Option* scenario = cmd->add_option("scenario", sweep.study.scenario, "Scenario file (TOML)");
  CLI::Option* v = cmd->add_option("--vary", vary,
                                   "section.key=v1,v2,...: a key and its values (repeatable; "
                                   "the grid is every combination)")
                       ->allow_extra_args(false);
  cmd->add_option("--out", sweep.out_dir, "Output folder")->required();
  const auto [seeds, sets] = add_study_options(cmd, sweep);
  cmd->callback([&sweep, scenario, v, seeds = seeds, sets = sets] {
    sweep.given = {scenario->count() > 0, false, sets->count() > 0, seeds->count() > 0,
                   v->count() > 0};
  });
  return cmd;
}

/// Checks and completes a `demix sweep` command line: a scenario and a grid,
/// unless --resume takes them from study.json.
void finish_sweep(StudyRequest& sweep, const std::vector<std::string>& vary) {
  for (const std::string& text : vary)
    sweep.study.vary.push_back(parse_vary(text));
  if (!sweep.resume && !sweep.given.scenario)
    throw InputError(
        "demix sweep: no scenario (demix sweep SCENARIO.toml --vary k=v1,v2 --out DIR)");
  if (!sweep.resume && sweep.study.vary.empty())
    throw InputError("demix sweep: nothing to vary (give --vary section.key=v1,v2,...)");
}

/// Runs a command, its errors turned into messages and exit codes.
template <class Command>
int guarded(Command&& command) {
  try {
    return command();
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n{}", e.what(), e.excerpt());
    return kExitBadInput;
  } catch (const RunError& e) {
    // 128 + a signal: a polite stop (SIGINT, SIGTERM), not an error.
    fmt::print(stderr, "{}: {}\n", e.exit_code() > 128 ? "stopped" : "error", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Before any OpenMP region: threads that wait spin a few microseconds,
  // not milliseconds (run/wait_policy.hpp; a busy machine).
  demix::bound_openmp_spinning(argv);
  const demix::parallel::Session mpi(argc, argv);  // under mpirun only
  CLI::App app{"demix: discrete element simulation of granular matter"};
  app.require_subcommand(1);
  app.set_version_flag("--version", DEMIX_VERSION_STRING);

  std::string file;
  std::vector<std::string> sets;
  RunOptions opt;
  CLI::App* run_cmd = add_run(app, file, sets, opt);

  CLI::App* validate_cmd =
      app.add_subcommand("validate", "Check a scenario and print what it resolves to");
  validate_cmd->add_option("scenario", file, "Scenario file (TOML)");
  validate_cmd->add_option("--set", sets,
                           "Override a scenario key: section.key=value (repeatable)");
  int validate_ranks = 0;
  validate_cmd
      ->add_option("--ranks", validate_ranks,
                   "Also report the decomposition this many MPI ranks would use")
      ->check(CLI::Range(1, 1 << 20));
  // For maintainers, not listed: regenerate the key tables of the documents
  // (docs/scenario.md, docs/contact-laws.md) from the scenario's description.
  std::vector<std::string> key_table_docs;
  validate_cmd->add_option("--update-key-tables", key_table_docs)->group("");

  std::string resume_dir;
  CLI::App* resume_cmd = add_resume(app, resume_dir, opt);
  StudyRequest paper;
  CLI::App* paper_cmd = add_paper(app, paper);
  StudyRequest sweep;
  std::vector<std::string> vary;
  CLI::App* sweep_cmd = add_sweep(app, sweep, vary);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  if (demix::parallel::rank() != 0) opt.quiet = true;  // rank 0 speaks for the run
  return guarded([&] {
    if (*run_cmd) return run(file, sets, opt);
    if (*validate_cmd && !key_table_docs.empty()) return update_key_tables(key_table_docs);
    if (*validate_cmd && file.empty()) {
      fmt::print(stderr,
                 "validate: a scenario file is required\nRun with --help for more information.\n");
      return int(kExitBadInput);
    }
    if (*validate_cmd) {
      // Under mpirun, rank 0 reports once, with the decomposition of the
      // ranks it runs on unless --ranks says otherwise.
      if (demix::parallel::rank() != 0) return 0;
      if (validate_ranks == 0 && demix::parallel::ranks() > 1)
        validate_ranks = demix::parallel::ranks();
      return validate(file, sets, validate_ranks);
    }
    if (*resume_cmd) return resume(resume_dir, opt);
    if (*paper_cmd) {
      paper.executable = fs_self();
      return run_paper_study(paper);
    }
    if (*sweep_cmd) {
      finish_sweep(sweep, vary);
      sweep.executable = fs_self();
      return run_sweep(sweep);
    }
    return int(kExitFailure);
  });
}
