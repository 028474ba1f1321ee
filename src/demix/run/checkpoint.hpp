// Checkpoints: everything a run needs to continue exactly where it stopped, in
// one binary file of the run folder (checkpoint.bin), so that a run killed at
// any moment and resumed (`demix resume DIR`) gives bit-identical outputs.
//
// What a checkpoint holds:
//   - how the scenario was given (its TOML text, name, folder and --set
//     overrides), so that resume reads the very same scenario, and a
//     fingerprint of the derived values (dt, stiffness, ...) to refuse a resume
//     whose particle file changed since;
//   - the runner's progress and accumulators (RunProgress), the rows of
//     phase_locked.csv so far included;
//   - the simulation: every Particles field (Particles::for_each_field), the
//     neighbour lists with their tangential springs and reference positions,
//     the rebuild counter and the clock (steps, time origin, frozen bodies);
//   - the paper analysis' accumulators (PaperAnalysisState), when analysis runs;
//   - the moments of the ParaView series written so far, when there is one.
// No random generator runs after set-up (placement and the trajectory pick are
// done before t = 0), so there is no generator state to keep.
//
// File format (version kCheckpointVersion), native byte order:
//   magic "DEMIXCKP" (8 bytes) | u32 format version | u32 byte-order mark
//   0x01020304 | u64 payload length | u64 FNV-1a 64 of the payload | payload
// The payload is a sequence of sections (u64-length-prefixed tag, u64 length,
// bytes): "meta", "run", "simulation" and optionally "analysis" and "vtk". A file that
// is short, foreign, of another version or byte order, or whose checksum or
// structure does not match is refused with an InputError naming the file.
//
// Written with write_file_atomically (temporary name, fsync, rename, fsync of
// the folder): the previous checkpoint stays intact until the new one is
// complete on disk.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "demix/analysis/paper_analysis.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/binary.hpp"
#include "demix/io/vtk.hpp"
#include "demix/scenario/scenario.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {

inline constexpr std::uint32_t kCheckpointVersion = 4;  // 4: mesh candidates and reference angles
inline constexpr const char* kCheckpointFile = "checkpoint.bin";

/// The runner's own progress and accumulators. Plain data.
struct RunProgress {
  enum class Phase : std::uint8_t { kPreparation = 0, kProduction = 1 };
  Phase phase = Phase::kPreparation;
  std::uint64_t step = 0;  ///< steps completed in the current phase

  // Preparation (settling): its results, final once phase is kProduction.
  bool settled = false;
  std::uint64_t preparation_steps = 0;
  double preparation_time = 0.0;            ///< s of settling
  double preparation_kinetic_energy = 0.0;  ///< J per particle at the end
  double preparation_wall_seconds = 0.0;    ///< wall-clock s spent settling so far

  // Production accumulators.
  double max_overlap_run = 0.0;     ///< largest relative overlap so far (both phases)
  double max_overlap_sample = 0.0;  ///< largest since the last sample
  double overlap_sum = 0.0;         ///< sum of the mean relative overlap of each sample
  std::uint64_t overlap_samples = 0;
  std::uint64_t next_snapshot = 0;       ///< index of the next snapshot time to consider
  std::uint64_t timeseries_bytes = 0;    ///< bytes of timeseries.csv(.part) written and synced
  double production_wall_seconds = 0.0;  ///< wall-clock s of production so far
  double wall_seconds = 0.0;             ///< wall-clock s of the whole run so far
  /// The rows of phase_locked.csv so far (without its header), and how many.
  std::string phase_locked;
  std::uint64_t phase_locked_rows = 0;
};

/// The simulation's state as read from a checkpoint, to be applied to a
/// Simulation built from the same scenario (restore_simulation).
struct SimulationState {
  Particles particles;
  PairList pairs;
  WallList walls;
  std::uint64_t rebuilds = 0;
  std::vector<Vec3> x_ref, body_ref;
  std::vector<double> body_angle_ref;  ///< rotating bodies, rad
  std::uint64_t steps = 0, steps_since_origin = 0;
  double time_origin = 0.0;
  bool frozen = false;
};

