#include "demix/run/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/binary.hpp"
#include "demix/scenario/scenario_json.hpp"

namespace demix {

namespace fs = std::filesystem;

std::uint64_t derived_fingerprint(const Derived& d) {
  return fnv1a64(derived_json(d).dump());
}

namespace {

constexpr char kMagic[8] = {'D', 'E', 'M', 'I', 'X', 'C', 'K', 'P'};
constexpr std::uint32_t kByteOrderMark = 0x01020304;
constexpr std::size_t kHeaderSize = 8 + 4 + 4 + 8 + 8;

// Guards: a field added to one of these structs must be added to its
// describe() below, or checkpoints silently lose it (and resumed runs
// diverge). Update the size here once describe() covers the new field.
static_assert(sizeof(PairList) == 5 * sizeof(std::vector<int>),
              "PairList changed: update describe(PairList) in checkpoint.cpp");
static_assert(sizeof(WallList) == 5 * sizeof(std::vector<int>),
              "WallList changed: update describe(WallList) in checkpoint.cpp");
static_assert(sizeof(PbAccumulator) == 8 + 2 * 8 + 2 * sizeof(Vec3),
              "PbAccumulator changed: update describe(PbAccumulator) in checkpoint.cpp");
static_assert(sizeof(PlaneField) == 2 * 8 + 9 * sizeof(std::vector<int>),
              "PlaneField changed: update describe(PlaneField) in checkpoint.cpp");
static_assert(sizeof(VelocityFieldAccumulator) ==
                  sizeof(Vec3) + 8 + 3 * 8 + 3 * sizeof(PlaneField) + 8,
              "VelocityFieldAccumulator changed: update its describe() in checkpoint.cpp");
static_assert(sizeof(TrajectoryRecorder) == 2 * sizeof(std::vector<int>),
              "TrajectoryRecorder changed: update its describe() in checkpoint.cpp");
static_assert(sizeof(RadiusHistogram) == 2 * 8 + sizeof(std::vector<int>) + 2 * 8,
              "RadiusHistogram changed: update its describe() in checkpoint.cpp");
static_assert(sizeof(IndexCounts) == 3 * 8,
              "IndexCounts changed: update describe_analysis() in checkpoint.cpp");
static_assert(sizeof(PaperAnalysisState) ==
                  sizeof(PbAccumulator) + sizeof(VelocityFieldAccumulator) +
                      sizeof(TrajectoryRecorder) + sizeof(RadiusHistogram) + sizeof(IndexCounts),
              "PaperAnalysisState changed: update describe_analysis() in checkpoint.cpp");

// --- one description of each struct, used both to write and to read ---

/// Writes the fields it is shown.
struct Save {
  ByteWriter& w;
  template <class T>
  void operator()(const T& v) {
    if constexpr (std::is_same_v<T, bool>)
      w.put_bool(v);
    else
      w.put(v);
  }
  template <class T>
  void operator()(const std::vector<T>& v) {
    w.put_vector(v);
  }
  void operator()(const std::string& s) { w.put_string(s); }
};

/// Reads the fields it is shown, in the same order.
struct Load {
  ByteReader& r;
  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_same_v<T, bool>)
      v = r.get_bool();
    else
      v = r.get<T>();
  }
  template <class T>
  void operator()(std::vector<T>& v) {
    v = r.get_vector<T>();
  }
  void operator()(std::string& s) { s = r.get_string(); }
};

// S is T or const T: the same list serves Save (const) and Load.
template <class A, class S>
void describe_progress(A& a, S& p) {
  a(p.phase), a(p.step);
  a(p.settled), a(p.preparation_steps), a(p.preparation_time), a(p.preparation_kinetic_energy);
  a(p.preparation_wall_seconds);
  a(p.max_overlap_run), a(p.max_overlap_sample), a(p.overlap_sum), a(p.overlap_samples);
  a(p.next_snapshot), a(p.timeseries_bytes), a(p.production_wall_seconds), a(p.wall_seconds);
  a(p.phase_locked), a(p.phase_locked_rows);
}

template <class A, class S>
void describe_pairs(A& a, S& l) {
  a(l.row_start), a(l.partner), a(l.spring), a(l.col_start), a(l.col_entry);
}

template <class A, class S>
void describe_walls(A& a, S& l) {
  a(l.row_start), a(l.element), a(l.spring), a(l.mesh_start), a(l.mesh_triangle);
}

