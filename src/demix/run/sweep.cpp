#include "demix/run/sweep.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/json.hpp"
#include "demix/io/progress.hpp"
#include "demix/run/stop_signal.hpp"
#include "demix/run/study_folder.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// While a session runs, study.json is rewritten this often (s), so that its
/// wall time is current to within this even when the session is killed.
constexpr double kRecordEvery = 2.0;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// Splits at the commas outside brackets, braces and quotes.
std::vector<std::string> split_top_level(const std::string& text) {
  std::vector<std::string> parts(1);
  int depth = 0;
  char quote = 0;
  for (const char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth == 0) {
      parts.emplace_back();
      continue;
    }
    parts.back() += c;
  }
  return parts;
}

/// A value as part of a folder name.
std::string folder_text(const std::string& value) {
  std::string s;
  for (const char c : value)
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-'
             ? c
             : '_';
  return s;
}

/// The key of a "section.key=value" --set.
std::string key_of(const std::string& set) {
  return trim(set.substr(0, set.find('=')));
}

}  // namespace

Vary parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  const std::string key = eq == std::string::npos ? "" : trim(text.substr(0, eq));
  if (key.empty() || key.find_first_of(" \t,") != std::string::npos)
    throw InputError(fmt::format("--vary {}: expected section.key=v1,v2,...", text));
  Vary v{key, {}};
  std::set<std::string> seen;
  for (const std::string& part : split_top_level(text.substr(eq + 1))) {
    const std::string value = trim(part);
    if (value.empty())
      throw InputError(
          fmt::format("--vary {}: {} has an empty value (an empty list, or two "
                      "commas in a row)",
                      text, key));
    if (!seen.insert(value).second)
      throw InputError(fmt::format("--vary {}: {} takes the value {} twice", text, key, value));
    v.values.push_back(value);
  }
  return v;
}

std::vector<GridPoint> sweep_grid(const std::vector<Vary>& vary) {
  std::vector<GridPoint> points(1);
  for (const Vary& v : vary) {
    std::vector<GridPoint> next;
    for (const GridPoint& p : points)
      for (const std::string& value : v.values) {
        GridPoint q = p;
        q.values.emplace_back(v.key, value);
        next.push_back(q);
      }
    points = next;
  }
  std::set<std::string> taken;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::string label;
    for (const auto& [key, value] : points[i].values)
      label += (label.empty() ? "" : ",") + key + "=" + folder_text(value);
    if (!taken.insert(label).second) label += fmt::format("~{}", i);
    taken.insert(label);
    points[i].label = label;
  }
  return points;
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

Schedule schedule_runs(std::size_t runs, int cores, int jobs, int threads) {
  Schedule s;
  s.cores = std::max(1, cores);
  const int n = int(std::max<std::size_t>(1, runs));
  if (jobs > 0) {
    s.jobs = std::min(jobs, n);
  } else if (n <= s.cores) {
    s.jobs = n;
  } else {
    s.jobs = s.cores;
    while (n % s.jobs != 0 && n % s.jobs < s.cores)
      ++s.jobs;
  }
  s.threads = threads > 0 ? threads : std::max(1, s.cores / s.jobs);
  return s;
}

namespace {

/// The scenario of a run; an error in a value of the grid names its --vary
/// (the reader names it as a --set). With `prepared`, also everything `demix
/// run` checks before its first step (setup.hpp, prepare()), so that a value
/// the run would refuse is refused before the study starts.
Scenario read_point(const std::string& scenario, const std::vector<std::string>& sets,
                    const GridPoint& point, bool prepared) {
  try {
    Scenario sc = read_scenario_file(scenario, sets);
    if (prepared) (void)prepare(sc);
    return sc;
  } catch (const InputError& e) {
    std::string what = e.what();
    for (const auto& [key, value] : point.values) {
      const std::string set = fmt::format("--set {}={}", key, value);
      if (const auto at = what.find(set); at != std::string::npos)
        what.replace(at, set.size(), fmt::format("--vary {} (value {})", key, value));
    }
    throw InputError(what, e.excerpt());
  }
}

}  // namespace

