// Neighbour search: linked cells and Verlet lists with a skin.
//
// At a rebuild the particles are sorted by cell (so that neighbours are near
// in memory), then two lists are built:
//   - a half list of particle pairs (i < j) whose surfaces are closer than the
//     skin, in CSR form, plus its transpose (for each j, the entries where it
//     is the partner) so that forces can be gathered per particle in a fixed
//     order, whatever the number of threads;
//   - a list of (particle, wall) entries closer than the skin: the planes and
//     rectangles within reach, then, for each mesh body within reach, the
//     contact regions its nearby triangles may touch the particle in (one
//     entry per region: a flat patch, a crease, a corner), with the
//     candidate triangles themselves in a list of their own
//     (neighbor/wall_rows.cpp).
// Each entry carries the tangential spring of its contact; springs survive
// rebuilds and reorderings. A mesh contact keeps its spring while it stays
// in one region: across the internal edges of a flat patch, along a
// straight crease. The lists stay valid while no particle has moved
// more than half the skin and no particle plus wall more than the skin.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "demix/geometry/mesh_grid.hpp"
#include "demix/geometry/walls.hpp"
#include "demix/particles/particles.hpp"

namespace demix {

/// Particles per block of the force pass's loops (engine/forces.cpp), and of
/// the step's other loops over particles and the rows a rebuild gives each
/// thread: the predictor and the rebuild split the blocks evenly among the
/// threads (a static schedule), the force pass by their cost
/// (ForceWorkspace::LoopSplit), so that a thread works on nearly the same
/// particles in every loop and finds them in its own cache. A block's
/// contacts and their results stay in the L1 cache.
inline constexpr std::uint32_t kParticlesPerBlock = 64;

/// Particle pairs that may touch (half list, i < j), with contact history.
struct PairList {
  std::vector<std::uint32_t>
      row_start;  ///< n + 1 offsets; entries of i are [row_start[i], row_start[i+1])
  std::vector<std::uint32_t> partner;  ///< j of each entry, ascending within a row
  std::vector<Vec3> spring;            ///< tangential spring, m; zero when not touching
  /// Transpose: entries where particle j is the partner are
  /// col_entry[col_start[j] .. col_start[j+1]), ascending.
  std::vector<std::uint32_t> col_start, col_entry;

  std::size_t entries() const { return partner.size(); }
};

/// (particle, wall) pairs that may touch, with contact history.
struct WallList {
  std::vector<std::uint32_t> row_start;
  /// Ascending within a row: wall elements (k < WallSet::size()), then the
  /// contact regions of mesh bodies (WallSet::key_base(b) + key).
  std::vector<std::uint32_t> element;
  std::vector<Vec3> spring;
  /// The mesh triangles within reach of particle i:
  /// mesh_triangle[mesh_start[i] .. mesh_start[i+1]), ascending, numbered
  /// over all meshes (WallSet::triangle_base(b) + t).
  std::vector<std::uint32_t> mesh_start, mesh_triangle;

  std::size_t entries() const { return element.size(); }
};

/// A rebuild over one rank's share of the particles (parallel/): the rank
/// holds the particles it owns and copies (ghosts) of those near its
/// subdomain. The cells are those of the whole system, so that the order
/// of the particles (by cell, then id) is a subsequence of a serial run's.
struct RankShare {
  Vec3 lo, hi;                ///< bounding box of all ranks' particles, m
  std::size_t particles = 0;  ///< over all ranks
  double r_max = 0.0;         ///< largest radius over all ranks, m
  /// In: by index before the rebuild, whether the rank owns the particle.
  /// Pairs of two ghosts are not listed and ghosts get no wall rows.
  std::vector<std::uint8_t> owned;
  /// The tangential spring of the pair (id a, id b) seen from a, and of
  /// (id, wall element): carried from the owners' contacts, zero if none.
  std::function<Vec3(std::int64_t, std::int64_t)> pair_spring;
  std::function<Vec3(std::int64_t, std::uint32_t)> wall_spring;
  /// Out: owned in the new order.
  std::vector<std::uint8_t> owned_sorted;
};

class NeighborSearch {
 public:
  explicit NeighborSearch(double skin = 1e-3) : skin_(skin) {}

