// The blow-up guard: stops a run whose state has become unphysical (a
// non-finite position or velocity, or an overlap above simulation.max_overlap
// of a radius) with a RunError of exit code kExitBlowUp that names the time,
// a particle and the likely causes, and where the last good checkpoint is.
#pragma once

#include "demix/engine/simulation.hpp"
#include "demix/run/checkpoint.hpp"

namespace demix {

class BlowUpGuard {
 public:
  /// max_overlap: the largest overlap allowed, relative to a radius.
  BlowUpGuard(const Simulation& sim, double max_overlap, const Checkpointer& checkpoints)
      : sim_(sim), max_overlap_(max_overlap), checkpoints_(checkpoints) {}

  /// The largest overlap allowed, relative to a radius: a run of steps
  /// stops at a step beyond it (Simulation::advance), for quick_check().
  double overlap_limit() const { return max_overlap_; }

  /// Cheap, for every step: the largest overlap the last force pass saw.
  void quick_check() const {
    if (sim_.last_forces().max_relative_overlap > max_overlap_) check();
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
};

}  // namespace demix
