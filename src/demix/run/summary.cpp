#include "demix/run/summary.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "demix/scenario/scenario_json.hpp"

namespace demix {

namespace {

/// The derived values, whole and the main ones at the top level.
void add_derived(Json& s, const Derived& d) {
  s["derived"] = derived_json(d);
  s["contact_time"] = d.contact_time;
  s["dt"] = d.dt;
  s["steps"] = d.steps;
  for (const char* k : {"k_n", "k_t", "gamma_n", "gamma_t"})  // the law's, if it has them
    if (const auto v = d.law_value(k)) s[k] = *v;
}

Json preparation_json(const Scenario::Preparation& prep, const RunProgress& p, double n) {
  Json j = Json::object();
  j["settle"] = prep.settle;
  if (!prep.settle) return j;
  j["settled"] = p.settled;
  j["time"] = p.preparation_time;
  j["steps"] = p.preparation_steps;
  j["kinetic_energy_per_particle"] = p.preparation_kinetic_energy;
  j["wall_seconds"] = p.preparation_wall_seconds;
  j["particle_steps_per_second"] =
      double(p.preparation_steps) * n / std::max(1e-9, p.preparation_wall_seconds);
  return j;
}

/// The paper's measures of the whole run (docs/analysis.md): every measure
/// summary.json reports goes here.
void add_measures(Json& s, const PaperAnalysis& analysis) {
  const PbResult pb = analysis.pb();
  s["P_B"] = pb.pb;
  s["P_B_x"] = pb.pb_x;
  s["P_B_y"] = pb.pb_y;
  s["P_B_z"] = pb.pb_z;
  s["analysis"] = analysis.report();  // the size classes; measures undefined, and why
}

/// phase_locked.csv: the period and instants of its rows, or why there is none.
Json phase_locked_json(const PhaseLock& lock, const RunProgress& p) {
  Json j = Json::object();
  if (!lock.periodic) {
    j["file"] = Json();
    j["reason"] = lock.reason;
    return j;
  }
  j["file"] = "phase_locked.csv";
  j["period"] = lock.period;
  j["start"] = lock.start;
  j["rows"] = p.phase_locked_rows;
  j["phase"] = fmt::format(
      "every moving body in its pose of t = {:g} s (a triangle motion at the start of its "
      "stroke), at t = {:g} + k {:g} s",
      lock.start, lock.start, lock.period);
  return j;
}

void add_final_state(Json& s, const RunRecord& r) {
  const RunProgress& p = r.progress;
  s["final_time"] = r.sim.time();
  s["final_kinetic_energy"] = r.sim.particles().kinetic_energy();
  s["final_rotational_energy"] = r.sim.particles().rotational_energy();
  s["max_relative_overlap"] = p.max_overlap_run;
  s["mean_relative_overlap"] = p.overlap_sum / double(p.overlap_samples);
  s["neighbor_rebuilds"] = r.sim.neighbors().rebuilds();
}

/// The load imbalance: max/mean particles per rank, its least, mean and
/// largest over the list rebuilds (1 for a serial run); under mpirun, where
/// each rank's time went.
void add_decomposition(Json& s, const RunRecord& r) {
  Json b = Json::object();
  const parallel::Imbalance* i = r.imbalance;
  const bool seen = i && i->samples > 0;
  b["min"] = seen ? i->min : 1.0;
  b["mean"] = seen ? i->mean() : 1.0;
  b["max"] = seen ? i->max : 1.0;
  b["samples"] = std::uint64_t(seen ? i->samples : 0);
  b["rebalances"] = std::uint64_t(i ? i->rebalances : 0);
  s["load_imbalance"] = b;
  if (const parallel::RankTimes* t = r.rank_times; t && !t->compute_s.empty()) {
    const auto list = [](const std::vector<double>& v) {
      return Json(Json::Array(v.begin(), v.end()));
    };
    Json times = Json::object();
    times["compute_s"] = list(t->compute_s);
    times["waiting_s"] = list(t->waiting_s);
    times["between_steps_s"] = list(t->between_steps_s);
    s["rank_times"] = times;
  }
}

void add_timing(Json& s, const RunRecord& r) {
  const double production = r.progress.production_wall_seconds;
  const double n = double(r.sim.particles().size());
  s["production_wall_seconds"] = production;
  s["particle_steps_per_second"] = n * double(r.derived.steps) / std::max(production, 1e-9);
  s["wall_seconds"] = r.wall_seconds;
}

/// `threads`: the most a step used; `thread_choice`: how they were chosen.
void add_threads(Json& s, const ThreadRecord& t) {
  s["threads"] = t.max;
  Json c = Json::object();
  c["tuned"] = t.tuned;
  Json steps = Json::array(), rates = Json::array();
  for (std::uint64_t n : t.steps_at)
    steps.push_back(n);
  for (double r : t.rates)
    rates.push_back(r);
  c["steps_at"] = steps;
  c["switches"] = t.switches;
  if (t.tuned) c["steps_per_second_at"] = rates;
  s["thread_choice"] = c;
}

}  // namespace

Json run_summary(const RunRecord& r) {
  Json s = Json::object();
  s["demix_version"] = DEMIX_VERSION;
  Scenario echoed = r.scenario;  // the folder written to, which --out may have changed
  echoed.output.dir = r.dir;
  s["scenario_file"] = r.scenario.file;
  s["scenario"] = scenario_json(echoed);
  add_derived(s, r.derived);
  add_threads(s, r.threads);
  s["ranks"] = r.ranks;
  s["threads_per_rank"] = r.threads.max;
  add_decomposition(s, r);
  s["preparation"] =
      preparation_json(r.scenario.preparation, r.progress, double(r.sim.particles().size()));
  if (r.vtk) s["vtk_files"] = std::uint64_t(r.vtk->size());
  if (r.analysis) add_measures(s, *r.analysis);
  if (r.phase_lock) s["phase_locked"] = phase_locked_json(*r.phase_lock, r.progress);
  add_final_state(s, r);
  add_timing(s, r);
  return s;
}

}  // namespace demix
