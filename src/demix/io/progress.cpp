#include "demix/io/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace demix {

Progress::Progress(bool enabled, std::string label, double total_time)
    : enabled_(enabled), label_(std::move(label)), total_(total_time) {
  start_ = last_ = std::chrono::steady_clock::now();
}

bool Progress::stdout_is_terminal() {
  return ::isatty(STDOUT_FILENO) == 1;
}

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long total = std::lround(s);
  if (total >= 3600) return fmt::format("{}h{:02d}m", total / 3600, int(total % 3600 / 60));
  if (total >= 60) return fmt::format("{}m{:02d}s", total / 60, int(total % 60));
  return fmt::format("{}s", total);
}

void Progress::update(double t, double particle_steps) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  drawn_ = true;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double rate = wall > 0 ? particle_steps / wall : 0.0;
  const double frac = total_ > 0 ? std::min(1.0, t / total_) : 1.0;
  const double eta = frac > 0 ? wall * (1.0 - frac) / frac : NAN;
  fmt::print("\r{}: t = {:.3f} / {:g} s ({:5.1f} %)  {:.3g} M particle-steps/s  ETA {}   ", label_,
             t, total_, 100.0 * frac, rate * 1e-6, format_duration(eta));
  std::fflush(stdout);
}

void Progress::finish() {
  if (enabled_ && drawn_) {
    fmt::print("\n");
    std::fflush(stdout);
  }
  drawn_ = false;
}

}  // namespace demix