template <class A, class S>
void describe_analysis(A& a, S& s) {
  auto& pb = s.pb;
  a(pb.samples), a(pb.t_first), a(pb.t_last), a(pb.last_mean_sq), a(pb.integral);
  auto& v = s.velocity;
  a(v.box), a(v.cell), a(v.n), a(v.samples);
  for (auto& f : v.plane) {
    a(f.n_a), a(f.n_b), a(f.sum_a), a(f.sum_b), a(f.count);
    a(f.msum_a), a(f.msum_b), a(f.mass), a(f.tsum_a), a(f.tsum_b), a(f.occupied);
  }
  a(s.trajectories.chosen), a(s.trajectories.rows);
  auto& h = s.histogram;
  a(h.r_min), a(h.r_max), a(h.counts), a(h.below), a(h.above);
  auto& n = s.counts;
  a(n.samples), a(n.lacey_nan), a(n.phi_nan);
}

/// A section: its tag, its length, then what `body(writer)` puts. The body
/// runs twice, first into a writer that only counts, so that no section is
/// ever held in memory whole (the state is most of a checkpoint).
template <class Body>
void put_section(ByteWriter& out, std::string_view tag, const Body& body) {
  out.put_string(tag);
  ByteWriter length(ByteWriter::Mode::kMeasure);
  body(length);
  out.put<std::uint64_t>(length.size());
  body(out);
}

/// The simulation section's content (the particles, the lists, the clock).
void put_simulation_body(ByteWriter& w, const Simulation& sim) {
  Save save{w};
  // Particles: every field with its name, so that a build whose field list
  // differs refuses the file instead of misreading it. for_each_field has no
  // const overload; the visitor only reads.
  Particles& p = const_cast<Particles&>(sim.particles());
  std::uint32_t fields = 0;
  p.for_each_field([&](std::string_view, auto&) { ++fields; });
  w.put(fields);
  p.for_each_field([&](std::string_view name, auto& field) {
    w.put_string(name);
    w.put_vector(field);
  });
  const NeighborSearch& nb = sim.neighbors();
  describe_pairs(save, nb.pairs);
  describe_walls(save, nb.walls);
  w.put(nb.rebuilds());
  w.put_vector(nb.reference_positions());
  w.put_vector(nb.reference_body_offsets());
  w.put_vector(nb.reference_body_angles());
  w.put(sim.steps());
  w.put(sim.steps_since_origin());
  w.put(sim.time_origin());
  w.put_bool(sim.bodies_frozen());
}

SimulationState decode_simulation(ByteReader& r, const std::string& name) {
  SimulationState s;
  Load load{r};
  const auto fields = r.get<std::uint32_t>();
  std::uint32_t expected = 0;
  s.particles.for_each_field([&](std::string_view, auto&) { ++expected; });
  if (fields != expected)
    throw InputError(fmt::format(
        "{}: the checkpoint has {} particle fields, this demix has {}: it was written by "
        "another version",
        name, fields, expected));
  s.particles.for_each_field([&](std::string_view field_name, auto& field) {
    const std::string got = r.get_string();
    if (got != field_name)
      throw InputError(fmt::format(
          "{}: particle field \"{}\" where this demix expects \"{}\": written by another version",
          name, got, field_name));
    load(field);
  });
  describe_pairs(load, s.pairs);
  describe_walls(load, s.walls);
  load(s.rebuilds);
  load(s.x_ref), load(s.body_ref), load(s.body_angle_ref);
  load(s.steps), load(s.steps_since_origin), load(s.time_origin), load(s.frozen);
  return s;
}

[[noreturn]] void damaged(const std::string& name, const std::string& what) {
  throw InputError(fmt::format("{}: damaged checkpoint: {}", name, what));
}

