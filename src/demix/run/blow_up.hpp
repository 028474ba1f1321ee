// The blow-up guard: stops a run whose state has become unphysical (a
// non-finite position or velocity, or an overlap above simulation.max_overlap
// of a radius) with a RunError of exit code kExitBlowUp that names the time,
// a particle and the likely causes, and where the last good checkpoint is.
#pragma once

#include <algorithm>

#include "demix/engine/simulation.hpp"
#include "demix/run/checkpoint.hpp"

namespace demix {

class BlowUpGuard {
 public:
  /// max_overlap: the largest overlap allowed, relative to a radius.
  BlowUpGuard(const Simulation& sim, double max_overlap, const Checkpointer& checkpoints)
      : sim_(sim), max_overlap_(max_overlap), checkpoints_(checkpoints) {}

  /// Cheap, for every step: the largest overlap the last force pass saw,
  /// and check() where it is above the limit. With `now` false (the state
  /// cannot be read yet: ranks are taking steps on their own) check() waits
  /// for the next call with `now` true, and sees the largest overlap since.
  void quick_check(bool now = true) {
    seen_ = std::max(seen_, sim_.last_forces().max_relative_overlap);
    if (now && seen_ > max_overlap_) check();
  }

  /// Every particle finite, and the overlap: a serial scan of the particles.
  void check() const;

 private:
  [[noreturn]] void fail(const std::string& what) const;
  /// The deepest contact now, or the fastest particle when nothing touches.
  std::string culprit() const;

  const Simulation& sim_;
  double max_overlap_;
  const Checkpointer& checkpoints_;
  double seen_ =
      0.0;  ///< the largest overlap quick_check() saw (below the limit but since a deferral)
};

}  // namespace demix
