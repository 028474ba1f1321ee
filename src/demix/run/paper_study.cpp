#include "demix/run/paper_study.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/json.hpp"
#include "demix/io/progress.hpp"
#include "demix/run/stop_signal.hpp"
#include "demix/run/study_folder.hpp"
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

// --- the child processes: the runs and the figures ---

/// A process of the study.
struct Child {
  std::string name;  ///< "mu0.2", ..., "figures"
  std::string dir, log;
  double mu = 0.0;
  pid_t pid = -1;
  int status = -1;  ///< its exit code once it ended (128 + the signal that killed it)
  Clock::time_point start, end;
  double wall_before = 0.0;  ///< s of this run in the study's earlier sessions

  bool running() const { return status < 0; }
  double wall_seconds() const {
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

/// The --set of one friction case.
std::vector<std::string> sets_of(const StudyOptions& o, double mu) {
  std::vector<std::string> sets = {fmt::format("material.friction={}", mu)};
  if (o.quick) {
    sets.push_back(fmt::format("simulation.duration={}", kQuickDuration));
    sets.push_back(fmt::format("output.snapshots=[{}]", kQuickDuration));
  }
  sets.insert(sets.end(), o.overrides.begin(), o.overrides.end());
  return sets;
}

/// `demix run` of one friction case into dir. A folder that a study starts a
/// run in holds nothing worth keeping (no checkpoint, no summary): replaced.
std::vector<std::string> run_args(const std::string& exe, const StudyOptions& o,
                                  const std::string& dir, double mu) {
  std::vector<std::string> args = {exe,         "run", o.scenario, "--out",      dir,
                                   "--threads", "1",   "--quiet",  "--overwrite"};
  for (const auto& s : sets_of(o, mu))
    args.insert(args.end(), {"--set", s});
  return args;
}

/// `demix resume` of the run in dir (a complete run: returns at once).
std::vector<std::string> resume_args(const std::string& exe, const std::string& dir) {
  return {exe, "resume", dir, "--threads", "1", "--quiet"};
}

/// Bad --set or scenario: refused (exit 2) before anything starts.
void check_scenario(const StudyOptions& o, const std::vector<double>& frictions) {
  for (double mu : frictions)
    (void)read_scenario_file(o.scenario, sets_of(o, mu));
}

// --- a session of the study ---

class Session {
 public:
  Session(const PaperStudyOptions& opt, const StudyPlan& plan);
  void start_runs();
  /// Waits for the children to end; returns the signal that stopped the study, or 0.
  int wait(std::vector<Child>& children, bool show_runs);
  int wait_for_runs() { return wait(runs_, true); }
  bool runs_ok() const;
  /// 0, or the exit code of a failure or a stop.
  int draw_figures();
  int stopped(int sig);
  int failed(const std::string& what, const std::string& log);
  void record(const char* status) const;
  double seconds() const { return seconds_since(start_); }

 private:
  void reap(std::vector<Child>& children, bool stopping) const;
  void show_progress() const;

  const PaperStudyOptions& opt_;
  const StudyPlan& plan_;
  const fs::path dir_;
  const bool continuing_;
  const bool show_;
  const Clock::time_point start_ = Clock::now();
  std::vector<Child> runs_;
};

Session::Session(const PaperStudyOptions& opt, const StudyPlan& plan)
    : opt_(opt),
      plan_(plan),
      dir_(opt.out_dir),
      continuing_(plan.what == StudyPlan::What::kContinue),
      show_(!opt.quiet && Progress::stdout_is_terminal()) {
  std::error_code ec;
  fs::create_directories(dir_ / "logs", ec);
  if (ec)
    throw RunError(fmt::format("cannot create {}: {}", (dir_ / "logs").string(), ec.message()));
  if (!continuing_)  // the report of an earlier study must not stand beside this one's runs
    for (const char* f : {kReportFile, "claims.json"})
      fs::remove(dir_ / f, ec);
  for (double mu : opt.frictions) {
    Child c;
    c.name = run_label(mu);
    c.mu = mu;
    c.dir = (dir_ / c.name).string();
    c.log = (dir_ / "logs" / (c.name + ".log")).string();
    if (const auto w = plan.before.run_wall_seconds.find(c.name);
        continuing_ && w != plan.before.run_wall_seconds.end())
      c.wall_before = w->second;
    runs_.push_back(c);
  }
  record("running");
}

void Session::start_runs() {
  for (Child& c : runs_) {
    const auto args = continuing_ && run_started(c.dir)
                          ? resume_args(opt_.executable, c.dir)
                          : run_args(opt_.executable, plan_.options, c.dir, c.mu);
    c.start = Clock::now();
    c.pid = spawn(args, c.log, continuing_);
  }
  if (opt_.quiet) return;
  const char* length = plan_.options.quick ? "quick: 10 s each" : "200 s each";
  if (continuing_)
    fmt::print("demix paper: continuing the study in {} (session {}): {} runs ({}), logs in {}\n",
               dir_.string(), plan_.before.sessions + 1, runs_.size(), length,
               (dir_ / "logs").string());
  else
    fmt::print("demix paper: {} runs side by side ({}), logs in {}\n", runs_.size(), length,
               (dir_ / "logs").string());
  std::fflush(stdout);
}

void Session::reap(std::vector<Child>& children, bool stopping) const {
  for (Child& c : children) {
    int st = 0;
    if (!c.running() || ::waitpid(c.pid, &st, WNOHANG) != c.pid) continue;
    c.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    c.end = Clock::now();
    if (!opt_.quiet && c.status != 0 && !stopping)
      fmt::print(stderr, "\n{} failed (exit {}); see {}\n", c.name, c.status, c.log);
  }
}

void Session::show_progress() const {
  std::string line = "\r";
  for (const Child& c : runs_) {
    const double t = progress_of(c.dir);
    line += !c.running() ? fmt::format("{}: done  ", c.name)
            : t < 0      ? fmt::format("{}: settling  ", c.name)
                         : fmt::format("{}: t = {:.1f} s  ", c.name, t);
  }
  fmt::print("{}[{}]   ", line, Progress::format_duration(seconds()));
  std::fflush(stdout);
}

/// The children run on their own; this draws the progress line, keeps
/// study.json current and passes a SIGINT or SIGTERM on to them, once: runs
/// then stop at a checkpoint (exit 130 / 143).
int Session::wait(std::vector<Child>& children, bool show_runs) {
  int sig = 0;
  auto recorded = Clock::now();
  const auto any_running = [&] {
    return std::any_of(children.begin(), children.end(),
                       [](const Child& c) { return c.running(); });
  };
  while (true) {
    reap(children, sig != 0);
    if (!sig && (sig = stop_signal()) != 0) {
      for (const Child& c : children)
        if (c.running()) ::kill(c.pid, sig);
      if (!opt_.quiet)
        fmt::print("\nstopping ({}){}\n", stop_signal_name(sig),
                   show_runs ? ": the runs write their checkpoints" : "");
    }
    if (show_ && show_runs && !sig) show_progress();
    if (!any_running()) break;
    if (seconds_since(recorded) >= kRecordEvery) record("running"), recorded = Clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  if (show_ && show_runs) fmt::print("\n");
  return sig;
}

bool Session::runs_ok() const {
  return std::all_of(runs_.begin(), runs_.end(), [](const Child& c) { return c.status == 0; });
}

int Session::stopped(int sig) {
  record("stopped");
  fmt::print(stderr,
             "demix paper stopped by {}; every run keeps its latest checkpoint. Continue the "
             "study with: demix paper --out {} --resume\n",
             stop_signal_name(sig), dir_.string());
  return stop_exit_code(sig);
}

int Session::failed(const std::string& what, const std::string& log) {
  record("failed");
  fmt::print(stderr,
             "{} failed; see {}. To continue from the runs' latest checkpoints: "
             "demix paper --out {} --resume\n",
             what, log, dir_.string());
  return kExitFailure;
}

int Session::draw_figures() {
  if (const int sig = stop_signal()) return stopped(sig);
  std::vector<Child> figures(1);
  Child& f = figures[0];
  f.name = "figures";
  f.log = (dir_ / "logs" / "figures.log").string();
  std::vector<std::string> args = {"/usr/bin/python3", opt_.figures_script, dir_.string()};
  if (plan_.options.quick) args.push_back("--quick");
  f.start = Clock::now();
  f.pid = spawn(args, f.log, false);
  if (const int sig = wait(figures, false)) return stopped(sig);
  if (f.status != 0) return failed("drawing the figures", f.log);
  return 0;
}

void Session::record(const char* status) const {
  Json j = Json::object();
  j["demix_version"] = DEMIX_VERSION;
  j["status"] = status;
  Json o = Json::object();
  o["scenario"] = plan_.options.scenario;
  o["scenario_fnv1a64"] = scenario_fingerprint(plan_.options.scenario);
  o["quick"] = plan_.options.quick;
  o["set"] = Json::array();
  for (const auto& s : plan_.options.overrides)
    o["set"].push_back(s);
  j["options"] = o;
  j["sessions"] = (continuing_ ? plan_.before.sessions : 0) + 1;
  Json runs = Json::array();
  for (const Child& c : runs_) {
    Json r = Json::object();
    r["friction"] = c.mu;
    r["dir"] = c.dir;
    r["exit_code"] = c.pid < 0 || c.running() ? Json() : Json(c.status);
    r["wall_seconds"] = c.pid < 0 ? c.wall_before : c.wall_seconds();
    runs.push_back(r);
  }
  j["runs"] = runs;
  j["wall_seconds"] = (continuing_ ? plan_.before.wall_seconds : 0.0) + seconds();
  write_file_atomically((dir_ / kStudyFile).string(), j.dump());
}

}  // namespace

int run_paper_study(const PaperStudyOptions& opt) {
  const StudyLock lock(opt);  // one study at a time in a folder
  const StudyPlan plan = plan_study(opt);
  if (plan.what == StudyPlan::What::kNothing) {
    fmt::print("{}: the study is complete; report: {}\n", opt.out_dir,
               (fs::path(opt.out_dir) / kReportFile).string());
    return kExitOk;
  }
  check_scenario(plan.options, opt.frictions);
  const StopSignalScope signals;  // a SIGINT or SIGTERM stops the runs at a checkpoint
  Session session(opt, plan);
  session.start_runs();
  if (const int sig = session.wait_for_runs()) return session.stopped(sig);
  if (!session.runs_ok()) return session.failed("a run", (fs::path(opt.out_dir) / "logs").string());
  if (const int code = session.draw_figures()) return code;
  session.record("complete");
  if (!opt.quiet)
    fmt::print("done in {}: report {}/report.html, figures in {}/figures\n",
               Progress::format_duration(session.seconds()), opt.out_dir, opt.out_dir);
  return kExitOk;
}

}  // namespace demix
