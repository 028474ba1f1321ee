#include "demix/run/runner.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "demix/analysis/paper_analysis.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/particle_csv.hpp"
#include "demix/io/progress.hpp"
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
  for (const char* f :
       {"summary.json", "timeseries.csv", "timeseries.csv.part", "particles_initial.csv"})
    if (fs::exists(fs::path(dir) / f, ec) && !overwrite)
      throw RunError(
          fmt::format("{} already holds a run ({} exists); use --overwrite to replace it, "
                      "or --out to choose another folder",
                      dir, f),
          kExitBadInput);
  fs::create_directories(dir, ec);
  if (ec) throw RunError(fmt::format("cannot create the output folder {}: {}", dir, ec.message()));
}

/// Stops the run when the state is unphysical, naming the particle.
void check_blow_up(const Simulation& sim) {
  const Particles& p = sim.particles();
  const auto fail = [&](const std::string& what) {
    throw RunError(
        fmt::format("blow-up at t = {:.6g} s: {}. Likely causes: a time step too large for the "
                    "stiffness (try dt = \"auto\"), or a particle trapped by a moving body",
                    sim.time(), what),
        kExitBlowUp);
  };
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!is_finite(p.x[i]) || !is_finite(p.v[i]) || !is_finite(p.w[i]))
      fail(fmt::format("particle {} has a non-finite position or velocity", p.id[i]));
  if (sim.last_forces().max_relative_overlap > 0.5) {
    // Find the culprit (rare path: a serial scan).
    const PairList& pl = sim.neighbors().pairs;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
        const std::uint32_t j = pl.partner[e];
        const double h = p.radius[i] + p.radius[j] - norm(p.x[i] - p.x[j]);
        if (h > 0.5 * std::min(p.radius[i], p.radius[j]))
          fail(fmt::format("particles {} and {} overlap by {:.0f} % of the smaller radius", p.id[i],
                           p.id[j], 100.0 * h / std::min(p.radius[i], p.radius[j])));
      }
    fail(fmt::format("a particle overlaps a wall by {:.0f} % of its radius",
                     100.0 * sim.last_forces().max_relative_overlap));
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

}  // namespace

