// A polite stop on SIGINT (Ctrl-C) and SIGTERM (a batch system's kill): the
// handler only records the signal; the run loop polls stop_signal() after
// each step, finishes the step, writes a checkpoint and the outputs so far,
// and exits with 128 + the signal (130, 143).
//
// The handler is installed with SA_RESETHAND: a second Ctrl-C while the
// checkpoint is written kills at once (checkpoints and outputs are written
// atomically, so that too leaves a resumable run).
//
// The flag is process-wide by nature (a signal handler can reach nothing
// else); StopSignalScope installs and removes the handlers around a run.
#pragma once

namespace demix {

class StopSignalScope {
 public:
  /// Installs the handlers and clears any earlier request.
  StopSignalScope();
  /// Restores the handlers that were there before.
  ~StopSignalScope();
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;
};

/// The signal that asked the run to stop (SIGINT, SIGTERM), or 0.
int stop_signal();

/// The exit code for a run stopped by signal `sig`: 128 + sig.
inline int stop_exit_code(int sig) {
  return 128 + sig;
}

/// "SIGINT", "SIGTERM" or "signal N".
const char* stop_signal_name(int sig);

}  // namespace demix
