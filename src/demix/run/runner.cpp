#include "demix/run/runner.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "demix/analysis/paper_analysis.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/particle_csv.hpp"
#include "demix/io/progress.hpp"
#include "demix/io/vtk.hpp"
#include "demix/run/checkpoint.hpp"
#include "demix/run/stop_signal.hpp"
#include "demix/scenario/scenario_json.hpp"
#include "demix/scenario/setup.hpp"

namespace demix {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The folder for the run's outputs; an earlier run there is refused unless
/// overwriting was asked for.
void prepare_output_dir(const std::string& dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw RunError(fmt::format("output folder {} exists and is not a folder", dir), kExitBadInput);
  for (const char* f : {"summary.json", "timeseries.csv", "timeseries.csv.part",
                        "particles_initial.csv", kCheckpointFile}) {
    if (!fs::exists(fs::path(dir) / f, ec)) continue;
    if (!overwrite)
      throw RunError(
          fmt::format("{} already holds a run ({} exists); use --overwrite to replace it, "
                      "`demix resume {}` to continue it, or --out to choose another folder",
                      dir, f, dir),
          kExitBadInput);
    // Replacing: the old run's summary and checkpoint go first, so that they
    // never stand beside the new run's partial outputs.
    if (f == std::string_view("summary.json") || f == std::string_view(kCheckpointFile))
      fs::remove(fs::path(dir) / f, ec);
  }
  fs::create_directories(dir, ec);
  if (ec) throw RunError(fmt::format("cannot create the output folder {}: {}", dir, ec.message()));
}

/// Stops the run when the state is unphysical, naming the particle.
/// `kept` tells where the last good checkpoint is.
void check_blow_up(const Simulation& sim, double max_overlap, const std::string& kept) {
  const Particles& p = sim.particles();
  const auto fail = [&](const std::string& what) {
    throw RunError(
        fmt::format("blow-up at t = {:.6g} s: {}. Likely causes: a time step too large for the "
                    "stiffness (try dt = \"auto\"), or a particle trapped by a moving body.{}",
                    sim.time(), what, kept),
        kExitBlowUp);
  };
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!is_finite(p.x[i]) || !is_finite(p.v[i]) || !is_finite(p.w[i]))
      fail(fmt::format("particle {} has a non-finite position or velocity", p.id[i]));
  const double seen = sim.last_forces().max_relative_overlap;
  if (seen > max_overlap) {
    // Name the culprit (rare path: serial scans). The force pass saw the
    // state before the integrator's correction: report the deepest contact
    // now, or the fastest particle when nothing touches any more.
    double deepest = 0.0;
    std::string who;
    const PairList& pl = sim.neighbors().pairs;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
        const std::uint32_t j = pl.partner[e];
        const double r = std::min(p.radius[i], p.radius[j]);
        const double h = (p.radius[i] + p.radius[j] - norm(p.x[i] - p.x[j])) / r;
        if (h > deepest)
          deepest = h, who = fmt::format(
                           "particles {} and {} overlap by {:.0f} % of the smaller "
                           "radius",
                           p.id[i], p.id[j], 100.0 * h);
      }
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for_each_wall_entry(p, i, sim.neighbors().walls, sim.walls(),
                          [&](std::uint32_t, const WallHit&, double h, bool accepted) {
                            if (accepted && h / p.radius[i] > deepest)
                              deepest = h / p.radius[i],
                              who = fmt::format(
                                  "particle {} overlaps a wall by {:.0f} % of its "
                                  "radius",
                                  p.id[i], 100.0 * h / p.radius[i]);
                          });
    if (who.empty()) {
      std::size_t fastest = 0;
      for (std::size_t i = 1; i < p.size(); ++i)
        if (norm2(p.v[i]) > norm2(p.v[fastest])) fastest = i;
      who = fmt::format("particle {} moves at {:.3g} m/s", p.id[fastest], norm(p.v[fastest]));
    }
    fail(
        fmt::format("a contact overlapped by {:.0f} % of a radius (limit {:g} %, "
                    "simulation.max_overlap); now {}",
                    100.0 * seen, 100.0 * max_overlap, who));
  }
}