  double skin() const { return skin_; }

  /// True when the lists may miss a contact: some particle moved more than
  /// half the skin since the last build, or a particle and a body together
  /// more than the skin (a body's move: its translation, or for a rotating
  /// body the largest displacement of a point of its bounding box,
  /// max_pose_distance). Always true before the first build.
  bool needs_rebuild(const Particles& p, const WallSet& wall_set) const;

  /// Largest distance a particle has moved since the last build, m.
  double max_displacement(const Particles& p) const;

  /// The largest squared displacement (m^2) of particles [begin, end) since
  /// the last build; infinite before the first build. For a step that fuses
  /// this check into its own particle loop. With `owned` (a rank's share),
  /// only the particles i with owned[i] count.
  double max_displacement2(const Particles& p, std::size_t begin, std::size_t end,
                           const std::uint8_t* owned = nullptr) const;
  /// needs_rebuild() given max_displacement(p) (m), already computed.
  bool needs_rebuild(double max_displacement, const WallSet& wall_set) const;

  /// Sorts the particles by cell and rebuilds both lists, keeping the springs
  /// of contacts that persist: the old lists kept aside, the particles
  /// sorted, the rows built (each thread the rows it will evaluate), the
  /// transpose, the reference state of the rebuild criterion.
  /// With a share (parallel/), the cells are the whole system's and the
  /// springs come from the share, not from the old lists.
  void rebuild(Particles& p, const WallSet& wall_set, RankShare* share = nullptr);

  /// Takes lists (rows only; the transpose and the rows of the entries are
  /// derived here) and their reference state, as of a rebuild.
  void adopt(PairList pair_list, WallList wall_list, std::vector<Vec3> x_ref,
             std::vector<Vec3> body_ref, std::vector<double> angle_ref, std::uint64_t rebuilds);

  /// The cell of each particle at the last rebuild (in the particles' order).
  const std::vector<std::uint32_t>& cells() const { return cell_of_; }

  PairList pairs;
  WallList walls;

  /// Bytes held by the lists and the kept buffers (capacities).
  std::size_t memory_bytes() const;

  std::uint64_t rebuilds() const { return rebuilds_; }
  void set_rebuilds(std::uint64_t n) { rebuilds_ = n; }
  const std::vector<Vec3>& reference_positions() const { return x_ref_; }
  const std::vector<Vec3>& reference_body_offsets() const { return body_ref_; }
  /// The rotating bodies' angles at the last build (rad; 0 for the others).
  const std::vector<double>& reference_body_angles() const { return angle_ref_; }
  /// Restores the reference state of a checkpoint (lists are restored directly).
  /// Call it after assigning `pairs` and `walls` directly: it also rebuilds
  /// what is derived from the lists (entry_rows()).
  void set_reference(std::vector<Vec3> x_ref, std::vector<Vec3> body_ref,
                     std::vector<double> angle_ref) {
    x_ref_ = std::move(x_ref);
    body_ref_ = std::move(body_ref);
    angle_ref_ = std::move(angle_ref);
    built_ = true;
    index_entry_rows();
  }
  /// How far body b's points may have moved since the last build, m.
  double body_displacement(const WallSet& wall_set, int b) const;
  bool built() const { return built_; }

  /// The row (first particle) of each pair entry: derived from
  /// pairs.row_start, kept for the force pass.
  const std::vector<std::uint32_t>& entry_rows() const { return entry_row_; }
  /// For each block of kParticlesPerBlock particles, the first row with a
  /// pair entry whose partner is in the block (the particle count if none):
  /// once rows [r, end of the block) are summed, for any r up to it, the
  /// block's reactions are all in. Derived with entry_rows().
  const std::vector<std::uint32_t>& first_reaction_rows() const { return first_reaction_row_; }

 private:
  struct Grid;  ///< the cells of a rebuild (neighbor_list.cpp)

