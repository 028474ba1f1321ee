#include "demix/run/wait_policy.hpp"

#include <unistd.h>

#include <cstdlib>

namespace demix {

bool wait_policy_chosen() {
  return std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr;
}

void bound_openmp_spinning(char** argv) {
  if (wait_policy_chosen() || argv == nullptr || argv[0] == nullptr) return;
  if (setenv("GOMP_SPINCOUNT", kDefaultSpinCount, 1) != 0) return;
  execv("/proc/self/exe", argv);
  // No /proc (or exec refused): run on with libgomp's default waiting; the
  // variable stays set for the child processes, which then bound theirs.
}

}  // namespace demix