/// A checkpoint as read from disk.
struct Checkpoint {
  std::string demix_version;  ///< of the writer
  ScenarioSource source;
  std::uint64_t derived_fingerprint = 0;
  RunProgress progress;
  SimulationState simulation;
  std::optional<PaperAnalysisState> analysis;
  std::vector<VtkMoment> vtk_moments;
};

/// How a scenario was given (name, folder, TOML text, --set overrides), as
/// the checkpoint's "meta" section holds it; also what rank 0 sends the other
/// ranks of a resume. get_source throws ByteReader::Truncated.
void put_source(ByteWriter& w, const ScenarioSource& source);
ScenarioSource get_source(ByteReader& r);

/// Fingerprint of the derived values (dt, stiffness, damping, particle count,
/// radii): equal when a scenario resolves to the same run.
std::uint64_t derived_fingerprint(const Derived& d);

/// The checkpoint's bytes (the whole file).
std::string encode_checkpoint(const ScenarioSource& source, const Derived& derived,
                              const RunProgress& progress, const Simulation& sim,
                              const PaperAnalysisState* analysis,
                              const std::vector<VtkMoment>* vtk = nullptr);

/// Writes a checkpoint to `path` atomically. Throws RunError on I/O failure.
void write_checkpoint(const std::string& path, const ScenarioSource& source, const Derived& derived,
                      const RunProgress& progress, const Simulation& sim,
                      const PaperAnalysisState* analysis,
                      const std::vector<VtkMoment>* vtk = nullptr);

/// Decodes a checkpoint's bytes; `name` names the file in messages. Throws
/// InputError for anything but a complete, intact checkpoint of this format.
Checkpoint decode_checkpoint(std::string_view bytes, const std::string& name);

/// Reads and decodes a checkpoint file. Throws InputError.
Checkpoint read_checkpoint(const std::string& path);

/// Applies a checkpoint's state to `sim`, which must have been built from the
/// same scenario. Afterwards every future step is bit-identical to the
/// checkpointed run's. Throws InputError if the state does not fit (particle
/// count, walls, integrator). `name` names the checkpoint in messages.
void restore_simulation(Simulation& sim, SimulationState&& state, const std::string& name);

/// Where and when a run writes its checkpoints: DIR/checkpoint.bin, at the
/// start of each phase, every output.checkpoint_interval of simulated time
/// (rounded to the phase's natural points: samples, settling checks) and
/// when stopped by a signal. Without a ScenarioSource (a run started from a
/// Scenario built in code) nothing is written: resume could not read it.
class Checkpointer {
 public:
  Checkpointer(const std::string& dir, const ScenarioSource* source, const Derived& derived,
               double interval);

  bool enabled() const { return source_ != nullptr; }
  const std::string& path() const { return path_; }

  /// Steps between periodic checkpoints of a phase whose checkpoints may only
  /// fall every `unit` steps; 0 when there are none.
  std::uint64_t every(std::uint64_t unit) const;

  /// Writes a checkpoint of this state (no-op when disabled).
  void write(const RunProgress& progress, const Simulation& sim, const PaperAnalysisState* analysis,
             const std::vector<VtkMoment>* vtk = nullptr);

  /// Removes the checkpoint (and a temporary left by a kill) of a completed run.
  void remove() const;

  /// For a blow-up message: where the last good checkpoint is, or "".
  std::string kept_note() const;

 private:
  std::string path_;
  const ScenarioSource* source_;
  const Derived& derived_;
  double interval_;
  double last_time_ = 0.0;
  bool written_ = false;
};

/// Reopens a run's time series to continue it at `bytes` (what the
/// checkpoint recorded): DIR/timeseries.csv.part, or the finished
/// timeseries.csv of a run killed before its summary. Throws InputError if
/// it is missing or shorter.
void reopen_timeseries(StreamingFile& series, const std::string& path, std::uint64_t bytes);

/// Applies a checkpoint's analysis state to `analysis`, built with the same
/// parameters. Throws InputError if the shapes differ.
void restore_analysis(PaperAnalysis& analysis, PaperAnalysisState&& state, const std::string& name);

}  // namespace demix
