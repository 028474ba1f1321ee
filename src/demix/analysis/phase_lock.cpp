#include "demix/analysis/phase_lock.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace demix {

namespace {

constexpr double kRelativeTolerance = 1e-9;
constexpr int kMaxMultiple = 1000;

/// Whether q is within kRelativeTolerance of a positive integer.
bool near_integer(double q) {
  const double k = std::round(q);
  return k >= 1.0 && std::abs(q - k) <= kRelativeTolerance * k;
}

}  // namespace

double motion_period(const Motion& m) {
  switch (m.type) {
    case Motion::Type::kTriangle:
      return m.speed > 0.0 && m.travel > 0.0 ? 2.0 * m.travel / m.speed : 0.0;
    case Motion::Type::kSine:
      return m.frequency > 0.0 ? 1.0 / m.frequency : 0.0;
    case Motion::Type::kRotate:
      return m.angular_velocity != 0.0 ? 2.0 * std::numbers::pi / std::abs(m.angular_velocity)
                                       : 0.0;
    case Motion::Type::kStatic:
      break;
  }
  return 0.0;
}

double motion_periodic_from(const Motion& m) {
  return m.type == Motion::Type::kRotate && m.spin_up > 0.0 ? m.spin_up : 0.0;
}

PhaseLock find_phase_lock(std::span<const Body> bodies, double duration) {
  PhaseLock lock;
  std::vector<double> periods;
  for (const Body& b : bodies) {
    if (b.motion.type == Motion::Type::kStatic) continue;
    const double t = motion_period(b.motion);
    if (!(t > 0.0) || !std::isfinite(t)) {
      lock.reason = fmt::format("body \"{}\" moves without a period", b.name);
      return lock;
    }
    periods.push_back(t);
    lock.start = std::max(lock.start, motion_periodic_from(b.motion));
  }
  if (periods.empty()) {
    lock.reason = "no moving body";
    lock.start = 0.0;
    return lock;
  }
  const double longest = *std::max_element(periods.begin(), periods.end());
  for (int k = 1; k <= kMaxMultiple; ++k) {
    const double candidate = longest * k;
    if (std::all_of(periods.begin(), periods.end(),
                    [&](double t) { return near_integer(candidate / t); })) {
      lock.period = candidate;
      if (lock.start > duration) {
        lock.reason =
            fmt::format("the motion is periodic only from t = {:g} s, after the run", lock.start);
      } else if ((duration - lock.start) / candidate >= kMaxPhaseLockedRows) {
        lock.reason = fmt::format("more than {:g} periods of {:g} s in the run",
                                  kMaxPhaseLockedRows, candidate);
      } else {
        lock.periodic = true;
      }
      return lock;
    }
  }
  lock.reason = fmt::format(
      "the moving bodies' periods have no common multiple within {} times the longest ({:g} s)",
      kMaxMultiple, longest);
  lock.start = 0.0;
  return lock;
}

std::vector<double> phase_locked_times(const PhaseLock& lock, double duration) {
  std::vector<double> t;
  if (!lock.periodic) return t;
  for (std::uint64_t k = 0;; ++k) {
    const double tk = lock.start + double(k) * lock.period;
    if (tk > duration + kRelativeTolerance * lock.period) break;
    t.push_back(tk);
  }
  return t;
}

}  // namespace demix