std::vector<StudyRun> plan_runs(const StudyOptions& o, const StudyDesign& design) {
  if (o.seeds < 1) throw InputError(fmt::format("--seeds {}: must be at least 1", o.seeds));
  std::set<std::string> varied;
  for (const Vary& v : o.vary)
    if (!varied.insert(v.key).second)
      throw InputError(fmt::format("--vary {}: the key is varied twice", v.key));
  for (const std::string& s : o.overrides)
    if (varied.count(key_of(s)))
      throw InputError(fmt::format("--set {}: {} is also varied (--vary)", s, key_of(s)));
  if (o.seeds > 1 && varied.count("simulation.seed"))
    throw InputError(
        "--vary simulation.seed with --seeds > 1: the seeds are simulation.seed + 0, 1, ...; "
        "vary one or the other");
  std::vector<StudyRun> runs;
  for (int k = 0; k < o.seeds; ++k)
    for (std::size_t p = 0; p < design.points.size(); ++p) {
      StudyRun r;
      r.point = p;
      r.seed_index = k;
      const GridPoint& point = design.points[p];
      for (const auto& [key, value] : point.values)
        r.sets.push_back(key + "=" + value);
      r.sets.insert(r.sets.end(), design.extra_sets.begin(), design.extra_sets.end());
      r.sets.insert(r.sets.end(), o.overrides.begin(), o.overrides.end());
      // Reading it checks every value (unknown keys, types, ranges): exit 2.
      // The first seed's run is also prepared (particles placed, the time step
      // and the law derived): the checks that depend on the grid's values.
      const std::uint64_t base = read_point(o.scenario, r.sets, point, k == 0).simulation.seed;
      r.seed = base + std::uint64_t(k);
      r.name = point.label;
      if (o.seeds > 1) {
        r.sets.push_back(fmt::format("simulation.seed={}", r.seed));
        (void)read_scenario_file(o.scenario, r.sets);
        r.name += fmt::format("/seed{}", k);
      }
      runs.push_back(r);
    }
  return runs;
}

namespace {

// --- the child processes: the runs and the figures ---

/// A process of the study.
struct Child {
  std::string name;  ///< "mu0.2/seed1", ..., "figures"
  std::string dir, log;
  std::vector<std::string> args;
  bool kept = false;  ///< complete in an earlier session: not started again
  pid_t pid = -1;
  int status = -1;  ///< its exit code once it ended (128 + the signal that killed it)
  Clock::time_point start, end;
  double wall_before = 0.0;  ///< s of this run in the study's earlier sessions

  bool started() const { return pid >= 0; }
  bool running() const { return started() && status < 0; }
  bool ok() const { return kept || status == 0; }
  double wall_seconds() const {
    if (!started()) return wall_before;
    return wall_before +
           std::chrono::duration<double>((running() ? Clock::now() : end) - start).count();
  }
};

/// Starts `args` with stdout and stderr into `log` (appended to, or replaced),
/// after a line with the command.
/// The child has its own process group, so that a Ctrl-C at the terminal
/// reaches the study only, which passes it on once; and it is killed when the
/// study dies, so that no run goes on writing into a study that is not there.
pid_t spawn(const std::vector<std::string>& args, const std::string& log, bool append) {
  std::string command = "$";  // the log's first line: what ran (each session adds one)
  for (const auto& a : args)
    command += " " + a;
  command += "\n";
  std::vector<char*> argv;  // made before the fork: the child only calls system functions
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t study = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw RunError(fmt::format("cannot start {}: fork failed", args[0]));
  if (pid > 0) return pid;
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != study) ::_exit(127);  // the study died before prctl
  const int in = ::open("/dev/null", O_RDONLY);
  if (in >= 0) ::dup2(in, STDIN_FILENO), ::close(in);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
  // Without its log a run cannot report (and must not write to the terminal
  // from outside its foreground group): it fails at once.
  if (fd < 0) ::_exit(126);
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
  if (::write(STDOUT_FILENO, command.data(), command.size()) < 0) ::_exit(126);
  ::execv(argv[0], argv.data());
  std::perror("execv");
  ::_exit(127);
}

/// Simulated time reached by a run, from the last row of its time series.
double progress_of(const std::string& dir) {
  for (const char* name : {"timeseries.csv.part", "timeseries.csv"}) {
    std::ifstream in(fs::path(dir) / name, std::ios::binary | std::ios::ate);
    if (!in) continue;
    const std::streamoff size = in.tellg();
    const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
    in.seekg(from);
    std::string tail((std::istreambuf_iterator<char>(in)), {});
    const auto end = tail.find_last_of('\n', tail.size() >= 2 ? tail.size() - 2 : 0);
    const std::string last = end == std::string::npos ? tail : tail.substr(end + 1);
    try {
      return std::stod(last);
    } catch (...) {
      return 0.0;
    }
  }
  return -1.0;  // still settling
}