/// The structure of a decoded state: every index in range, every offset
/// table monotone, so that a damaged (or forged) file with a valid checksum
/// still cannot make the engine read out of bounds.
void check_structure(SimulationState& s, const WallSet& walls, bool gear, const std::string& name) {
  const std::size_t wall_ids = walls.id_count(), bodies = walls.bodies().size();
  const std::size_t n = s.particles.size();
  s.particles.for_each_field([&](std::string_view field, auto& v) {
    const bool deriv = field.starts_with("x_d") || field.starts_with("w_d");
    const std::size_t want = deriv && !gear ? 0 : n;
    if (v.size() != want)
      damaged(name, fmt::format("particle field {} has {} entries, expected {}{}", field, v.size(),
                                want, deriv ? " (integrator mismatch?)" : ""));
  });
  const auto offsets = [&](const std::vector<std::uint32_t>& start, std::size_t entries,
                           const char* what) {
    if (start.size() != n + 1 || start.front() != 0 || start.back() != entries)
      damaged(name, fmt::format("{} offsets do not match {} particles", what, n));
    for (std::size_t i = 0; i < n; ++i)
      if (start[i] > start[i + 1]) damaged(name, fmt::format("{} offsets decrease", what));
  };
  const std::size_t pe = s.pairs.partner.size();
  offsets(s.pairs.row_start, pe, "pair-list");
  offsets(s.pairs.col_start, pe, "pair-list transpose");
  if (s.pairs.spring.size() != pe || s.pairs.col_entry.size() != pe)
    damaged(name, "pair-list arrays differ in length");
  for (std::uint32_t j : s.pairs.partner)
    if (j >= n) damaged(name, "a pair partner is out of range");
  for (std::uint32_t e : s.pairs.col_entry)
    if (e >= pe) damaged(name, "a transposed pair entry is out of range");
  const std::size_t we = s.walls.element.size();
  offsets(s.walls.row_start, we, "wall-list");
  if (s.walls.spring.size() != we) damaged(name, "wall-list arrays differ in length");
  for (std::uint32_t el : s.walls.element)
    if (el >= wall_ids) damaged(name, "a wall element is out of range");
  offsets(s.walls.mesh_start, s.walls.mesh_triangle.size(), "mesh-candidate");
  for (std::uint32_t t : s.walls.mesh_triangle)
    if (t >= walls.triangle_count()) damaged(name, "a mesh triangle is out of range");
  if (s.x_ref.size() != n) damaged(name, "reference positions do not match the particles");
  if (s.body_ref.size() != bodies || s.body_angle_ref.size() != bodies)
    damaged(name, "reference body offsets do not match the bodies");
}

}  // namespace

void put_source(ByteWriter& w, const ScenarioSource& source) {
  w.put_string(source.name);
  w.put_string(source.base_dir);
  w.put_string(source.text);
  w.put_strings(source.overrides);
}

ScenarioSource get_source(ByteReader& r) {
  ScenarioSource s;
  s.name = r.get_string();
  s.base_dir = r.get_string();
  s.text = r.get_string();
  s.overrides = r.get_strings();
  return s;
}

namespace {

/// The payload: the sections, each a tag and its bytes.
void put_payload(ByteWriter& file, const ScenarioSource& source, const Derived& derived,
                 const RunProgress& progress, const Simulation& sim,
                 const PaperAnalysisState* analysis, const std::vector<VtkMoment>* vtk) {
  put_section(file, "meta", [&](ByteWriter& w) {
    w.put_string(DEMIX_VERSION);
    put_source(w, source);
    w.put(derived_fingerprint(derived));
  });
  put_section(file, "run", [&](ByteWriter& w) {
    Save save{w};
    describe_progress(save, progress);
  });
  put_section(file, "simulation", [&](ByteWriter& w) { put_simulation_body(w, sim); });
  if (analysis)
    put_section(file, "analysis", [&](ByteWriter& w) {
      Save save{w};
      describe_analysis(save, *analysis);
    });
  if (vtk)
    put_section(file, "vtk", [&](ByteWriter& w) {
      w.put<std::uint64_t>(vtk->size());
      for (const VtkMoment& m : *vtk) {
        w.put(m.time);
        w.put_string(m.particles_file);
        w.put_string(m.bodies_file);
      }
    });
}

/// The header: magic, version, byte order, the payload's size and checksum
/// (measured: a first pass over the payload that stores nothing).
void put_header(ByteWriter& file, const ByteWriter& measured) {
  file.put(kMagic);
  file.put(kCheckpointVersion);
  file.put(kByteOrderMark);
  file.put<std::uint64_t>(measured.size());
  file.put(measured.hash());
}

}  // namespace

std::string encode_checkpoint(const ScenarioSource& source, const Derived& derived,
                              const RunProgress& progress, const Simulation& sim,
                              const PaperAnalysisState* analysis,
                              const std::vector<VtkMoment>* vtk) {
  ByteWriter measured(ByteWriter::Mode::kMeasure);
  put_payload(measured, source, derived, progress, sim, analysis, vtk);
  ByteWriter file;
  file.reserve(kHeaderSize + measured.size());
  put_header(file, measured);
  put_payload(file, source, derived, progress, sim, analysis, vtk);
  return file.take();
}

