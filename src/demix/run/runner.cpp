#include "demix/run/runner.hpp"

#include "demix/scenario/meshes.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <utility>

#include "demix/analysis/paper_analysis.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/folder_lock.hpp"
#include "demix/io/particle_csv.hpp"
#include "demix/io/progress.hpp"
#include "demix/io/vtk.hpp"
#include "demix/parallel/comm.hpp"
#include "demix/parallel/ranks.hpp"
#include "demix/run/blow_up.hpp"
#include "demix/run/checkpoint.hpp"
#include "demix/run/stop_signal.hpp"
#include "demix/run/summary.hpp"
#include "demix/run/thread_tuner.hpp"
#include "demix/run/time_series.hpp"
#include "demix/run/trigger.hpp"
#include "demix/scenario/setup.hpp"

namespace demix {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Phase = RunProgress::Phase;

/// What may hold a run's folder, for the message that refuses a second one.
constexpr const char* kRunFolderHolder =
    "a run or a resume of it; the ranks of a killed mpirun go on to the run's end";

/// The folder for the run's outputs, claimed for this process; an earlier run
/// there is refused unless overwriting was asked for.
FolderLock prepare_output_dir(const std::string& dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw RunError(fmt::format("output folder {} exists and is not a folder", dir), kExitBadInput);
  fs::create_directories(dir, ec);
  if (ec) throw RunError(fmt::format("cannot create the output folder {}: {}", dir, ec.message()));
  FolderLock claim(dir, kRunFolderHolder);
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
  return claim;
}

/// Wall-clock seconds of a part of the run over all its sessions: what the
/// checkpoint recorded of the earlier ones, plus this session's.
struct WallTime {
  double before = 0.0;
  Clock::time_point start = Clock::now();
  double seconds() const {
    return before + std::chrono::duration<double>(Clock::now() - start).count();
  }
};

/// Something done after steps: what (action) and when (trigger).
struct Observer {
  Trigger when;
  std::function<void(const StepInfo&)> action;
};

/// One phase of the run. Both phases run the same step loop (Run::advance);
/// they differ in their end, their start and what observes them.
struct PhasePlan {
  PhasePlan(Phase p, const char* what, double seconds, std::uint64_t steps)
      : phase(p), label(what), duration(seconds), max_steps(steps) {}
  Phase phase;
  const char* label;                    ///< for the progress display
  double duration;                      ///< s, for the progress display
  std::uint64_t max_steps;              ///< the phase ends with this step at the latest
  Trigger end_test = Trigger::never();  ///< when to ask `ended`
  std::function<bool()> ended;          ///< the phase's own end condition, if any
  std::function<void()> begin;          ///< a fresh start, before step 0 is observed
  std::vector<Observer> observers;      ///< fire in this order after each step
};

/// A run: its set-up, state and outputs, and the phases that advance it.
class Run {
 public:
  Run(const Scenario& sc, const RunOptions& opt, Prepared prepared);
  Run(const Run&) = delete;  // observers and the guard point into it
  Run& operator=(const Run&) = delete;

  /// A new run: the output folder (an earlier run is refused unless --overwrite).
  void create_folder();
  /// A resumed run: the state of the checkpoint, the outputs it had written.
  void restore(Checkpoint&& c);
  /// Under mpirun: the ranks step the run's state from now on.
  void attach(parallel::Ranks& ranks) {
    ranks_ = &ranks;
    sim_.attach(&ranks);
  }

  Phase phase() const { return prog_.phase; }
  /// The preparation: the bed settles with the bodies at rest, then the
  /// clock restarts at t = 0.
  void settle();
  /// The production: from t = 0 (the initial state written) to the end.
  void produce();
  /// The final outputs and summary.json; the checkpoint goes.
  Json finish();

 private:
  PhasePlan preparation_plan();
  PhasePlan production_plan();
  void advance(PhasePlan& plan);
  std::uint64_t run_length(const PhasePlan& plan, std::uint64_t step) const;
  void tune_threads(std::uint64_t steps);
  void end_preparation();
  void start_production();

  // Observers.
  void write_sample();
  void write_phase_locked();
  void write_snapshots(std::uint64_t k);
  void save_checkpoint();
  Observer checkpoint_observer(std::uint64_t unit);
  Observer progress_observer();

  std::string path(const std::string& f) const { return (fs::path(dir_) / f).string(); }
  void open_vtk();
  [[noreturn]] void stopped(int sig) const;

