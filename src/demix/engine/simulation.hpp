// Simulation: particles, walls, neighbour search, contact law and integrator,
// advanced one time step at a time. It knows nothing of scenario files or
// output: the runner (src/demix/run) drives it, analysis reads it.
//
// One step: predict -> place bodies at t + dt -> rebuild the lists if needed
// -> forces at the predicted state, each block corrected as soon as its
// forces are final. The integrator (integrate/) says what predict and
// correct do: Gear-6's predictor and corrector, or Verlet's kick + drift and
// kick. Within one advance() over several steps, the next step's predictor
// runs inside the force pass of the one before (forces.hpp, Lookahead), so
// that each step reads and writes the particles' state once; the bits are
// those of one step at a time, and the state is read between calls only.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "demix/contact/laws.hpp"
#include "demix/engine/domain.hpp"
#include "demix/engine/forces.hpp"
#include "demix/geometry/walls.hpp"
#include "demix/integrate/integrators.hpp"
#include "demix/neighbor/neighbor_list.hpp"
#include "demix/particles/particles.hpp"

namespace demix {

struct SimulationConfig {
  double dt = 1e-5;               ///< s
  Vec3 gravity{0.0, -9.81, 0.0};  ///< m/s^2
  IntegratorKind integrator = IntegratorKind::kGear6;
  double skin = 1e-3;  ///< neighbour-list skin, m
  contact::ContactLaw law;
  /// From this many particles on, the force pass takes a large bed's paths
  /// (ForceWorkspace::large_bed_particles): the same bits, other speeds.
  std::uint32_t large_bed_particles = kLargeBedParticles;
};

class Simulation {
 public:
  /// Takes the particles at time 0 and evaluates the initial forces.
  Simulation(Particles particles, WallSet walls, SimulationConfig config);
  /// One rank's share (parallel/): empty until its state is scattered to it
  /// (particles and lists set directly); each step asks `domain`.
  Simulation(WallSet walls, SimulationConfig config, RankDomain& domain);

  /// From now on the ranks step this (rank 0's whole) system; its state is
  /// scattered to them before the next step, gathered back when read.
  void attach(RemoteRanks* ranks);
  /// The state was replaced (a checkpoint restored): scattered again.
  void state_replaced() { dirty_ = true; }
  /// Sets the clock (a share, before each step).
  void set_clock(const StepClock& c);
  StepClock clock() const { return {steps_, steps_since_origin_, time_origin_, frozen_}; }

  /// Advances by one time step.
  void step() { advance(1); }

  /// What advance() did.
  struct Advanced {
    std::uint64_t steps = 0;            ///< time steps taken
    double max_relative_overlap = 0.0;  ///< the deepest of their force passes
  };
  /// Advances by up to `steps` time steps (at least one), and stops after a
  /// step whose deepest relative overlap (last_forces()) exceeds
  /// overlap_limit, so that the caller sees that step's state. The bits are
  /// those of as many step() calls: only the passes over the particles are
  /// fewer (the header's comment).
  Advanced advance(std::uint64_t steps, double overlap_limit = INFINITY);

  /// Simulated time, s. Bodies move with this clock unless frozen.
  double time() const { return time_origin_ + double(steps_since_origin_) * config_.dt; }
  /// Steps taken since construction (or the last restore).
  std::uint64_t steps() const { return steps_; }
  /// Restarts the clock at t (s): used when the production run starts at
  /// t = 0 after the bed's preparation.
  void reset_clock(double t);
  /// While frozen, bodies stay at their t = 0 position, at rest.
  void freeze_bodies(bool frozen);
  bool bodies_frozen() const { return frozen_; }

  const Particles& particles() const { return sync(), particles_; }
  Particles& particles() { return sync(), particles_; }
  const WallSet& walls() const { return walls_; }
  const NeighborSearch& neighbors() const { return sync(), neighbors_; }
  NeighborSearch& neighbors() { return sync(), neighbors_; }
  const SimulationConfig& config() const { return config_; }
  /// Bytes held by the particles, the lists and the force pass's buffers.
  struct Memory {
    std::size_t particles = 0, lists = 0, force_pass = 0;
    std::size_t total() const { return particles + lists + force_pass; }
  };
  Memory memory();

  /// The integrator the step runs (from config().integrator and dt).
  const Integrator& integrator() const { return integrator_; }

  /// Statistics of the last force evaluation.
  const ForceStats& last_forces() const { return stats_; }

  /// Mean overlap over all current contacts relative to the smaller radius
  /// (pairs) or the radius (walls); 0 without contacts. A serial pass.
  double mean_relative_overlap() const;

  /// For checkpoints: restores the clock of a saved run.
  void restore_clock(std::uint64_t steps, double time_origin, std::uint64_t steps_since_origin);
  double time_origin() const { return time_origin_; }
  std::uint64_t steps_since_origin() const { return steps_since_origin_; }

 private:
  // The construction's start and step(), for the integrator the variant holds
  // (visited once per call, not per particle).
  template <class I>
  void start_with(const I& integrator);
  /// One step; with `next`, the force pass predicts the step after it too.
  template <class I>
  void step_with(const I& integrator, Lookahead* next);
  /// One step of the attached ranks.
  void step_ranks();
  /// The predictor over all particles; returns the largest distance a
  /// particle moved since the last list build (m), measured in the same pass.
  template <class I>
  double predict(const I& integrator);
  void place_bodies();
  /// Rebuilds the lists if a particle that moved `moved` (m), or a body,
  /// may have left them.
  void rebuild_if_needed(double moved);
  /// With ranks attached: the whole state gathered from them if they stepped.
  void sync() const;
  /// The forces, with the corrector fused into the force pass.
  template <class C>
  void forces_and_correct(const C& corrector, Lookahead* next = nullptr);

  Particles particles_;
  WallSet walls_;
  SimulationConfig config_;
  Integrator integrator_;
  NeighborSearch neighbors_;
  ForceWorkspace workspace_;
  ForceStats stats_;
  std::uint64_t steps_ = 0;
  double time_origin_ = 0.0;
  std::uint64_t steps_since_origin_ = 0;
  bool frozen_ = false;
  /// Set within advance(): the particles are at the next step's prediction,
  /// and this is the largest distance one moved since the last list build, m.
  std::optional<double> predicted_moved_;
  RankDomain* domain_ = nullptr;  ///< a share's decomposition
  RemoteRanks* ranks_ = nullptr;  ///< rank 0's link to the ranks that step it
  bool dirty_ = false;            ///< to scatter before the next step
  mutable bool stale_ = false;    ///< the ranks stepped since the last gather
};

}  // namespace demix