void write_checkpoint(const std::string& path, const ScenarioSource& source, const Derived& derived,
                      const RunProgress& progress, const Simulation& sim,
                      const PaperAnalysisState* analysis, const std::vector<VtkMoment>* vtk) {
  // The same bytes as encode_checkpoint, streamed to the file a megabyte
  // at a time: a checkpoint never holds a copy of the state in memory.
  ByteWriter measured(ByteWriter::Mode::kMeasure);
  put_payload(measured, source, derived, progress, sim, analysis, vtk);
  write_file_atomically(path, [&](const PieceSink& put) {
    ByteWriter file;
    file.stream_to(put);
    put_header(file, measured);
    put_payload(file, source, derived, progress, sim, analysis, vtk);
    file.flush();
  });
}

namespace {

/// The payload of a checkpoint file, its header checked.
std::string_view checked_payload(std::string_view bytes, const std::string& name) {
  if (bytes.size() < kHeaderSize || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw InputError(fmt::format("{}: not a demix checkpoint", name));
  ByteReader header(bytes.substr(8, kHeaderSize - 8));
  const auto version = header.get<std::uint32_t>();
  const auto bom = header.get<std::uint32_t>();
  const auto size = header.get<std::uint64_t>();
  const auto hash = header.get<std::uint64_t>();
  if (bom != kByteOrderMark)
    throw InputError(
        fmt::format("{}: the checkpoint was written on a machine of another byte order", name));
  if (version != kCheckpointVersion)
    throw InputError(fmt::format("{}: checkpoint format version {}; this demix reads version {}",
                                 name, version, kCheckpointVersion));
  const std::string_view payload = bytes.substr(kHeaderSize);
  if (payload.size() != size)
    throw InputError(fmt::format("{}: the checkpoint is {} ({} of {} payload bytes)", name,
                                 payload.size() < size ? "truncated" : "too long", payload.size(),
                                 size));
  if (fnv1a64(payload) != hash)
    throw InputError(fmt::format("{}: the checkpoint is corrupt (checksum mismatch)", name));
  return payload;
}

void decode_meta(ByteReader& s, Checkpoint& c) {
  c.demix_version = s.get_string();
  c.source = get_source(s);
  c.derived_fingerprint = s.get<std::uint64_t>();
}

void decode_vtk(ByteReader& s, Checkpoint& c, const std::string& name) {
  const auto count = s.get<std::uint64_t>();
  if (count > s.remaining() / 24) damaged(name, "too many ParaView moments");
  for (std::uint64_t k = 0; k < count; ++k) {
    VtkMoment& m = c.vtk_moments.emplace_back();
    m.time = s.get<double>();
    m.particles_file = s.get_string();
    m.bodies_file = s.get_string();
  }
}

}  // namespace

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& name) {
  const std::string_view payload = checked_payload(bytes, name);

  Checkpoint c;
  bool meta = false, run = false, simulation = false;
  try {
    ByteReader r(payload);
    while (!r.done()) {
      const std::string tag = r.get_string();
      ByteReader s(r.get_view());
      if (tag == "meta") {
        decode_meta(s, c);
        meta = true;
      } else if (tag == "run") {
        Load load{s};
        describe_progress(load, c.progress);
        if (std::uint8_t(c.progress.phase) > 1) damaged(name, "unknown run phase");
        run = true;
      } else if (tag == "simulation") {
        c.simulation = decode_simulation(s, name);
        simulation = true;
      } else if (tag == "analysis") {
        Load load{s};
        describe_analysis(load, c.analysis.emplace());
      } else if (tag == "vtk") {
        decode_vtk(s, c, name);
      } else {
        damaged(name, fmt::format("unknown section \"{}\"", tag));
      }
      if (!s.done()) damaged(name, fmt::format("section \"{}\" is longer than expected", tag));
    }
  } catch (const ByteReader::Truncated& e) {
    damaged(name, e.what());
  }
  if (!meta || !run || !simulation) damaged(name, "a section is missing");
  return c;
}

Checkpoint read_checkpoint(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(fmt::format("{}: no such checkpoint", path));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("{}: cannot read the checkpoint: {}", path, std::strerror(errno)));
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: cannot read the checkpoint", path));
  return decode_checkpoint(buf.str(), path);
}