/// `demix run` of one run into dir. A folder that a study starts a run in
/// holds nothing worth keeping (no checkpoint, no summary): replaced.
std::vector<std::string> run_args(const std::string& exe, const StudyOptions& o, const StudyRun& r,
                                  const std::string& dir, int threads) {
  std::vector<std::string> args = {
      exe,       "run",        o.scenario, "--out", dir, "--threads", std::to_string(threads),
      "--quiet", "--overwrite"};
  for (const auto& s : r.sets)
    args.insert(args.end(), {"--set", s});
  return args;
}

/// `demix resume` of the run in dir.
std::vector<std::string> resume_args(const std::string& exe, const std::string& dir, int threads) {
  return {exe, "resume", dir, "--threads", std::to_string(threads), "--quiet"};
}

bool run_complete(const std::string& dir) {
  std::error_code ec;
  return fs::exists(fs::path(dir) / "summary.json", ec);
}

// --- a session of the study ---

class Session {
 public:
  Session(const StudyRequest& req, const StudyPlan& plan, const StudyDesign& design,
          std::vector<StudyRun> runs);
  /// Runs the queue, `schedule_.jobs` at a time; returns the signal that
  /// stopped the study, or 0.
  int run_all();
  bool runs_ok() const;
  /// 0, or the exit code of a failure or a stop.
  int draw_figures();
  int stopped(int sig);
  int failed(const std::string& what, const std::string& log);
  void record(const char* status) const;
  double seconds() const { return seconds_since(start_); }
  const StudyDesign& design() const { return design_; }

 private:
  int run_queue(std::vector<Child*>& queue, int jobs, bool show_runs);
  void reap(std::vector<Child*>& children, bool stopping) const;
  void show_progress(const std::vector<Child*>& queue) const;
  void announce(std::size_t to_run) const;

  const StudyRequest& req_;
  const StudyPlan& plan_;
  const StudyDesign design_;
  const std::vector<StudyRun> runs_;
  const fs::path dir_;
  const bool continuing_;
  const bool show_;
  const Clock::time_point start_ = Clock::now();
  Schedule schedule_;
  std::vector<Child> children_;  ///< one per run, in the order of runs_
};

Session::Session(const StudyRequest& req, const StudyPlan& plan, const StudyDesign& design,
                 std::vector<StudyRun> runs)
    : req_(req),
      plan_(plan),
      design_(design),
      runs_(std::move(runs)),
      dir_(req.out_dir),
      continuing_(plan.what == StudyPlan::What::kContinue),
      show_(!req.quiet && Progress::stdout_is_terminal()) {
  std::error_code ec;
  fs::create_directories(dir_ / "logs", ec);
  if (ec)
    throw RunError(fmt::format("cannot create {}: {}", (dir_ / "logs").string(), ec.message()));
  // The report of an earlier study, or of this one with fewer seeds, must not
  // stand beside this one's runs.
  if (!continuing_ || plan.grows())
    for (const char* f : {kReportFile, "claims.json", "sweep.json"})
      fs::remove(dir_ / f, ec);
  std::size_t to_run = 0;
  for (const StudyRun& r : runs_) {
    Child c;
    c.name = r.name;
    c.dir = (dir_ / r.name).string();
    c.log = (dir_ / "logs" / log_file(r.name)).string();
    if (const auto w = plan.before.run_wall_seconds.find(c.name);
        continuing_ && w != plan.before.run_wall_seconds.end())
      c.wall_before = w->second;
    c.kept = continuing_ && run_complete(c.dir);
    to_run += !c.kept;
    children_.push_back(c);
  }
  schedule_ = schedule_runs(to_run, available_cores(), req.jobs, req.threads);
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    Child& c = children_[i];
    c.args = continuing_ && run_started(c.dir)
                 ? resume_args(req.executable, c.dir, schedule_.threads)
                 : run_args(req.executable, plan.options, runs_[i], c.dir, schedule_.threads);
  }
  record("running");
}

