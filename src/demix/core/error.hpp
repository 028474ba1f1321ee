// Error types that reach the user. Each carries the process exit code the CLI
// returns, so a caller (or a script) can tell bad input from a failed run.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace demix {

/// Exit codes of the demix command line.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,   ///< an unexpected internal or I/O failure
  kExitBadInput = 2,  ///< the scenario, a particle file or the command line is wrong
  kExitBlowUp = 3,    ///< the simulation became unphysical and was stopped
  kExitInterrupted = 130,
};

/// Bad user input: a scenario key, a particle file row, a command-line value.
/// The message is complete and short (it names the key, file and line). An
/// error at a known place of a file may also carry an excerpt: the offending
/// line and a caret under the column, printed below the message.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  InputError(const std::string& what, std::string excerpt)
      : std::runtime_error(what), excerpt_(std::move(excerpt)) {}
  /// "" or lines ending in '\n'.
  const std::string& excerpt() const { return excerpt_; }

 private:
  std::string excerpt_;
};

/// A run that cannot continue (output not writable, ...).
class RunError : public std::runtime_error {
 public:
  RunError(const std::string& what, int exit_code = kExitFailure)
      : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

}  // namespace demix