/// The rows of timeseries.csv: energies, contacts and overlap, the position of
/// every moving body, and (when analysis is on) the paper's measures.
class Sampler {
 public:
  Sampler(const WallSet& walls, PaperAnalysis* analysis) : analysis_(analysis) {
    for (std::size_t b = 0; b < walls.bodies().size(); ++b)
      if (walls.bodies()[b].motion.type != Motion::Type::kStatic) moving_.push_back(int(b));
  }

  std::string header(const WallSet& walls) const {
    std::string h = "t,kinetic_energy,rotational_energy,contacts,max_relative_overlap";
    for (int b : moving_)
      h += fmt::format(",{}_displacement", walls.bodies()[std::size_t(b)].name);
    if (analysis_) h += ",Pi_x,Pi_y,Pi_z,Pi,y_small,y_large,y_all,H_PB,Y_small,Y_large,Y_all";
    return h + "\n";
  }

  /// Samples the state (feeding the analysis' accumulators) and formats a row.
  std::string row(const Simulation& sim, double max_overlap) {
    const Particles& p = sim.particles();
    std::string r =
        fmt::format("{:.12g},{:.17g},{:.17g},{},{:.17g}", sim.time(), p.kinetic_energy(),
                    p.rotational_energy(), sim.last_forces().contacts(), max_overlap);
    for (int b : moving_) {
      const Body& body = sim.walls().bodies()[std::size_t(b)];
      r += fmt::format(",{:.17g}", dot(sim.walls().body_offset(b), body.motion.direction));
    }
    if (analysis_) {
      const PaperSample s = analysis_->sample(sim.time(), p.id, p.x, p.v, p.radius);
      const auto& m = s.mixing;
      const auto& g = s.segregation;
      r += fmt::format(
          ",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:."
          "17g}",
          m.pi_x, m.pi_y, m.pi_z, m.pi, g.y_small, g.y_large, g.y_all, g.h_pb, g.Y_small, g.Y_large,
          g.Y_all);
    }
    return r + "\n";
  }

 private:
  PaperAnalysis* analysis_;
  std::vector<int> moving_;
};

/// The paper's measures for this scenario: the box, the radius range of the
/// distribution (or of the particles read), R_V, grids and seed.
PaperAnalysisParams analysis_params(const Scenario& sc, const Derived& d) {
  PaperAnalysisParams a;
  a.box = sc.domain.size;
  const bool from_file = !sc.particles.file.empty();
  a.r_min = from_file ? d.radius_min : sc.particles.radius_min;
  a.r_max = from_file ? d.radius_max : sc.particles.radius_max;
  a.r_v = sc.analysis.averaging_radius;
  a.velocity_cell = sc.analysis.field_cell;
  a.trajectory_count = std::size_t(sc.analysis.trajectories);
  a.trajectory_seed = sc.simulation.seed;
  a.histogram_bins = std::size_t(sc.analysis.histogram_bins);
  return a;
}

std::string snapshot_name(double t) {
  return fmt::format("particles_t{:g}.csv", t);
}

/// Stops the run politely after a signal: the checkpoint is written, the
/// time series synced (timeseries.csv.part holds every sample so far).
[[noreturn]] void stopped(int sig, const Simulation& sim, const std::string& dir) {
  throw RunError(fmt::format("{} at t = {:.6g} s; the run's state is saved. Continue "
                             "it with: demix resume {}",
                             stop_signal_name(sig), sim.time(), dir),
                 stop_exit_code(sig));
}

