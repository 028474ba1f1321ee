// The force pass's scratch: per thread, the block's touching pairs and wall
// contacts as tables of named columns, and the reactions of the pairs.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demix/core/vec3.hpp"
#include "demix/geometry/mesh_contact.hpp"

namespace demix {

/// Buffers of the mesh contacts of one row (engine/forces.hpp,
/// for_each_mesh_contact), kept from step to step (one per thread).
struct MeshRowScratch {
  std::vector<std::uint32_t> local;  ///< one body's candidates, its own triangle numbers
  std::vector<MeshContact> found;
  MeshContactScratch contacts;
  /// The hand-over of springs between a body's regions: entries that lost
  /// their contact with a spring, and contacts new in their region.
  std::vector<std::uint32_t> donors, recipients;
};

/// Three columns of a structure of arrays: one Vec3 per row.
struct Vec3Columns {
  double* x = nullptr;
  double* y = nullptr;
  double* z = nullptr;
  Vec3 load(std::size_t row) const { return {x[row], y[row], z[row]}; }
  void store(std::size_t row, const Vec3& v) const { x[row] = v.x, y[row] = v.y, z[row] = v.z; }
  /// The same columns seen from `row` on.
  Vec3Columns from(std::size_t row) const { return {x + row, y + row, z + row}; }
};

/// Hands out the columns of a table's buffer one after the other, in the
/// order a layout's lay_out() takes them.
class ColumnCursor {
 public:
  constexpr ColumnCursor(double* base, std::size_t stride) : base_(base), stride_(stride) {}
  constexpr double* one() { return base_ + stride_ * taken_++; }
  constexpr Vec3Columns vec3() {
    Vec3Columns c;
    c.x = one();
    c.y = one();
    c.z = one();
    return c;
  }
  constexpr std::size_t taken() const { return taken_; }

 private:
  double* base_;
  std::size_t stride_;
  std::size_t taken_ = 0;
};

/// What the contact law gave for one contact, pairs and walls alike: the
/// columns the kernels' shared end writes and the sums of the rows read.
struct ContactResults {
  Vec3Columns force;                ///< on the particle (i), N
  Vec3Columns arm_cross;            ///< arm_i (n x F), N m: the torque on i is its negative
  Vec3Columns spring;               ///< the tangential spring after this step, m
  double* overlap_ratio = nullptr;  ///< overlap / smaller radius (pair), / radius (wall)

  static constexpr ContactResults lay_out(ColumnCursor& c) {
    ContactResults r;
    r.force = c.vec3();
    r.arm_cross = c.vec3();
    r.spring = c.vec3();
    r.overlap_ratio = c.one();
    return r;
  }
  /// The same columns seen from `row` on.
  ContactResults from(std::size_t row) const {
    ContactResults r;
    r.force = force.from(row);
    r.arm_cross = arm_cross.from(row);
    r.spring = spring.from(row);
    r.overlap_ratio = overlap_ratio + row;
    return r;
  }
};

/// One row per touching pair of a block: what the listing found (the law's
/// input), then what the law gave.
struct PairColumns {
  Vec3Columns d;               ///< x_i - x_j, m
  double* d2 = nullptr;        ///< |x_i - x_j|^2, m^2
  double* radius_i = nullptr;  ///< m
  double* radius_j = nullptr;  ///< m
  Vec3Columns spring_in;       ///< the tangential spring before this step, m
  ContactResults out;

  static constexpr PairColumns lay_out(ColumnCursor& c) {
    PairColumns p;
    p.d = c.vec3();
    p.d2 = c.one();
    p.radius_i = c.one();
    p.radius_j = c.one();
    p.spring_in = c.vec3();
    p.out = ContactResults::lay_out(c);
    return p;
  }
};

/// One row per wall contact of a block: the closest point's geometry and
/// the spring, then what the law gave.
struct WallColumns {
  Vec3Columns normal;         ///< unit normal from the wall towards the particle
  double* overlap = nullptr;  ///< m
  Vec3Columns velocity;       ///< the wall's velocity at the closest point, m/s
  Vec3Columns spring_in;      ///< the tangential spring before this step, m
  ContactResults out;

