// Whether the step's loops run alone, outside any OpenMP region.
#pragma once

#include <omp.h>

namespace demix {

/// True when the next parallel region would have one thread: the step then
/// calls its region's body itself (the body's orphaned worksharing loops and
/// barriers run alone). libgomp ends every region, and every barrier, of
/// a team even of one thread with a futex system call (strace: one per
/// region, one per barrier); under KVM each costs about a microsecond, a
/// few per cent of a one-thread step of a few thousand spheres.
inline bool alone() {
  return omp_get_max_threads() == 1 && omp_get_level() == 0;
}

}  // namespace demix