/// The run, fresh or resumed from a checkpoint.
Json run(const Scenario& sc, const RunOptions& opt, Checkpoint* resume) {
  const auto t_start = Clock::now();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const std::string dir = opt.out_dir.empty() ? sc.output.dir : opt.out_dir;
  const auto path = [&](const std::string& f) { return (fs::path(dir) / f).string(); };
  const bool show = !opt.quiet && Progress::stdout_is_terminal();
  const StopSignalScope signals;

  // --- set-up ---
  Prepared prepared = prepare(sc);  // what validate checks, too
  const Derived& d = prepared.derived;
  if (!resume) prepare_output_dir(dir, opt.overwrite);
  Simulation sim(std::move(prepared.particles), make_walls(sc), make_config(sc, d));
  const double n = double(sim.particles().size());
  Checkpointer checkpoints(dir, opt.source, d, sc.output.checkpoint_interval);
  const auto blow_up_check = [&] {
    check_blow_up(sim, sc.simulation.max_overlap, checkpoints.kept_note());
  };
  RunProgress prog;
  if (resume) {
    if (resume->derived_fingerprint != derived_fingerprint(d))
      throw InputError(fmt::format(
          "{}: the scenario no longer resolves to the run's values (dt, stiffness, particles): "
          "was its particle file changed?",
          checkpoints.path()));
    restore_simulation(sim, std::move(resume->simulation), checkpoints.path());
    prog = resume->progress;
    if (!opt.quiet)
      fmt::print("resuming {} at t = {:.6g} s of the {}, step {}\n", dir, sim.time(),
                 prog.phase == RunProgress::Phase::kPreparation ? "preparation" : "production",
                 prog.step);
    std::fflush(stdout);  // seen even if this session is killed too
  }
  const double wall_before = prog.wall_seconds;  // of the sessions before this one

  Json summary = Json::object();
  summary["demix_version"] = DEMIX_VERSION;
  {
    Scenario echoed = sc;  // the folder written to, which --out may have changed
    echoed.output.dir = dir;
    summary["scenario_file"] = sc.file;
    summary["scenario"] = scenario_json(echoed);
  }
  Json derived = derived_json(d);
  summary["derived"] = derived;
  summary["contact_time"] = d.contact_time;
  summary["dt"] = d.dt;
  summary["steps"] = d.steps;
  for (const char* k : {"k_n", "k_t", "gamma_n", "gamma_t"})  // the law's, if it has them
    if (const auto v = d.law_value(k)) summary[k] = *v;
  summary["threads"] = omp_get_max_threads();

  // --- preparation: settle with the bodies at rest ---
  const bool preparing = prog.phase == RunProgress::Phase::kPreparation;
  if (sc.preparation.settle && preparing) {
    const auto t0 = Clock::now();
    const double wall_prep_before = prog.preparation_wall_seconds;
    const auto save = [&](std::uint64_t k) {
      prog.step = k;
      prog.preparation_wall_seconds = wall_prep_before + seconds_since(t0);
      prog.wall_seconds = wall_before + seconds_since(t_start);
      checkpoints.write(prog, sim, nullptr);
    };
    const std::uint64_t check_every = std::max<std::uint64_t>(
        1, std::uint64_t(std::llround(sc.preparation.check_interval / d.dt)));
    const std::uint64_t save_every = checkpoints.every(check_every);
    const std::uint64_t max_steps = std::uint64_t(std::ceil(sc.preparation.max_time / d.dt));
    Progress progress(show, "settling", sc.preparation.max_time);
    std::uint64_t k = prog.step;
    if (!resume) {
      sim.freeze_bodies(true);
      save(0);
    }
    double ke = 0.0;
    while (k < max_steps) {
      sim.step();
      ++k;
      prog.max_overlap_run = std::max(prog.max_overlap_run, sim.last_forces().max_relative_overlap);
      if (k % check_every == 0) {
        blow_up_check();
        ke = sim.particles().kinetic_energy() / n;
        progress.update(sim.time(), double(k) * n);
        if (sim.time() >= sc.preparation.min_time && ke < sc.preparation.kinetic_energy) {
          prog.settled = true;
          break;
        }
        if (save_every && k % save_every == 0 && k < max_steps) save(k);
      }
      // Never a checkpoint after a phase's last step (here and below): a
      // resumed run then always takes a step before it reads last_forces(),
      // which a checkpoint does not hold.
      if (const int sig = stop_signal(); sig && k < max_steps) {
        blow_up_check();
        save(k);
        stopped(sig, sim, dir);
      }
    }
    progress.finish();
    prog.preparation_steps = k;
    prog.preparation_time = sim.time();
    prog.preparation_kinetic_energy = sim.particles().kinetic_energy() / n;
    prog.preparation_wall_seconds = wall_prep_before + seconds_since(t0);
    if (!prog.settled && !opt.quiet)
      fmt::print(
          stderr,
          "warning: the bed did not settle within preparation.max_time = {} s (kinetic energy "
          "{:.3g} J per particle, criterion {:.3g} J); the run starts from this state\n",
          sc.preparation.max_time, prog.preparation_kinetic_energy, sc.preparation.kinetic_energy);
    sim.freeze_bodies(false);
    sim.reset_clock(0.0);
  }
  {
    Json& prep = summary["preparation"];
    prep["settle"] = sc.preparation.settle;
    if (sc.preparation.settle) {
      prep["settled"] = prog.settled;
      prep["time"] = prog.preparation_time;
      prep["steps"] = prog.preparation_steps;
      prep["kinetic_energy_per_particle"] = prog.preparation_kinetic_energy;
      prep["wall_seconds"] = prog.preparation_wall_seconds;
      prep["particle_steps_per_second"] =
          double(prog.preparation_steps) * n / std::max(1e-9, prog.preparation_wall_seconds);
    }
  }

  // --- production ---
  std::optional<PaperAnalysis> analysis;
  if (sc.analysis.enabled) {
    const Particles& p = sim.particles();
    analysis.emplace(analysis_params(sc, d), p.id, p.radius);
  }
  Sampler sampler(sim.walls(), analysis ? &*analysis : nullptr);
  StreamingFile series;
  std::vector<std::pair<std::uint64_t, double>> snapshots;
  for (double t : sc.output.snapshots)
    snapshots.emplace_back(std::uint64_t(std::llround(t / d.dt)), t);
  std::sort(snapshots.begin(), snapshots.end());
  const auto write_due_snapshots = [&](std::uint64_t k) {
    while (prog.next_snapshot < snapshots.size() && snapshots[prog.next_snapshot].first <= k) {
      if (snapshots[prog.next_snapshot].first == k)
        write_particle_csv(path(snapshot_name(snapshots[prog.next_snapshot].second)),
                           sim.particles());
      ++prog.next_snapshot;
    }
  };

  // ParaView series (output.vtk_interval > 0): every vtk_every steps from t = 0.
  std::optional<VtkSeries> vtk;
  std::uint64_t vtk_every = 0;
  if (sc.output.vtk_interval > 0.0) {
    vtk.emplace(dir);
    vtk_every =
        std::max<std::uint64_t>(1, std::uint64_t(std::llround(sc.output.vtk_interval / d.dt)));
  }

  const auto t_prod = Clock::now();
  const double wall_prod_before = prog.production_wall_seconds;
  const auto save = [&](std::uint64_t k) {
    series.sync();
    prog.step = k;
    prog.timeseries_bytes = std::uint64_t(series.size());
    prog.production_wall_seconds = wall_prod_before + seconds_since(t_prod);
    prog.wall_seconds = wall_before + seconds_since(t_start);
    checkpoints.write(prog, sim, analysis ? &analysis->state() : nullptr,
                      vtk ? &vtk->moments() : nullptr);
  };
  if (preparing) {
    write_particle_csv(path("particles_initial.csv"), sim.particles());
    series.open(path("timeseries.csv"));
    series.write(sampler.header(sim.walls()));
    series.write(sampler.row(sim, sim.last_forces().max_relative_overlap));
    prog.overlap_sum = sim.mean_relative_overlap();
    prog.overlap_samples = 1;
    write_due_snapshots(0);
    if (vtk) vtk->write(sim.particles(), sim.walls(), sim.time());
    prog.phase = RunProgress::Phase::kProduction;
    save(0);  // the end of the preparation
  } else {
    if (analysis) {
      if (!resume->analysis)
        throw InputError(
            fmt::format("{}: the checkpoint holds no analysis state", checkpoints.path()));
      restore_analysis(*analysis, std::move(*resume->analysis), checkpoints.path());
    }
    if (vtk) vtk->restore(std::move(resume->vtk_moments));
    reopen_timeseries(series, path("timeseries.csv"), prog.timeseries_bytes);
  }

  Progress progress(show, "run", sc.simulation.duration);
  const std::uint64_t save_every = checkpoints.every(d.sample_every);
  for (std::uint64_t k = prog.step + 1; k <= d.steps; ++k) {
    sim.step();
    prog.max_overlap_sample =
        std::max(prog.max_overlap_sample, sim.last_forces().max_relative_overlap);
    if (sim.last_forces().max_relative_overlap > sc.simulation.max_overlap) blow_up_check();
    const bool sample = k % d.sample_every == 0 || k == d.steps;
    if (sample) {
      blow_up_check();
      series.write(sampler.row(sim, prog.max_overlap_sample));
      series.flush();  // a row per sample: progress is visible, little is lost on a crash
      prog.overlap_sum += sim.mean_relative_overlap();
      ++prog.overlap_samples;
      prog.max_overlap_run = std::max(prog.max_overlap_run, prog.max_overlap_sample);
      prog.max_overlap_sample = 0.0;
      progress.update(sim.time(), double(k) * n);
    }
    write_due_snapshots(k);
    if (vtk && k % vtk_every == 0) vtk->write(sim.particles(), sim.walls(), sim.time());
    if (sample && save_every && k % save_every == 0 && k < d.steps) save(k);
    if (const int sig = stop_signal(); sig && k < d.steps) {
      blow_up_check();
      save(k);
      stopped(sig, sim, dir);
    }
  }
  progress.finish();
  if (vtk) {
    vtk->finish();
    summary["vtk_files"] = std::uint64_t(vtk->moments().size());
  }
  const double prod_seconds = wall_prod_before + seconds_since(t_prod);

  // --- outputs ---
  write_particle_csv(path("particles_final.csv"), sim.particles());
  series.commit();
  if (analysis) {
    analysis->write_files(dir);
    const PbResult pb = analysis->pb();
    summary["P_B"] = pb.pb;
    summary["P_B_x"] = pb.pb_x;
    summary["P_B_y"] = pb.pb_y;
    summary["P_B_z"] = pb.pb_z;
  }
  summary["final_time"] = sim.time();
  summary["final_kinetic_energy"] = sim.particles().kinetic_energy();
  summary["final_rotational_energy"] = sim.particles().rotational_energy();
  summary["max_relative_overlap"] = prog.max_overlap_run;
  summary["mean_relative_overlap"] = prog.overlap_sum / double(prog.overlap_samples);
  summary["neighbor_rebuilds"] = sim.neighbors().rebuilds();
  summary["production_wall_seconds"] = prod_seconds;
  summary["particle_steps_per_second"] = n * double(d.steps) / std::max(prod_seconds, 1e-9);
  summary["wall_seconds"] = wall_before + seconds_since(t_start);
  write_file_atomically(path("summary.json"), summary.dump());
  checkpoints.remove();  // the run is complete: nothing left to resume
  return summary;
}

}  // namespace

Json run_scenario(const Scenario& sc, const RunOptions& opt) {
  return run(sc, opt, nullptr);
}

std::optional<Json> resume_run(const std::string& dir, const RunOptions& opt) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(fmt::format("{}: no such run folder", dir));
  if (fs::exists(fs::path(dir) / "summary.json", ec)) return std::nullopt;
  const std::string file = (fs::path(dir) / kCheckpointFile).string();
  if (!fs::exists(file, ec))
    throw InputError(fmt::format(
        "{}: no checkpoint: the run stopped before its first one; start it again with demix run "
        "... --overwrite",
        dir));
  Checkpoint c = read_checkpoint(file);
  const Scenario sc = c.source.read();
  RunOptions o = opt;
  o.out_dir = dir;
  o.source = &c.source;
  return run(sc, o, &c);
}

}  // namespace demix