Json run_scenario(const Scenario& sc, const RunOptions& opt) {
  const auto t_start = Clock::now();
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const std::string dir = opt.out_dir.empty() ? sc.output.dir : opt.out_dir;
  const auto path = [&](const std::string& f) { return (fs::path(dir) / f).string(); };
  const bool show = !opt.quiet && Progress::stdout_is_terminal();

  // --- set-up ---
  Particles particles = make_particles(sc);
  const Derived d = derive(sc, particles);
  prepare_output_dir(dir, opt.overwrite);
  Simulation sim(std::move(particles), make_walls(sc), make_config(sc, d));
  const double n = double(sim.particles().size());

  Json summary = Json::object();
  summary["demix_version"] = DEMIX_VERSION;
  summary["scenario"] = scenario_json(sc);
  Json derived = derived_json(d);
  summary["derived"] = derived;
  summary["contact_time"] = d.contact_time;
  summary["dt"] = d.dt;
  summary["steps"] = d.steps;
  summary["k_n"] = d.k_n;
  summary["k_t"] = d.k_t;
  summary["gamma_n"] = d.gamma_n;
  summary["gamma_t"] = d.gamma_t;
  summary["threads"] = omp_get_max_threads();

  // --- preparation: settle with the bodies at rest ---
  double max_overlap_run = 0.0;
  {
    Json& prep = summary["preparation"];
    prep["settle"] = sc.preparation.settle;
    if (sc.preparation.settle) {
      const auto t0 = Clock::now();
      sim.freeze_bodies(true);
      const std::uint64_t check_every = std::max<std::uint64_t>(
          1, std::uint64_t(std::llround(sc.preparation.check_interval / d.dt)));
      const std::uint64_t max_steps = std::uint64_t(std::ceil(sc.preparation.max_time / d.dt));
      Progress progress(show, "settling", sc.preparation.max_time);
      bool settled = false;
      std::uint64_t k = 0;
      double ke = 0.0;
      while (k < max_steps) {
        sim.step();
        ++k;
        max_overlap_run = std::max(max_overlap_run, sim.last_forces().max_relative_overlap);
        if (k % check_every == 0) {
          check_blow_up(sim);
          ke = sim.particles().kinetic_energy() / n;
          progress.update(sim.time(), double(k) * n);
          if (sim.time() >= sc.preparation.min_time && ke < sc.preparation.kinetic_energy) {
            settled = true;
            break;
          }
        }
      }
      progress.finish();
      ke = sim.particles().kinetic_energy() / n;
      prep["settled"] = settled;
      prep["time"] = sim.time();
      prep["steps"] = k;
      prep["kinetic_energy_per_particle"] = ke;
      prep["wall_seconds"] = seconds_since(t0);
      prep["particle_steps_per_second"] = double(k) * n / std::max(1e-9, seconds_since(t0));
      if (!settled && !opt.quiet)
        fmt::print(
            stderr,
            "warning: the bed did not settle within preparation.max_time = {} s (kinetic energy "
            "{:.3g} J per particle, criterion {:.3g} J); the run starts from this state\n",
            sc.preparation.max_time, ke, sc.preparation.kinetic_energy);
      sim.freeze_bodies(false);
      sim.reset_clock(0.0);
    }
  }
  write_particle_csv(path("particles_initial.csv"), sim.particles());

  // --- production ---
  std::optional<PaperAnalysis> analysis;
  if (sc.analysis.enabled) {
    const Particles& p = sim.particles();
    analysis.emplace(analysis_params(sc, d), p.id, p.radius);
  }
  Sampler sampler(sim.walls(), analysis ? &*analysis : nullptr);
  StreamingFile series;
  series.open(path("timeseries.csv"));
  series.write(sampler.header(sim.walls()));
  series.write(sampler.row(sim, sim.last_forces().max_relative_overlap));
  double overlap_sum = sim.mean_relative_overlap();
  std::uint64_t overlap_samples = 1;

  std::vector<std::pair<std::uint64_t, double>> snapshots;
  for (double t : sc.output.snapshots)
    snapshots.emplace_back(std::uint64_t(std::llround(t / d.dt)), t);
  std::sort(snapshots.begin(), snapshots.end());
  std::size_t next_snapshot = 0;
  const auto write_due_snapshots = [&](std::uint64_t k) {
    while (next_snapshot < snapshots.size() && snapshots[next_snapshot].first <= k) {
      if (snapshots[next_snapshot].first == k)
        write_particle_csv(path(snapshot_name(snapshots[next_snapshot].second)), sim.particles());
      ++next_snapshot;
    }
  };
  write_due_snapshots(0);

  Progress progress(show, "run", sc.simulation.duration);
  const auto t_prod = Clock::now();
  double max_overlap_sample = 0.0;
  for (std::uint64_t k = 1; k <= d.steps; ++k) {
    sim.step();
    max_overlap_sample = std::max(max_overlap_sample, sim.last_forces().max_relative_overlap);
    if (sim.last_forces().max_relative_overlap > 0.5) check_blow_up(sim);
    if (k % d.sample_every == 0 || k == d.steps) {
      check_blow_up(sim);
      series.write(sampler.row(sim, max_overlap_sample));
      overlap_sum += sim.mean_relative_overlap();
      ++overlap_samples;
      max_overlap_run = std::max(max_overlap_run, max_overlap_sample);
      max_overlap_sample = 0.0;
      progress.update(sim.time(), double(k) * n);
    }
    write_due_snapshots(k);
  }
  progress.finish();
  const double prod_seconds = seconds_since(t_prod);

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
  summary["max_relative_overlap"] = max_overlap_run;
  summary["mean_relative_overlap"] = overlap_sum / double(overlap_samples);
  summary["neighbor_rebuilds"] = sim.neighbors().rebuilds();
  summary["production_wall_seconds"] = prod_seconds;
  summary["particle_steps_per_second"] = n * double(d.steps) / std::max(prod_seconds, 1e-9);
  summary["wall_seconds"] = seconds_since(t_start);
  write_file_atomically(path("summary.json"), summary.dump());
  return summary;
}

}  // namespace demix
