// When a run's observers fire: a Trigger is a condition on the step, asked
// after every step of a phase (runner.cpp), and once at the phase's start
// (step 0) when the phase starts afresh rather than from a checkpoint. The
// model is HOOMD-blue's Trigger (hoomd.trigger: Periodic, On, And, Or, Not).
//
// The conditions: every n steps, at given steps, at the phase's start or its
// last step, when a stop was asked for (SIGINT, SIGTERM: stop_signal.hpp),
// once per wall-clock interval, and their combinations with |, & and !.
// Schedules given in simulated time are turned into steps once (steps_in), so
// that a resumed run fires at the very steps an uninterrupted one does; only
// the wall-clock condition depends on how fast the run goes, and it is meant
// for what does not change the results (the progress display).
//
// The step loop asks the triggers after a run of steps, not after each
// (next_from): a stop request and the wall clock are then seen at most a
// few steps late.
//
// Asking a trigger allocates nothing and calls nothing virtual.
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

namespace demix {

/// What a trigger is asked about: a step of the current phase.
struct StepInfo {
  std::uint64_t step = 0;  ///< steps taken in the phase (0: its start, before the first step)
  bool last = false;       ///< the phase ends with this step
};

class Trigger {
 public:
  static Trigger always();
  static Trigger never();
  /// Steps 0, n, 2n, ...; n = 0: never.
  static Trigger periodic(std::uint64_t n);
  /// At each of these steps (any order, repeats allowed). The steps asked about
  /// must not decrease (they do not within a phase).
  static Trigger on(std::vector<std::uint64_t> steps);
  /// The phase's start (step 0).
  static Trigger start();
  /// The phase's last step.
  static Trigger last();
  /// A SIGINT or SIGTERM has asked the run to stop.
  static Trigger stop_requested();
  /// The first time it is asked, then once `seconds` of wall-clock time have
  /// passed since it last fired.
  static Trigger wall_clock(double seconds);

  /// Either, both, not. Evaluated left to right, stopping as soon as the
  /// result is known (a wall-clock part that is not asked does not fire).
  friend Trigger operator|(Trigger a, Trigger b);
  friend Trigger operator&(Trigger a, Trigger b);
  friend Trigger operator!(Trigger a);

  /// Whether to fire at this step.
  bool operator()(const StepInfo& s);

  /// The first step from `step` on at which the schedule may fire (a lower
  /// bound; kNotScheduled if none): the step loop runs the steps before it
  /// without asking (Run::advance). The phase's last step and the
  /// conditions on the world (a stop request, wall-clock time) are no part
  /// of a schedule: the loop asks every trigger at its last step and at
  /// least every few steps (Run::run_length), and these conditions then.
  std::uint64_t next_from(std::uint64_t step) const;
  static constexpr std::uint64_t kNotScheduled = UINT64_MAX;

 private:
  enum class Kind : std::uint8_t {
    kAlways,
    kNever,
    kPeriodic,
    kOn,
    kStart,
    kLast,
    kStopRequested,
    kWallClock,
    kOr,
    kAnd,
    kNot
  };
  explicit Trigger(Kind k) : kind_(k) {}
  static Trigger combine(Kind k, Trigger a, Trigger b);

  Kind kind_;
  std::uint64_t period_ = 0;                     // kPeriodic
  std::vector<std::uint64_t> steps_;             // kOn, sorted
  std::size_t next_ = 0;                         // kOn: first entry not below the last step asked
  std::chrono::nanoseconds interval_{0};         // kWallClock
  std::chrono::steady_clock::time_point due_{};  // kWallClock: fires from then on
  std::vector<Trigger> parts_;                   // kOr, kAnd, kNot
};

/// Steps in `seconds` of simulated time at time step dt, rounded, at least 1:
/// the period of a schedule given in simulated time.
std::uint64_t steps_in(double seconds, double dt);

}  // namespace demix