  const Scenario& sc_;
  const RunOptions& opt_;
  const std::string dir_;
  FolderLock claim_;  ///< on dir_, from create_folder or restore to the end
  const bool show_;   ///< the progress display
  WallTime wall_;     ///< of the whole run
  WallTime phase_wall_;
  const Derived d_;
  Simulation sim_;
  const double n_;  ///< particles
  RunProgress prog_;
  Checkpointer checkpoints_;
  BlowUpGuard guard_;
  std::optional<PaperAnalysis> analysis_;
  Sampler sampler_;
  const PhaseLock lock_;  ///< the bodies' common period: phase_locked.csv
  StreamingFile series_;
  std::vector<std::pair<std::uint64_t, double>> snapshots_;  ///< (step, time), sorted
  std::optional<VtkSeries> vtk_;
  Progress progress_{false, "", 0.0};
  std::uint64_t first_step_ = 0;     ///< of this session in the phase
  std::optional<Phase> resumed_in_;  ///< the phase a checkpoint resumes, until it runs
  // The thread count: fixed (--threads, OMP_NUM_THREADS) or chosen while the
  // run goes on (thread_tuner.hpp); either way the results are the same bits.
  const int max_threads_ = omp_get_max_threads();
  std::optional<ThreadTuner> tuner_;
  int threads_now_ = max_threads_;
  std::vector<std::uint64_t> steps_at_;  ///< this session's steps by thread count - 1
  std::uint64_t session_steps_ = 0;
  parallel::Ranks* ranks_ = nullptr;  ///< under mpirun
};

std::optional<PaperAnalysis> make_analysis(const Scenario& sc, const Derived& d,
                                           const Particles& p) {
  if (!sc.analysis.enabled) return std::nullopt;
  return PaperAnalysis(analysis_params(sc, d), p.id, p.radius);
}

Run::Run(const Scenario& sc, const RunOptions& opt, Prepared prepared)
    : sc_(sc),
      opt_(opt),
      dir_(opt.out_dir.empty() ? sc.output.dir : opt.out_dir),
      show_(!opt.quiet && Progress::stdout_is_terminal()),
      d_(std::move(prepared.derived)),
      sim_(std::move(prepared.particles), make_walls(sc), make_config(sc, d_)),
      n_(double(sim_.particles().size())),
      checkpoints_(dir_, opt.source, d_, sc.output.checkpoint_interval),
      guard_(sim_, sc.simulation.max_overlap, checkpoints_),
      // Set up before the preparation (its particle pick and histogram do not
      // depend on the order or the positions of the particles), so that a bad
      // analysis is refused before the folder is touched.
      analysis_(make_analysis(sc, d_, sim_.particles())),
      sampler_(sim_.walls(), analysis_ ? &*analysis_ : nullptr),
      lock_(find_phase_lock(sim_.walls().bodies(), sc.simulation.duration)) {
  for (double t : sc.output.snapshots)
    snapshots_.emplace_back(std::uint64_t(std::llround(t / d_.dt)), t);
  std::sort(snapshots_.begin(), snapshots_.end());
  if (opt.threads == 0 && std::getenv("OMP_NUM_THREADS") == nullptr && max_threads_ > 1) {
    tuner_.emplace(max_threads_);
    // The tuner's first window is one thread's, from the first step on.
    omp_set_num_threads(threads_now_ = tuner_->threads());
  }
  steps_at_.assign(std::size_t(max_threads_), 0);
}

void Run::create_folder() {
  claim_ = prepare_output_dir(dir_, opt_.overwrite);
  // An earlier run's phase-locked rows must not stand beside this run's
  // outputs (this run may have no period).
  std::error_code ec;
  fs::remove(path("phase_locked.csv"), ec);
  open_vtk();
}

void Run::open_vtk() {
  if (sc_.output.vtk_interval > 0.0) vtk_.emplace(dir_);
}

void Run::restore(Checkpoint&& c) {
  claim_ = FolderLock(dir_, kRunFolderHolder);
  std::error_code ec;
  if (fs::exists(path("summary.json"), ec))  // the other process finished it meanwhile
    throw RunError(fmt::format("{}: the run is complete (summary.json exists)", dir_),
                   kExitBadInput);
  if (c.derived_fingerprint != derived_fingerprint(d_))
    throw InputError(fmt::format(
        "{}: the scenario no longer resolves to the run's values (dt, stiffness, particles): "
        "was its particle file changed?",
        checkpoints_.path()));
  restore_simulation(sim_, std::move(c.simulation), checkpoints_.path());
  sim_.state_replaced();
  prog_ = c.progress;
  wall_.before = prog_.wall_seconds;
  resumed_in_ = prog_.phase;
  if (!opt_.quiet)
    fmt::print("resuming {} at t = {:.6g} s of the {}, step {}\n", dir_, sim_.time(),
               prog_.phase == Phase::kPreparation ? "preparation" : "production", prog_.step);
  std::fflush(stdout);  // seen even if this session is killed too
  open_vtk();
  if (prog_.phase != Phase::kProduction) return;
  if (analysis_) {
    if (!c.analysis)
      throw InputError(
          fmt::format("{}: the checkpoint holds no analysis state", checkpoints_.path()));
    restore_analysis(*analysis_, std::move(*c.analysis), checkpoints_.path());
  }
  if (vtk_) vtk_->restore(std::move(c.vtk_moments));
  reopen_timeseries(series_, path("timeseries.csv"), prog_.timeseries_bytes);
}

// --- the phases ---

/// The step loop of every phase. A phase started afresh begins (plan.begin)
/// and is observed at step 0; a resumed one continues after its checkpoint's
/// step. The steps go in runs (run_length): up to the next step at which the
/// end condition is tested or an observer may fire by its schedule. After
/// each run the end condition is tested on its schedule, then the blow-up
/// guard looks at the last force pass (a run stops at a step beyond the
/// guard's overlap), then every observer whose trigger says so fires, in
/// order. An observer never sees a step after the last.
void Run::advance(PhasePlan& plan) {
  const bool fresh = std::exchange(resumed_in_, std::nullopt) != plan.phase;
  progress_ = Progress(show_, plan.label, plan.duration);
  if (fresh && plan.begin) plan.begin();
  first_step_ = prog_.step;
  const auto notify = [&](const StepInfo& s) {
    guard_.quick_check();  // at every step asked, before the observers
    for (Observer& o : plan.observers)
      if (o.when(s)) o.action(s);
  };
  if (fresh) notify({0, false});
  for (std::uint64_t k = prog_.step; k < plan.max_steps;) {
    const Simulation::Advanced run = sim_.advance(run_length(plan, k), guard_.overlap_limit());
    tune_threads(run.steps);
    prog_.step = k += run.steps;
    prog_.max_overlap_sample = std::max(prog_.max_overlap_sample, run.max_relative_overlap);
    StepInfo now{k, k == plan.max_steps};
    if (plan.ended && plan.end_test(now) && plan.ended()) now.last = true;
    notify(now);
    if (now.last) break;
  }
  progress_.finish();
}

/// The steps after `step` that may run before anything looks at the state:
/// to the next step of the end test's or an observer's schedule, the
/// phase's end, at most kMaxRun and about kRunParticleSteps particle-steps
/// (a stop request and the progress display wait for a run's end), one
/// while a thread tuner's probe that may end early runs (it times each
/// step: ThreadTuner::wants_every_step).
std::uint64_t Run::run_length(const PhasePlan& plan, std::uint64_t step) const {
  constexpr std::uint64_t kMaxRun = 16, kRunParticleSteps = std::uint64_t(1) << 20;
  if (tuner_ && tuner_->wants_every_step()) return 1;
  std::uint64_t next = std::min(plan.max_steps, plan.end_test.next_from(step + 1));
  for (const Observer& o : plan.observers)
    next = std::min(next, o.when.next_from(step + 1));
  const std::uint64_t cap = std::clamp<std::uint64_t>(
      std::uint64_t(double(kRunParticleSteps) / std::max(n_, 1.0)), 1, kMaxRun);
  return std::min(next - step, cap);
}

/// After each run of steps: counts them, and lets the tuner change the
/// thread count for the next ones.
void Run::tune_threads(std::uint64_t steps) {
  steps_at_[std::size_t(threads_now_ - 1)] += steps;
  session_steps_ += steps;
  if (!tuner_) return;
  const int t = tuner_->update(session_steps_, wall_.seconds());
  if (t != threads_now_) omp_set_num_threads(threads_now_ = t);
}

PhasePlan Run::preparation_plan() {
  const Scenario::Preparation& prep = sc_.preparation;
  const std::uint64_t check_every = steps_in(prep.check_interval, d_.dt);
  PhasePlan p(Phase::kPreparation, "settling", prep.max_time,
              std::uint64_t(std::ceil(prep.max_time / d_.dt)));
  p.begin = [this] { sim_.freeze_bodies(true); };
  p.end_test = Trigger::periodic(check_every);
  p.ended = [this, &prep] {
    prog_.settled = sim_.time() >= prep.min_time &&
                    sim_.particles().kinetic_energy() / n_ < prep.kinetic_energy;
    return prog_.settled;
  };
  p.observers.push_back(
      {Trigger::periodic(check_every), [this](const StepInfo&) { guard_.check(); }});
  p.observers.push_back(checkpoint_observer(check_every));
  if (show_) p.observers.push_back(progress_observer());
  return p;
}

void Run::settle() {
  phase_wall_ = WallTime{prog_.preparation_wall_seconds};
  PhasePlan plan = preparation_plan();
  advance(plan);
  end_preparation();
}

void Run::end_preparation() {
  prog_.preparation_steps = prog_.step;
  prog_.preparation_time = sim_.time();
  prog_.preparation_kinetic_energy = sim_.particles().kinetic_energy() / n_;
  prog_.preparation_wall_seconds = phase_wall_.seconds();
  if (!prog_.settled && !opt_.quiet)
    fmt::print(stderr,
               "warning: the bed did not settle within preparation.max_time = {} s (kinetic energy "
               "{:.3g} J per particle, criterion {:.3g} J); the run starts from this state\n",
               sc_.preparation.max_time, prog_.preparation_kinetic_energy,
               sc_.preparation.kinetic_energy);
  sim_.freeze_bodies(false);
  sim_.reset_clock(0.0);
}

PhasePlan Run::production_plan() {
  PhasePlan p(Phase::kProduction, "run", sc_.simulation.duration, d_.steps);
  p.begin = [this] { start_production(); };
  const Trigger samples = Trigger::periodic(d_.sample_every) | Trigger::last();
  std::vector<std::uint64_t> snapshot_steps;
  for (const auto& s : snapshots_)
    snapshot_steps.push_back(s.first);
  p.observers.push_back({samples, [this](const StepInfo&) { guard_.check(); }});
  p.observers.push_back({samples, [this](const StepInfo&) { write_sample(); }});
  if (lock_.periodic)
    p.observers.push_back({Trigger::on(phase_locked_steps(lock_, d_, sc_.simulation.duration)),
                           [this](const StepInfo&) { write_phase_locked(); }});
  p.observers.push_back({Trigger::on(std::move(snapshot_steps)),
                         [this](const StepInfo& s) { write_snapshots(s.step); }});
  if (vtk_)
    p.observers.push_back(
        {Trigger::periodic(steps_in(sc_.output.vtk_interval, d_.dt)),
         [this](const StepInfo&) { vtk_->write(sim_.particles(), sim_.walls(), sim_.time()); }});
  p.observers.push_back(checkpoint_observer(d_.sample_every));
  if (show_) p.observers.push_back(progress_observer());
  return p;
}

void Run::produce() {
  phase_wall_ = WallTime{prog_.production_wall_seconds};
  PhasePlan plan = production_plan();
  advance(plan);
  if (vtk_) vtk_->finish();
  prog_.production_wall_seconds = phase_wall_.seconds();
}

/// t = 0 of the production: the initial state, the time series' header.
void Run::start_production() {
  write_particle_csv(path("particles_initial.csv"), sim_.particles());
  series_.open(path("timeseries.csv"));
  series_.write(sampler_.header(sim_.walls()));
  prog_.phase = Phase::kProduction;
  prog_.step = 0;
  // The preparation's overlaps count in the run's largest; the row of t = 0
  // shows the state's own.
  prog_.max_overlap_run = std::max(prog_.max_overlap_run, prog_.max_overlap_sample);
  prog_.max_overlap_sample = sim_.last_forces().max_relative_overlap;
}

Json Run::finish() {
  write_particle_csv(path("particles_final.csv"), sim_.particles());
  series_.commit();
  if (analysis_) analysis_->write_files(dir_);
  if (lock_.periodic)
    write_file_atomically(path("phase_locked.csv"),
                          sampler_.phase_header(sim_.walls()) + prog_.phase_locked);
  const Json summary =
      run_summary({sc_,
                   dir_,
                   d_,
                   prog_,
                   sim_,
                   analysis_ ? &*analysis_ : nullptr,
                   vtk_ ? &vtk_->moments() : nullptr,
                   &lock_,
                   {max_threads_, tuner_.has_value(), steps_at_, tuner_ ? tuner_->switches() : 0,
                    tuner_ ? tuner_->rates() : std::vector<double>{}},
                   wall_.seconds(),
                   ranks_ ? ranks_->share().ranks() : 1,
                   ranks_ ? &ranks_->share().imbalance() : nullptr,
                   ranks_ ? &ranks_->share().times() : nullptr});
  write_file_atomically(path("summary.json"), summary.dump());
  checkpoints_.remove();  // the run is complete: nothing left to resume
  return summary;
}

// --- the observers ---

/// A row of timeseries.csv (the analysis sampled with it), and the overlaps.
void Run::write_sample() {
  series_.write(sampler_.row(sim_, prog_.max_overlap_sample));
  series_.flush();  // a row per sample: progress is visible, little is lost on a crash
  prog_.overlap_sum += sim_.mean_relative_overlap();
  ++prog_.overlap_samples;
  prog_.max_overlap_run = std::max(prog_.max_overlap_run, prog_.max_overlap_sample);
  prog_.max_overlap_sample = 0.0;
}

/// A row of phase_locked.csv, kept with the run's progress (and so in its
/// checkpoints) until the file is written at the end.
void Run::write_phase_locked() {
  prog_.phase_locked += sampler_.phase_row(sim_, prog_.phase_locked_rows);
  ++prog_.phase_locked_rows;
}

/// particles_t<time>.csv of the snapshot times that fall on step k.
void Run::write_snapshots(std::uint64_t k) {
  while (prog_.next_snapshot < snapshots_.size() && snapshots_[prog_.next_snapshot].first <= k) {
    const auto& [step, t] = snapshots_[prog_.next_snapshot];
    if (step == k)
      write_particle_csv(path(fmt::format("particles_t{:g}.csv", t)), sim_.particles());
    ++prog_.next_snapshot;
  }
}

/// A checkpoint of the state now, which passed the blow-up guard. The
/// analysis and the ParaView series exist from t = 0 of the production.
void Run::save_checkpoint() {
  guard_.check();
  series_.sync();
  prog_.timeseries_bytes = std::uint64_t(series_.size());
  prog_.wall_seconds = wall_.seconds();
  const bool production = prog_.phase == Phase::kProduction;
  (production ? prog_.production_wall_seconds : prog_.preparation_wall_seconds) =
      phase_wall_.seconds();
  checkpoints_.write(prog_, sim_, production && analysis_ ? &analysis_->state() : nullptr,
                     production && vtk_ ? &vtk_->moments() : nullptr);
}

/// Checkpoints at the phase's start, every output.checkpoint_interval (in
/// steps a multiple of `unit`: the phase's samples or settling checks) and
/// when a SIGINT or SIGTERM asks the run to stop, which it then does. Never
/// after a phase's last step: a resumed run then always takes a step before
/// it reads last_forces(), which a checkpoint does not hold.
Observer Run::checkpoint_observer(std::uint64_t unit) {
  return {
      (Trigger::start() | Trigger::periodic(checkpoints_.every(unit)) | Trigger::stop_requested()) &
          !Trigger::last(),
      [this](const StepInfo&) {
        save_checkpoint();
        if (const int sig = stop_signal()) stopped(sig);
      }};
}

/// The progress display, a few times a second of wall-clock time.
Observer Run::progress_observer() {
  return {Trigger::wall_clock(0.25), [this](const StepInfo& s) {
            progress_.update(sim_.time(), double(s.step - first_step_) * n_);
          }};
}

/// Stops the run politely after a signal: the checkpoint is written, the
/// time series synced (timeseries.csv.part holds every sample so far).
void Run::stopped(int sig) const {
  throw RunError(fmt::format("{} at t = {:.6g} s; the run's state is saved. Continue "
                             "it with: demix resume {}",
                             stop_signal_name(sig), sim_.time(), dir_),
                 stop_exit_code(sig));
}

// Under mpirun every rank steps its share; rank 0 runs the run over the
// whole system, the others follow its commands. Rank 0 alone places the
// particles (prepare) and holds them; the others get the run's configuration
// from it, and their share of the particles at the first step.

/// What validate checks, too; under mpirun on rank 0, which then hands the
/// configuration to the other ranks, or word that it failed.
Prepared prepare_for_ranks(const Scenario& sc) {
  if (!parallel::active()) return prepare(sc);
  Prepared p;
  try {
    p = prepare(sc);
  } catch (...) {
    parallel::from_rank0(std::nullopt);  // the others stop; this rank says why
    throw;
  }
  parallel::Bytes config;
  parallel::Packer(config).put(make_config(sc, p.derived));
  parallel::from_rank0(config);
  return p;
}

/// When and on what the ranks' subdomains are cut anew (neighbor.rebalance_*).
parallel::Rebalance rebalance(const Scenario& sc) {
  return {sc.neighbor.rebalance_imbalance, sc.neighbor.rebalance_by == BalanceBy::kTime};
}

/// The ranks other than 0: their share of the run, until rank 0 stops them.
void serve_rank0(const Scenario& sc) {
  const std::optional<parallel::Bytes> config = parallel::from_rank0(std::nullopt);
  if (!config) return;  // rank 0 could not set the run up, and says why
  static_assert(std::is_trivially_copyable_v<SimulationConfig>);
  parallel::Ranks ranks(make_walls(sc), parallel::Unpacker(*config).get<SimulationConfig>(),
                        rebalance(sc));
  ranks.serve();
}

/// The run, fresh or resumed from a checkpoint: set up, then the same phases.
Json run(const Scenario& sc, const RunOptions& opt, Checkpoint* resume) {
  const StopSignalScope signals;  // SIGINT, SIGTERM: stop at the next step, saved
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  if (parallel::rank() != 0) {
    serve_rank0(sc);
    return Json::object();
  }
  if (!opt.quiet)
    for (const std::string& w : mesh_warnings(sc))
      fmt::print(stderr, "warning: {}\n", w);
  Prepared prepared = prepare_for_ranks(sc);
  std::optional<parallel::Ranks> ranks;
  if (parallel::active())
    ranks.emplace(make_walls(sc), make_config(sc, prepared.derived), rebalance(sc));
  Run r(sc, opt, std::move(prepared));
  if (ranks) r.attach(*ranks);
  if (resume)
    r.restore(std::move(*resume));
  else
    r.create_folder();
  if (r.phase() == Phase::kPreparation && sc.preparation.settle) r.settle();
  r.produce();
  return r.finish();
}

}  // namespace

