// How long OpenMP threads spin before they sleep, set by demix itself.
//
// Why: libgomp's threads spin about 300 000 rounds (milliseconds) at every
// barrier and at the end of every parallel region before they sleep on a
// futex. On a machine whose cores other processes share, a spinning thread
// takes the core that the thread it waits for needs: with one busy process on
// two cores, two threads ran 8x to 50x slower than one (issue 11).
//
// How: libgomp reads OMP_WAIT_POLICY and GOMP_SPINCOUNT once, when it is
// loaded, before main() runs, so setting them in main() changes nothing
// (measured: GOMP_SPINCOUNT stays 300000). Where the user has set neither,
// demix sets GOMP_SPINCOUNT and starts itself again (execv of
// /proc/self/exe, the same arguments, the same process id); the variable
// marks the second start, and child processes (`demix paper`'s runs) inherit
// it. A user who sets either variable keeps it (and no restart happens:
// set one when running demix under valgrind or heaptrack, which do not
// follow the restart by default).
#pragma once

namespace demix {

/// The spin count demix sets (rounds of a pause loop, a few microseconds):
/// long enough for the barriers of a step on a quiet machine, short enough
/// that a thread waiting for a descheduled one gives up its core at once.
inline constexpr const char* kDefaultSpinCount = "10000";

/// True when the environment already chooses libgomp's waiting
/// (OMP_WAIT_POLICY or GOMP_SPINCOUNT set, even if empty).
bool wait_policy_chosen();

/// Where the environment chooses no waiting: sets GOMP_SPINCOUNT and
/// re-executes the program with argv (returns only if that fails, leaving
/// the default waiting). Call first in main(), before any OpenMP region.
void bound_openmp_spinning(char** argv);

}  // namespace demix