  static constexpr WallColumns lay_out(ColumnCursor& c) {
    WallColumns w;
    w.normal = c.vec3();
    w.overlap = c.one();
    w.velocity = c.vec3();
    w.spring_in = c.vec3();
    w.out = ContactResults::lay_out(c);
    return w;
  }
};

/// The reaction on the second particle of a touching pair.
struct ReactionColumns {
  Vec3Columns force;   ///< N
  Vec3Columns torque;  ///< N m

  static constexpr ReactionColumns lay_out(ColumnCursor& c) {
    ReactionColumns r;
    r.force = c.vec3();
    r.torque = c.vec3();
    return r;
  }
  /// The same columns seen from `row` on.
  ReactionColumns from(std::size_t row) const {
    ReactionColumns r;
    r.force = force.from(row);
    r.torque = torque.from(row);
    return r;
  }
};

/// A growable table of rows: the columns of Layout (a struct of column
/// pointers with a static lay_out()), each capacity() doubles long, in one
/// buffer. The table keeps its Layout of pointers into the buffer, laid out
/// again whenever the buffer changes (reserve, copy, move).
template <class Layout>
class ColumnTable {
 public:
  /// The number of columns Layout::lay_out() takes.
  static constexpr std::size_t kColumns = [] {
    double cell = 0.0;
    ColumnCursor c(&cell, 0);
    (void)Layout::lay_out(c);
    return c.taken();
  }();

  ColumnTable() = default;
  ColumnTable(const ColumnTable& o) : data_(o.data_), capacity_(o.capacity_) { lay_out(); }
  ColumnTable(ColumnTable&& o) noexcept { take(o); }
  ColumnTable& operator=(const ColumnTable& o) {
    if (this != &o) data_ = o.data_, capacity_ = o.capacity_, lay_out();
    return *this;
  }
  ColumnTable& operator=(ColumnTable&& o) noexcept {
    if (this != &o) take(o);
    return *this;
  }
  ~ColumnTable() = default;

  /// Room for at least `rows` rows (the contents are not kept).
  void reserve(std::size_t rows) {
    if (rows <= capacity_) return;
    capacity_ = std::max(rows, 2 * capacity_);
    data_.resize(kColumns * capacity_);
    lay_out();
  }
  std::size_t capacity() const { return capacity_; }
  /// Pointers to the columns (valid until the next reserve()).
  const Layout& columns() const { return columns_; }
  std::size_t bytes() const { return data_.capacity() * sizeof(double); }

 private:
  void lay_out() {
    ColumnCursor c(data_.data(), capacity_);
    columns_ = Layout::lay_out(c);
  }
  void take(ColumnTable& o) {
    data_ = std::move(o.data_);
    capacity_ = o.capacity_;
    lay_out();
    o.data_ = {};
    o.capacity_ = 0;
    o.lay_out();
  }

  std::vector<double> data_;
  std::size_t capacity_ = 0;
  Layout columns_;
};

/// Per particle, what the AVX-512 loops load as whole records (one or two
/// loads and a transpose) instead of gathering field by field: the pair
/// listing its place, the paper law's pair kernel its motion. Copies of the
/// particle arrays, written at the start of each force pass.
struct ParticleRecords {
  double* place = nullptr;   ///< 4 doubles per particle: x, y, z (m), radius (m)
  double* motion = nullptr;  ///< 8 doubles per particle: v (m/s), w (rad/s), mass (kg), 0;
                             ///< null where no kernel reads them (fill_records skips them)
  /// The AVX-512 listing prefetches the partners' records this many entries
  /// ahead; 0 where they stay in cache from step to step, and the prefetches
  /// would only cost instructions (records_for() in forces.cpp).
  std::uint32_t prefetch_ahead = 0;
};

/// A large bed, for the force pass: its records and reactions do not stay in
/// cache from one of the pass's loops to the next. Its listing prefetches
/// the partners' records, and its rows' loop gathers the reactions of the
/// blocks it can (engine/forces.cpp; bench/README.md, "Large beds"). On
/// smaller beds neither gains: at 1 600 spheres the prefetches cost 1.5 %,
/// and the early gathers change nothing measurable on one or two threads.
inline constexpr std::uint32_t kLargeBedParticles = 65536;

/// Scratch of the force pass, kept from step to step so that the step loop
/// does not allocate once it has warmed up. It holds nothing a checkpoint
/// needs: every pass overwrites what it reads.
class ForceWorkspace {
 public:
  /// One thread's buffers for one block of rows: its touching pairs and wall
  /// contacts, listed in order, with what the contact law returned for each.
  struct Block {
    /// Per touching pair: its particles and its entry in the pair list.
    std::vector<std::uint32_t> pair_i, pair_j, pair_entry;
    ColumnTable<PairColumns> pair;
    /// Per wall contact: its particle and its entry in the wall list.
    std::vector<std::uint32_t> wall_i, wall_entry;
    ColumnTable<WallColumns> wall;
    MeshRowScratch mesh;
    /// The deepest relative overlap of the thread's blocks in this pass.
    double max_relative_overlap = 0.0;
    void reserve_pairs(std::size_t n);
    void reserve_walls(std::size_t n);
  };
  /// Buffers of thread t (grown when more threads run).
  Block& block(int t) { return blocks_[std::size_t(t)]; }
  void ensure_threads(int n);
  /// Bytes held (capacities).
  std::size_t memory_bytes() const;
  /// Frees every buffer (the next pass allocates them again): the step does
  /// it before a list rebuild, so that the two peaks of memory do not add.
  void release();

