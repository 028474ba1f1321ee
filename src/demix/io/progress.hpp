// Progress of a long run on a terminal: simulated time, percent, rate
// (particle-steps per second) and ETA, redrawn in place at most a few times
// per second. Silent when disabled (--quiet, or stdout is not a terminal).
#pragma once

#include <chrono>
#include <string>

namespace demix {

class Progress {
 public:
  /// enabled: draw at all; label: what runs ("settling", "run").
  Progress(bool enabled, std::string label, double total_time);
  /// t: simulated time reached (s); particle_steps: done since start.
  void update(double t, double particle_steps);
  /// Ends the line.
  void finish();
  /// True when stdout is a terminal.
  static bool stdout_is_terminal();
  static std::string format_duration(double seconds);

 private:
  bool enabled_;
  std::string label_;
  double total_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace demix