void Session::announce(std::size_t to_run) const {
  if (req_.quiet) return;
  const std::string cmd = "demix " + plan_.options.command;
  const std::string how = fmt::format("{} at a time, {} thread{} each", schedule_.jobs,
                                      schedule_.threads, schedule_.threads == 1 ? "" : "s");
  const std::string what = design_.describe.empty() ? "" : fmt::format(" ({})", design_.describe);
  const std::string grown = plan_.grows()
                                ? fmt::format(", from --seeds {} to --seeds {}",
                                              plan_.before.options.seeds, plan_.options.seeds)
                                : "";
  if (continuing_)
    fmt::print(
        "{}: continuing the study in {} (session {}{}): {} of {} runs to do, {}{}; logs in "
        "{}\n",
        cmd, dir_.string(), plan_.before.sessions + 1, grown, to_run, children_.size(), how, what,
        (dir_ / "logs").string());
  else
    fmt::print("{}: {} runs, {}{}; logs in {}\n", cmd, children_.size(), how, what,
               (dir_ / "logs").string());
  std::fflush(stdout);
}

int Session::run_all() {
  // Runs under way first (they hold a checkpoint), then the others, seed-major.
  std::vector<Child*> queue;
  for (int pass = 0; pass < 2; ++pass)
    for (Child& c : children_)
      if (!c.kept && (c.args[1] == "resume") == (pass == 0)) queue.push_back(&c);
  announce(queue.size());
  return run_queue(queue, schedule_.jobs, true);
}

void Session::reap(std::vector<Child*>& children, bool stopping) const {
  for (Child* c : children) {
    int st = 0;
    if (!c->running() || ::waitpid(c->pid, &st, WNOHANG) != c->pid) continue;
    c->status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    c->end = Clock::now();
    if (!req_.quiet && c->status != 0 && !stopping)
      fmt::print(stderr, "\n{} failed (exit {}); see {}\n", c->name, c->status, c->log);
  }
}

void Session::show_progress(const std::vector<Child*>& queue) const {
  std::size_t done = 0;
  std::string line;
  for (const Child& c : children_)
    done += c.kept || (c.started() && !c.running());
  for (const Child* c : queue) {
    if (!c->running()) continue;
    const double t = progress_of(c->dir);
    line += t < 0 ? fmt::format("  {}: settling", c->name)
                  : fmt::format("  {}: t = {:.1f} s", c->name, t);
  }
  fmt::print("\r{}/{} done{} [{}]   ", done, children_.size(), line,
             Progress::format_duration(seconds()));
  std::fflush(stdout);
}

/// Starts the queue's processes, `jobs` at a time, and waits for them; draws
/// the progress line, keeps study.json current and passes a SIGINT or SIGTERM
/// on to the running ones, once (runs then stop at a checkpoint, exit 130 /
/// 143); the queued ones are then not started.
int Session::run_queue(std::vector<Child*>& queue, int jobs, bool show_runs) {
  int sig = 0;
  std::size_t next = 0;
  auto recorded = Clock::now();
  const auto running = [&] {
    return int(std::count_if(queue.begin(), queue.end(), [](Child* c) { return c->running(); }));
  };
  while (true) {
    reap(queue, sig != 0);
    if (!sig && (sig = stop_signal()) != 0) {
      for (const Child* c : queue)
        if (c->running()) ::kill(c->pid, sig);
      if (!req_.quiet)
        fmt::print("\nstopping ({}){}\n", stop_signal_name(sig),
                   show_runs ? ": the runs write their checkpoints" : "");
    }
    for (int n = running(); !sig && n < jobs && next < queue.size(); ++n) {
      Child& c = *queue[next++];
      c.start = Clock::now();
      c.pid = spawn(c.args, c.log, continuing_);
    }
    if (show_ && show_runs && !sig) show_progress(queue);
    if (running() == 0 && (sig || next == queue.size())) break;
    if (seconds_since(recorded) >= kRecordEvery) record("running"), recorded = Clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  if (show_ && show_runs) fmt::print("\n");
  return sig;
}

bool Session::runs_ok() const {
  return std::all_of(children_.begin(), children_.end(), [](const Child& c) { return c.ok(); });
}

int Session::stopped(int sig) {
  record("stopped");
  fmt::print(stderr,
             "demix {} stopped by {}; every run keeps its latest checkpoint. Continue the study "
             "with: demix {} --out {} --resume\n",
             plan_.options.command, stop_signal_name(sig), plan_.options.command, dir_.string());
  return stop_exit_code(sig);
}

int Session::failed(const std::string& what, const std::string& log) {
  record("failed");
  fmt::print(stderr,
             "{} failed; see {}. To continue from the runs' latest checkpoints: "
             "demix {} --out {} --resume\n",
             what, log, plan_.options.command, dir_.string());
  return kExitFailure;
}

int Session::draw_figures() {
  if (const int sig = stop_signal()) return stopped(sig);
  record("running");  // the runs' exit codes, for the figures
  Child f;
  f.name = "figures";
  f.log = (dir_ / "logs" / "figures.log").string();
  f.args = design_.report;
  std::vector<Child*> queue = {&f};
  if (const int sig = run_queue(queue, 1, false)) return stopped(sig);
  if (f.status != 0) return failed("drawing the figures", f.log);
  return 0;
}

Json options_json(const StudyOptions& o) {
  Json j = Json::object();
  j["command"] = o.command;
  j["scenario"] = o.scenario;
  j["scenario_fnv1a64"] = scenario_fingerprint(o.scenario);
  j["quick"] = o.quick;
  j["set"] = Json::array();
  for (const auto& s : o.overrides)
    j["set"].push_back(s);
  j["seeds"] = o.seeds;
  j["vary"] = Json::array();
  for (const Vary& v : o.vary) {
    Json x = Json::object();
    x["key"] = v.key;
    x["values"] = Json::array();
    for (const auto& value : v.values)
      x["values"].push_back(value);
    j["vary"].push_back(x);
  }
  return j;
}

void Session::record(const char* status) const {
  Json j = Json::object();
  j["demix_version"] = DEMIX_VERSION;
  j["status"] = status;
  j["options"] = options_json(plan_.options);
  j["sessions"] = (continuing_ ? plan_.before.sessions : 0) + 1;
  Json sched = Json::object();
  sched["jobs"] = schedule_.jobs;
  sched["threads"] = schedule_.threads;
  sched["cores"] = schedule_.cores;
  j["schedule"] = sched;
  Json runs = Json::array();
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const Child& c = children_[i];
    const StudyRun& run = runs_[i];
    Json r = Json::object();
    r["name"] = run.name;
    r["dir"] = c.dir;
    Json values = Json::object();
    for (const auto& [key, value] : design_.points[run.point].values)
      values[key] = value;
    r["values"] = values;
    r["seed"] = run.seed;
    r["seed_index"] = run.seed_index;
    r["exit_code"] = c.kept ? Json(0) : c.started() && !c.running() ? Json(c.status) : Json();
    r["wall_seconds"] = c.wall_seconds();
    runs.push_back(r);
  }
  j["runs"] = runs;
  j["wall_seconds"] = (continuing_ ? plan_.before.wall_seconds : 0.0) + seconds();
  write_file_atomically((dir_ / kStudyFile).string(), j.dump());
}

}  // namespace