  // The steps of rebuild().
  /// Swaps the lists into old_; true if their springs can be carried over
  /// (a previous build of n particles).
  bool keep_old_lists(std::size_t n);
  /// Sorts the particles by cell, then id (p.permute), and indexes the cells.
  Grid sort_by_cell(Particles& p);
  /// Whether pair (i, j), in the new order, is listed (a share lists no pair
  /// of two ghosts).
  bool listed(std::uint32_t i, std::uint32_t j) const {
    return !share_ || share_->owned_sorted[i] || share_->owned_sorted[j];
  }
  /// The pair and wall rows: each thread counts and lists its share of rows
  /// (count_rows), the offsets are summed (size_lists), then each fills its
  /// rows with their springs (fill_rows).
  void build_rows(const Particles& p, const WallSet& wall_set, const Grid& grid, bool carry);
  /// One thread's wall rows while they are built: the entries and the
  /// candidate triangles of its rows one after the other, and the buffers
  /// of a mesh query.
  struct WallRows {
    std::vector<std::uint32_t> ids, triangles;
    std::vector<std::uint32_t> found, keys, scratch;
  };
  void count_rows(const Particles& p, const WallSet& wall_set, const Grid& grid, std::uint32_t b,
                  std::uint32_t e, std::vector<std::uint32_t>& mine, WallRows& walls);
  void size_lists(std::uint32_t n);
  void fill_rows(const Particles& p, bool carry, std::uint32_t b, std::uint32_t e,
                 const std::vector<std::uint32_t>& mine, const WallRows& walls);

  // The wall part of the rows (wall_rows.cpp).
  /// The grid of each mesh body, made for the cells of this rebuild (kept
  /// while the mesh and the cell size stay the same).
  void bin_meshes(const WallSet& wall_set, double cell);
  /// Lists particle i's wall entries and mesh candidates into `rows`;
  /// returns their counts.
  std::pair<std::uint32_t, std::uint32_t> list_wall_row(const Particles& p, const WallSet& wall_set,
                                                        std::uint32_t i, WallRows& rows) const;
  /// Copies the rows [b, e) of `rows` into the wall list, with the springs
  /// of the old list for the entries that persist (carry).
  void fill_wall_rows(const Particles& p, bool carry, std::uint32_t b, std::uint32_t e,
                      const WallRows& rows);
  /// Calls visit(j) for every j > i within the skin of i, ascending.
  template <class Visit>
  void for_each_candidate(const Particles& p, const Grid& grid, std::uint32_t i,
                          Visit&& visit) const;
  void build_transpose();
  /// The positions and body offsets the rebuild criterion compares with.
  void remember_reference(const Particles& p, const WallSet& wall_set);

  double skin_;
  RankShare* share_ = nullptr;  ///< during a rebuild with a share
  bool built_ = false;
  std::uint64_t rebuilds_ = 0;
  /// entry_row_ and first_reaction_row_ from the lists.
  void index_entry_rows();
  std::vector<std::uint32_t> entry_row_, first_reaction_row_;
  std::vector<Vec3> x_ref_;        ///< positions at the last build
  std::vector<Vec3> body_ref_;     ///< body offsets at the last build
  std::vector<double> angle_ref_;  ///< rotating bodies' angles at the last build, rad
  struct MeshBins {
    const TriangleMesh* mesh = nullptr;
    MeshGrid grid;
  };
  std::vector<MeshBins> mesh_bins_;  ///< per body (empty for one without a mesh)
  // Buffers of rebuild() (they hold nothing a checkpoint needs): the lists
  // of the previous build while the new ones are made, the cell sort, each
  // thread's rows, the permutation's spare arrays. All but the cell sort's
  // are freed at the end of a rebuild, so that they do not add to the peak
  // memory of the force pass.
  struct OldLists {
    std::vector<std::uint32_t> pair_row, partner, wall_row, element;
    std::vector<Vec3> pair_spring, wall_spring;
  } old_;
  std::vector<std::uint32_t> cell_of_, cell_start_, order_, fill_;
  std::vector<std::vector<std::uint32_t>> local_;
  std::vector<WallRows> wall_local_;
  Particles::PermuteScratch scratch_;
};

}  // namespace demix