Json run_scenario(const Scenario& sc, const RunOptions& opt) {
  return run(sc, opt, nullptr);
}

namespace {

/// The checkpoint a resume continues from, or nothing if the run is complete.
std::optional<Checkpoint> checkpoint_to_resume(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(fmt::format("{}: no such run folder", dir));
  if (fs::exists(fs::path(dir) / "summary.json", ec)) return std::nullopt;
  const std::string file = (fs::path(dir) / kCheckpointFile).string();
  if (!fs::exists(file, ec))
    throw InputError(fmt::format(
        "{}: no checkpoint: the run stopped before its first one; start it again with demix run "
        "... --overwrite",
        dir));
  return read_checkpoint(file);
}

/// Under mpirun the other ranks need only the run's scenario: rank 0 reads
/// the checkpoint and hands them its source (or word that there is none).
std::optional<ScenarioSource> share_source(const ScenarioSource* source) {
  std::optional<parallel::Bytes> bytes;
  if (source) {
    ByteWriter w;
    put_source(w, *source);
    bytes.emplace(w.bytes().begin(), w.bytes().end());
  }
  bytes = parallel::from_rank0(bytes);
  if (!bytes) return std::nullopt;
  ByteReader r(std::string_view(bytes->data(), bytes->size()));
  return get_source(r);
}

}  // namespace

