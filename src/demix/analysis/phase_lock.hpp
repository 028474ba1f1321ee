// Phase-locked sampling: the instants at which every moving body is back in
// the pose it had at the start of its periodic motion, one per period. See
// docs/analysis.md ("Phase-locked averages").
#pragma once

#include <span>
#include <string>
#include <vector>

#include "demix/geometry/motion.hpp"
#include "demix/geometry/walls.hpp"

namespace demix {

/// The period of one motion, s: 2 travel / speed (triangle), 1 / frequency
/// (sine), 2π / |angular_velocity| (rotate, once spun up); 0 for a static
/// body or a rotation at rest.
double motion_period(const Motion& m);

/// When the motion becomes periodic, s: spin_up for a rotation spinning up,
/// else 0.
double motion_periodic_from(const Motion& m);

/// The common period of a set-up's moving bodies.
struct PhaseLock {
  bool periodic = false;
  double period = 0.0;  ///< T, s: the least common multiple of the bodies' periods
  double start = 0.0;   ///< t_0, s: the first instant, when every motion is periodic
  std::string reason;   ///< why there is no period (periodic == false)
};

/// The common period of the moving bodies (static ones ignored): T is the
/// smallest multiple of the longest period that is, within 1e-9 relative, an
/// integer multiple of every body's period, searching multiples up to 1000.
/// None without a moving body, for periods that no such multiple fits, when
/// the motions become periodic only after `duration` (s, the run's), or for
/// more than kMaxPhaseLockedRows instants in it.
PhaseLock find_phase_lock(std::span<const Body> bodies, double duration);

inline constexpr double kMaxPhaseLockedRows = 1e6;

/// t_k = start + k T for k = 0, 1, ... while t_k <= duration (within 1e-9 T).
std::vector<double> phase_locked_times(const PhaseLock& lock, double duration);

}  // namespace demix