int run_study(const StudyRequest& req,
              const std::function<StudyDesign(const StudyOptions&)>& design_of) {
  const StudyLock lock(req);  // one study at a time in a folder
  StudyPlan plan = plan_study(req);
  if (plan.what == StudyPlan::What::kNothing) {
    fmt::print("{}: the study is complete; report: {}\n", req.out_dir,
               (fs::path(req.out_dir) / report_file(plan.options.command)).string());
    return kExitOk;
  }
  const StudyDesign design = design_of(plan.options);
  std::vector<StudyRun> runs = plan_runs(plan.options, design);  // exit 2 before anything starts
  if (plan.what == StudyPlan::What::kContinue && plan.options.seeds > 1)
    regroup_into_seeds(req.out_dir, runs, plan.before);  // a one-seed study grown
  const StopSignalScope signals;  // a SIGINT or SIGTERM stops the runs at a checkpoint
  Session session(req, plan, design, std::move(runs));
  if (const int sig = session.run_all()) return session.stopped(sig);
  const bool ok = session.runs_ok();
  if (!ok && !design.report_after_failure)
    return session.failed("a run", (fs::path(req.out_dir) / "logs").string());
  if (const int code = session.draw_figures()) return code;
  if (!ok) return session.failed("a run", (fs::path(req.out_dir) / "logs").string());
  session.record("complete");
  if (!req.quiet)
    fmt::print("done in {}: {}/{}, figures in {}/figures\n",
               Progress::format_duration(session.seconds()), req.out_dir,
               report_file(plan.options.command), req.out_dir);
  return kExitOk;
}

int run_sweep(const StudyRequest& req) {
  return run_study(req, [&req](const StudyOptions& o) {
    if (o.vary.empty())
      throw InputError("demix sweep: nothing to vary (give --vary key=v1,v2,...)");
    StudyDesign d;
    d.points = sweep_grid(o.vary);
    d.report = {"/usr/bin/python3", (fs::path(req.tools_dir) / "sweep_figures.py").string(),
                req.out_dir};
    d.report_after_failure = true;
    return d;
  });
}

}  // namespace demix