void restore_simulation(Simulation& sim, SimulationState&& s, const std::string& name) {
  const bool gear = sim.config().integrator == IntegratorKind::kGear6;
  if (s.particles.size() != sim.particles().size())
    throw InputError(fmt::format("{}: the checkpoint holds {} particles, the scenario {}", name,
                                 s.particles.size(), sim.particles().size()));
  check_structure(s, sim.walls(), gear, name);
  sim.particles() = std::move(s.particles);
  NeighborSearch& nb = sim.neighbors();
  nb.pairs = std::move(s.pairs);
  nb.walls = std::move(s.walls);
  nb.set_rebuilds(s.rebuilds);
  nb.set_reference(std::move(s.x_ref), std::move(s.body_ref), std::move(s.body_angle_ref));
  sim.restore_clock(s.steps, s.time_origin, s.steps_since_origin);
  sim.freeze_bodies(s.frozen);
}

void restore_analysis(PaperAnalysis& analysis, PaperAnalysisState&& s, const std::string& name) {
  // The analysis was built from the same parameters: its grids and counts
  // must have the shapes of the fresh one, or an add() would index outside.
  const PaperAnalysisState& fresh = analysis.state();
  const auto& v = s.velocity;
  bool fits = v.box == fresh.velocity.box && v.cell == fresh.velocity.cell &&
              v.n == fresh.velocity.n &&
              s.histogram.counts.size() == fresh.histogram.counts.size() &&
              s.trajectories.chosen.size() == fresh.trajectories.chosen.size();
  for (std::size_t k = 0; k < v.plane.size() && fits; ++k) {
    const PlaneField& f = v.plane[k];
    const std::size_t cells = f.n_a * f.n_b;
    fits = f.n_a == fresh.velocity.plane[k].n_a && f.n_b == fresh.velocity.plane[k].n_b &&
           f.sum_a.size() == cells && f.sum_b.size() == cells && f.count.size() == cells &&
           f.msum_a.size() == cells && f.msum_b.size() == cells && f.mass.size() == cells &&
           f.tsum_a.size() == cells && f.tsum_b.size() == cells && f.occupied.size() == cells;
  }
  if (!fits) damaged(name, "the analysis state does not match the scenario's analysis");
  analysis.state() = std::move(s);
}

Checkpointer::Checkpointer(const std::string& dir, const ScenarioSource* source,
                           const Derived& derived, double interval)
    : path_((fs::path(dir) / kCheckpointFile).string()),
      source_(source),
      derived_(derived),
      interval_(interval) {}

std::uint64_t Checkpointer::every(std::uint64_t unit) const {
  if (!enabled() || !(interval_ > 0.0)) return 0;
  const double units = std::round(interval_ / (double(unit) * derived_.dt));
  return unit * std::uint64_t(std::clamp(units, 1.0, 1e12));
}

void Checkpointer::write(const RunProgress& progress, const Simulation& sim,
                         const PaperAnalysisState* analysis, const std::vector<VtkMoment>* vtk) {
  if (!enabled()) return;
  write_checkpoint(path_, *source_, derived_, progress, sim, analysis, vtk);
  last_time_ = sim.time();
  written_ = true;
}

void Checkpointer::remove() const {
  std::error_code ec;
  fs::remove(path_, ec);
  fs::remove(path_ + ".tmp", ec);
}

std::string Checkpointer::kept_note() const {
  if (!written_) return "";
  return fmt::format(" The last good checkpoint (t = {:.6g} s) is kept in {}.", last_time_, path_);
}

void reopen_timeseries(StreamingFile& series, const std::string& path, std::uint64_t bytes) {
  const std::string part = path + ".part";
  std::error_code ec;
  if (!fs::exists(part, ec) && fs::exists(path, ec)) {
    // Killed after the series was committed but before the summary: take it
    // back; it is cut to the checkpoint's length below.
    fs::rename(path, part, ec);
    if (ec) throw InputError(fmt::format("{}: cannot reopen: {}", path, ec.message()));
  }
  const auto size = fs::file_size(part, ec);
  if (ec)
    throw InputError(fmt::format("{}: missing: the run's time series cannot be continued", part));
  if (size < bytes)
    throw InputError(fmt::format(
        "{}: {} bytes, shorter than the {} the checkpoint records: the time series was damaged",
        part, size, bytes));
  series.open(path, false, static_cast<long long>(bytes));
}

}  // namespace demix