  /// The reactions on the second particle of the touching pairs, one slot
  /// per pair: the pairs of the block of rows that starts at entry e0 take
  /// slots e0, e0 + 1, ...; slot `entries` stays zero. slot[e] is the slot of
  /// entry e, the zero one if it does not touch.
  ColumnTable<ReactionColumns> reaction;
  std::vector<std::uint32_t> slot;
  void reserve_entries(std::size_t entries);

  /// Room for n particles' records, 64-byte aligned.
  ParticleRecords records(std::size_t n);
  /// The records hold the particles as they are now: the step's predictor
  /// filled them (Simulation::predict, or the pass before, Lookahead), and
  /// the force pass reads them without filling them again. The force pass
  /// clears it (its corrector moves the particles) unless it filled them for
  /// the next step; release() clears it.
  bool records_current = false;
  /// The records' bytes per particle in this build (0 where the force pass
  /// does not use them: builds without AVX-512).
  static std::size_t record_bytes_per_particle();

  /// How the threads split one of the pass's loops over particles: into
  /// contiguous ranges of the estimated cost (forces.cpp, cost_blocks), each
  /// thread's in proportion to the speed it showed in the passes before, so
  /// that the threads reach the loop's end together. Which thread takes a
  /// particle changes no bit of the results.
  class LoopSplit {
   public:
    /// Prefix sums of the blocks' costs: cost[b] for blocks [0, b) of
    /// `block` particles each, of `particles` in all; within a block the
    /// cost counts as spread evenly.
    std::vector<double> cost;
    std::uint32_t block = 1, particles = 0;
    /// Before the pass's region, for a team of `threads`.
    void prepare(int threads);
    /// The first particle of thread t of `threads` (t = threads: the end).
    std::uint32_t edge(int t, int threads) const;
    /// Thread t's time (s) for its blocks in this pass.
    void timed(int t, double seconds) { seconds_[std::size_t(t)] = seconds; }
    /// After the region: each thread's speed from its time and its blocks.
    void learn();

   private:
    double cost_at(std::uint32_t particle) const;  ///< of the particles before it
    std::vector<double> speed_;    ///< per thread: cost per second, smoothed; 0 unknown
    std::vector<double> share_;    ///< prefix sums of the speeds' shares
    std::vector<double> seconds_;  ///< per thread, this pass
  };
  LoopSplit row_split, gather_split;
  /// Per block of rows: 1 if the rows' loop gathered its reactions (forces.cpp).
  std::vector<std::uint8_t> gathered;
  /// The particle count from which the pass takes the large bed's paths
  /// (kLargeBedParticles; tests lower it).
  std::uint32_t large_bed_particles = kLargeBedParticles;
  /// Whether a pass over n particles takes them.
  bool large_bed(std::size_t n) const { return n >= large_bed_particles; }

  /// Which rows' pairs the pass's statistics count (a rank counts the rows
  /// of the particles it owns, parallel/); null: all.
  const std::uint8_t* counted_rows = nullptr;

 private:
  std::vector<Block> blocks_;
  std::vector<double> records_;  ///< ParticleRecords' storage
};

}  // namespace demix