std::optional<ScenarioSource> load_scenario_for_ranks(const std::string& file,
                                                      const std::vector<std::string>& sets) {
  if (!parallel::active()) return load_scenario_source(file, sets);
  if (parallel::rank() != 0) return share_source(nullptr);
  std::optional<ScenarioSource> source;
  try {
    source = load_scenario_source(file, sets);
    (void)source->read();  // its errors too are rank 0's alone
  } catch (...) {
    share_source(nullptr);  // the others stop; this rank says why
    throw;
  }
  share_source(&*source);
  return source;
}

std::optional<Json> resume_run(const std::string& dir, const RunOptions& opt) {
  if (parallel::rank() != 0) {
    const std::optional<ScenarioSource> source = share_source(nullptr);
    if (source) run(source->read(), opt, nullptr);
    return Json::object();  // rank 0 speaks for the run
  }
  std::optional<Checkpoint> c;
  try {
    c = checkpoint_to_resume(dir);
  } catch (...) {
    if (parallel::active()) share_source(nullptr);  // the others stop; this rank says why
    throw;
  }
  if (parallel::active()) share_source(c ? &c->source : nullptr);
  if (!c) return std::nullopt;
  const Scenario sc = c->source.read();
  RunOptions o = opt;
  o.out_dir = dir;
  o.source = &c->source;
  return run(sc, o, &*c);
}

}  // namespace demix
