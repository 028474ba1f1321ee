#include "demix/run/paper_study.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/json.hpp"
#include "demix/io/progress.hpp"
#include "demix/run/checkpoint.hpp"

namespace demix {

namespace {

namespace fs = std::filesystem;

struct Child {
  double mu = 0;
  std::string dir, log;
  pid_t pid = -1;
  int status = -1;
  std::chrono::steady_clock::time_point start, end;
};

/// Starts `args` with stdout and stderr into `log` (appended to, or replaced).
pid_t spawn(const std::vector<std::string>& args, const std::string& log, bool append = false) {
  const pid_t pid = ::fork();
  if (pid < 0) throw RunError(fmt::format("cannot start a run: fork failed"));
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    std::vector<char*> argv;
    for (const auto& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::perror("execv");
    ::_exit(127);
  }
  return pid;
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

std::string mu_label(double mu) {
  return fmt::format("mu{:g}", mu);
}

/// Whether a run folder holds a run that can be continued or is complete.
bool started(const std::string& dir) {
  std::error_code ec;
  return fs::exists(fs::path(dir) / kCheckpointFile, ec) ||
         fs::exists(fs::path(dir) / "summary.json", ec);
}

/// `demix run` of one friction case into dir.
std::vector<std::string> run_args(const PaperStudyOptions& opt, const std::string& dir, double mu) {
  std::vector<std::string> args = {
      opt.executable, "run", opt.scenario, "--out", dir,
      "--threads",    "1",   "--quiet",    "--set", fmt::format("material.friction={}", mu)};
  if (opt.quick) {
    args.insert(args.end(), {"--set", fmt::format("simulation.duration={}", kQuickDuration),
                             "--set", fmt::format("output.snapshots=[{}]", kQuickDuration)});
  }
  for (const auto& o : opt.overrides)
    args.insert(args.end(), {"--set", o});
  // Resuming, a folder without a checkpoint holds nothing worth keeping.
  if (opt.overwrite || opt.resume) args.push_back("--overwrite");
  return args;
}

/// `demix resume` of the run in dir (a complete run: returns at once).
std::vector<std::string> resume_args(const PaperStudyOptions& opt, const std::string& dir) {
  return {opt.executable, "resume", dir, "--threads", "1", "--quiet"};
}

}  // namespace

int run_paper_study(const PaperStudyOptions& opt) {
  std::error_code ec;
  fs::create_directories(fs::path(opt.out_dir) / "logs", ec);
  if (ec) throw RunError(fmt::format("cannot create {}: {}", opt.out_dir, ec.message()));
  const bool show = !opt.quiet && Progress::stdout_is_terminal();
  std::vector<Child> runs;
  for (double mu : opt.frictions) {
    Child c;
    c.mu = mu;
    c.dir = (fs::path(opt.out_dir) / mu_label(mu)).string();
    c.log = (fs::path(opt.out_dir) / "logs" / (mu_label(mu) + ".log")).string();
    std::vector<std::string> args =
        opt.resume && started(c.dir) ? resume_args(opt, c.dir) : run_args(opt, c.dir, mu);
    c.start = std::chrono::steady_clock::now();
    c.pid = spawn(args, c.log, opt.resume);
    runs.push_back(c);
  }
  if (!opt.quiet)
    fmt::print("demix paper: {} runs side by side ({}), logs in {}/logs\n", runs.size(),
               opt.quick ? "quick: 10 s each" : "200 s each", opt.out_dir);

  const auto t0 = std::chrono::steady_clock::now();
  std::size_t running = runs.size();
  while (running > 0) {
    for (Child& c : runs) {
      if (c.status >= 0) continue;
      int st = 0;
      if (::waitpid(c.pid, &st, WNOHANG) == c.pid) {
        c.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        c.end = std::chrono::steady_clock::now();
        --running;
        if (!opt.quiet && c.status != 0)
          fmt::print(stderr, "\nrun {} failed (exit {}); see {}\n", mu_label(c.mu), c.status,
                     c.log);
      }
    }
    if (show) {
      std::string line = "\r";
      for (const Child& c : runs) {
        const double t = progress_of(c.dir);
        line += c.status >= 0 ? fmt::format("{}: done  ", mu_label(c.mu))
                : t < 0       ? fmt::format("{}: settling  ", mu_label(c.mu))
                              : fmt::format("{}: t = {:.1f} s  ", mu_label(c.mu), t);
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fmt::print("{}[{}]   ", line, Progress::format_duration(wall));
      std::fflush(stdout);
    }
    if (running > 0) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  if (show) fmt::print("\n");

  Json study = Json::object();
  study["scenario"] = opt.scenario;
  study["quick"] = opt.quick;
  study["resumed"] = opt.resume;  // then wall_seconds counts this part only
  Json jr = Json::array();
  bool ok = true;
  for (const Child& c : runs) {
    Json r = Json::object();
    r["friction"] = c.mu;
    r["dir"] = c.dir;
    r["exit_code"] = c.status;
    r["wall_seconds"] = std::chrono::duration<double>(c.end - c.start).count();
    jr.push_back(r);
    ok = ok && c.status == 0;
  }
  study["runs"] = jr;
  study["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomically((fs::path(opt.out_dir) / "study.json").string(), study.dump());
  if (!ok) {
    if (!opt.quiet)
      fmt::print(stderr,
                 "runs stopped or failed; to continue from their latest checkpoints: "
                 "demix paper --out {} --resume (with the same options)\n",
                 opt.out_dir);
    return kExitFailure;
  }

  // Figures and report.
  std::vector<std::string> fig = {"/usr/bin/python3", opt.figures_script, opt.out_dir};
  if (opt.quick) fig.push_back("--quick");
  const std::string fig_log = (fs::path(opt.out_dir) / "logs" / "figures.log").string();
  const pid_t pid = spawn(fig, fig_log);
  int st = 0;
  ::waitpid(pid, &st, 0);
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    fmt::print(stderr, "drawing the figures failed; see {}\n", fig_log);
    return kExitFailure;
  }
  if (!opt.quiet)
    fmt::print("done in {}: report {}/report.html, figures in {}/figures\n",
               Progress::format_duration(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()),
               opt.out_dir, opt.out_dir);
  return kExitOk;
}

}  // namespace demix
