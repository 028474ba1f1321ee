// ThreadTuner: the number of OpenMP threads a run uses, chosen while it runs.
//
// Why: on a machine that other processes share, a step's threads meet at
// barriers, and a thread whose core was given to another process makes the
// others wait for a whole time slice. With one busy process on two cores, two
// threads ran 8x to 50x slower than one (issue 11). Nothing at start-up
// tells this reliably (the load average lags by a minute and counts our own
// threads), so the tuner measures.
//
// How: demix's results are bit-identical for any number of threads
// (ARCHITECTURE.md, Determinism), so the count may change between any two
// steps. The tuner runs with the fastest count it knows, and now and then
// probes each other count for a short window of wall time; it switches when a
// probe is faster by more than `margin`. While the choice holds, probes come
// at growing intervals (doubling up to `max_interval`), so that they cost
// little; a sudden drop of the rate (a process started beside us) re-probes
// at once. A probe that runs at less than `give_up` of the best rate known
// ends after `early_window` instead of `window`: on a busy machine two
// threads run 8-50x slower than one, and a whole window of them cost 15 %
// of a short run (bench/run-loaded). The first window runs one thread, so
// that the first probe of more already has a rate to lose against.
//
// Rejected designs: OMP_DYNAMIC (libgomp caps the team by n_cpus - loadavg,
// which counts our own threads and lags); a passive wait policy alone (the
// team still waits for the descheduled thread at every barrier, and a quiet
// machine pays the futex wake-ups on every step); a load check at start (a
// build started later is not seen).
#pragma once

#include <cstdint>
#include <vector>

namespace demix {

class ThreadTuner {
 public:
  struct Options {
    double window = 0.25;         ///< wall s of one measurement (a probe)
    double first_interval = 2;    ///< wall s between the first probes
    double max_interval = 30;     ///< wall s between probes at most
    double margin = 0.05;         ///< a probe must be this much faster (relative) to win
    double drop = 0.35;           ///< re-probe when the rate falls this much below the best's
    std::uint64_t min_steps = 4;  ///< a window counts only with this many steps
    double early_window = 0.005;  ///< wall s after which a clearly losing probe ends
    double give_up = 0.5;         ///< "clearly losing": below this fraction of the best rate
  };

  /// Chooses among 1 .. max_threads: one thread first, then each larger
  /// count, then the fastest.
  explicit ThreadTuner(int max_threads);
  ThreadTuner(int max_threads, Options options);

  /// The thread count to use for the next steps.
  int threads() const { return current_; }
  /// A probe that may end early is measuring: it wants to be asked after
  /// every step (one below `give_up` of a rate measured at another count
  /// ends after early_window). Not while the first window measures one
  /// thread: there is nothing yet to lose against, and steps taken in runs
  /// are faster (the runner's runs predict each next step in the force
  /// pass, Simulation::advance).
  bool wants_every_step() const { return mode_ == Mode::kProbe && best_other_rate() > 0.0; }

  /// Called after steps (any number of them) with the total number of steps
  /// done and the wall clock (s, any origin, non-decreasing). Returns the
  /// thread count for the next steps.
  int update(std::uint64_t steps, double wall);

  /// Measured rates (steps per wall s) by thread count, 0 if never measured;
  /// index 0 is one thread.
  const std::vector<double>& rates() const { return rate_; }
  /// How many times the count changed.
  int switches() const { return switches_; }

 private:
  enum class Mode { kExploit, kProbe };
  void start_window(std::uint64_t steps, double wall);
  void finish_probe_round(double wall);
  int best() const;
  /// The best rate measured at a count other than the current one (0: none).
  double best_other_rate() const;

  Options opt_;
  int max_;
  int current_;
  Mode mode_ = Mode::kProbe;   ///< the first round measures every count
  std::vector<double> rate_;   ///< steps/s by count - 1
  std::vector<int> to_probe_;  ///< counts still to probe in this round
  int chosen_ = 0;             ///< the count exploited between probe rounds
  double interval_ = 0;        ///< wall s until the next probe round
  double next_round_ = 0;      ///< wall clock of the next probe round
  std::uint64_t w_steps_ = 0;  ///< steps at the window's start
  double w_wall_ = 0;          ///< wall clock at the window's start
  bool started_ = false;
  int switches_ = 0;
};

}  // namespace demix
