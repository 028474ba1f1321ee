#include "demix/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <omp.h>

#include "demix/core/free_memory.hpp"

namespace demix {

/// Uniform grid of cubic cells over the particles' bounding box.
struct NeighborSearch::Grid {
  Vec3 lo;
  double inv_cell = 0;
  int nx = 1, ny = 1, nz = 1;

  int coord(double v, double l, int n) const {
    return std::clamp(static_cast<int>((v - l) * inv_cell), 0, n - 1);
  }
  std::uint32_t cell(const Vec3& p) const {
    const int cx = coord(p.x, lo.x, nx), cy = coord(p.y, lo.y, ny), cz = coord(p.z, lo.z, nz);
    return static_cast<std::uint32_t>((cz * ny + cy) * nx + cx);
  }
  std::size_t cells() const { return std::size_t(nx) * ny * nz; }

  /// Cells of at least cell_size (m) over the particles (at least one).
  static Grid over(const Particles& p, double cell_size) {
    Vec3 lo = p.x[0], hi = p.x[0];
    for (const Vec3& x : p.x) {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    return over(lo, hi, p.size(), cell_size);
  }
  /// Cells of at least cell_size (m) over the box [lo, hi] of n particles.
  static Grid over(const Vec3& lo, const Vec3& hi, std::size_t n, double cell_size) {
    // Keep the number of cells O(N) even if a particle flies far away.
    const double max_cells = 8.0 * static_cast<double>(n) + 64.0;
    Grid g;
    g.lo = lo;
    for (;;) {
      const auto cells = [&](double extent) { return static_cast<int>(extent / cell_size) + 1; };
      g.nx = cells(hi.x - lo.x), g.ny = cells(hi.y - lo.y), g.nz = cells(hi.z - lo.z);
      if (double(g.nx) * g.ny * g.nz <= max_cells) break;
      cell_size *= 1.5;
    }
    g.inv_cell = 1.0 / cell_size;
    return g;
  }
};

namespace {
template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::size_t NeighborSearch::memory_bytes() const {
  std::size_t b = bytes(pairs.row_start) + bytes(pairs.partner) + bytes(pairs.spring) +
                  bytes(entry_row_) + bytes(pairs.col_start) + bytes(pairs.col_entry) +
                  bytes(walls.row_start) + bytes(walls.element) + bytes(walls.spring) +
                  bytes(walls.mesh_start) + bytes(walls.mesh_triangle) + bytes(x_ref_) +
                  bytes(body_ref_) + bytes(angle_ref_) + bytes(cell_of_) + bytes(cell_start_) +
                  bytes(order_) + bytes(fill_);
  for (const auto& l : local_)
    b += bytes(l);
  for (const MeshBins& m : mesh_bins_)
    b += m.grid.memory_bytes();
  return b;
}

void NeighborSearch::index_entry_rows() {
  const std::size_t n = pairs.row_start.empty() ? 0 : pairs.row_start.size() - 1;
  entry_row_.resize(pairs.partner.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = pairs.row_start[i]; e < pairs.row_start[i + 1]; ++e)
      entry_row_[e] = std::uint32_t(i);
  // A particle's first transposed entry (they ascend) is its lowest row.
  const std::size_t blocks = (n + kParticlesPerBlock - 1) / kParticlesPerBlock;
  first_reaction_row_.assign(blocks, std::uint32_t(n));
  if (pairs.col_start.size() != n + 1) return;
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t j = b * kParticlesPerBlock; j < std::min(n, (b + 1) * kParticlesPerBlock); ++j)
      if (pairs.col_start[j] < pairs.col_start[j + 1])
        first_reaction_row_[b] =
            std::min(first_reaction_row_[b], entry_row_[pairs.col_entry[pairs.col_start[j]]]);
}

namespace {

/// max over i in [begin, end) of |x_i - x0_i|^2, where counted(i).
template <class Counted>
double max_moved2(const Vec3* __restrict x, const Vec3* __restrict x0, std::size_t begin,
                  std::size_t end, Counted counted) {
  double m2 = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double d2 = norm2(x[i] - x0[i]);
    m2 = std::max(m2, counted(i) ? d2 : 0.0);
  }
  return m2;
}

}  // namespace

double NeighborSearch::max_displacement2(const Particles& p, std::size_t begin, std::size_t end,
                                         const std::uint8_t* owned) const {
  if (!built_ || x_ref_.size() != p.size()) return INFINITY;
  if (!owned)
    return max_moved2(p.x.data(), x_ref_.data(), begin, end, [](std::size_t) { return true; });
  return max_moved2(p.x.data(), x_ref_.data(), begin, end,
                    [owned](std::size_t i) { return owned[i] != 0; });
}

double NeighborSearch::max_displacement(const Particles& p) const {
  return std::sqrt(max_displacement2(p, 0, p.size()));
}

bool NeighborSearch::needs_rebuild(const Particles& p, const WallSet& wall_set) const {
  if (!built_ || x_ref_.size() != p.size()) return true;
  return needs_rebuild(max_displacement(p), wall_set);
}

bool NeighborSearch::needs_rebuild(double dp, const WallSet& wall_set) const {
  if (!built_ || !(dp < INFINITY)) return true;
  double db = 0.0;
  for (std::size_t b = 0; b < wall_set.bodies().size(); ++b)
    db = std::max(db, body_displacement(wall_set, int(b)));
  return 2.0 * dp > skin_ || dp + db > skin_;
}

double NeighborSearch::body_displacement(const WallSet& wall_set, int b) const {
  const std::size_t k = std::size_t(b);
  if (!wall_set.body_rotates(b)) return norm(wall_set.body_offset(b) - body_ref_[k]);
  const BoundingBox& box = wall_set.body_box(b);
  return max_pose_distance(wall_set.body_pose(b), wall_set.pose_at_angle(b, angle_ref_[k]), box.lo,
                           box.hi);
}

namespace {

/// The spring an old list holds for the pair of old indices (a, b), seen
/// from a: a pair's spring belongs to its lower index, so it flips sign when
/// the order of the pair flips. Zero if the pair was not listed.
Vec3 old_pair_spring(const std::vector<std::uint32_t>& row_start,
                     const std::vector<std::uint32_t>& partner, const std::vector<Vec3>& spring,
                     std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  for (std::uint32_t e = row_start[lo]; e < row_start[lo + 1]; ++e) {
    if (partner[e] < hi) continue;
    if (partner[e] > hi) break;  // rows are sorted
    return a < b ? spring[e] : -spring[e];
  }
  return Vec3{};
}

/// Thread t's share [begin, end) of n rows: whole blocks of the force pass,
/// split as a static OpenMP schedule splits them (the first threads take one
/// more), so that the thread builds the rows it will then evaluate.
std::pair<std::uint32_t, std::uint32_t> share(std::uint32_t n, int t, int threads) {
  const std::uint32_t blocks = (n + kParticlesPerBlock - 1) / kParticlesPerBlock;
  const std::uint32_t q = blocks / std::uint32_t(threads), r = blocks % std::uint32_t(threads);
  const auto at = [&](std::uint32_t k) {
    return std::min(n, (k * q + std::min(k, r)) * kParticlesPerBlock);
  };
  return {at(std::uint32_t(t)), at(std::uint32_t(t) + 1)};
}

}  // namespace

void NeighborSearch::rebuild(Particles& p, const WallSet& wall_set, RankShare* share) {
  ++rebuilds_;
  share_ = share;
  const bool carry = keep_old_lists(p.size()) || share;
  if (share) share->owned_sorted.clear();
  if (p.size() == 0) {
    share_ = nullptr;
    cell_of_.clear();
    pairs = {};
    walls = {};
    pairs.row_start.assign(1, 0);
    pairs.col_start.assign(1, 0);
    walls.row_start.assign(1, 0);
    walls.mesh_start.assign(1, 0);
    // The bodies' poses still: an empty share's rebuild decision is every
    // other rank's (a stale pose would rebuild here alone).
    remember_reference(p, wall_set);
    return;
  }
  const Grid grid = sort_by_cell(p);
  bin_meshes(wall_set, 1.0 / grid.inv_cell);
  build_rows(p, wall_set, grid, carry);
  build_transpose();
  // Memory: the old lists and the rows' buffers are needed only while
  // building (the peak of a rebuild is the old and the new lists together).
  old_ = {};
  for (auto& l : local_)
    free_memory(l);
  for (auto& l : wall_local_)
    l = {};
  index_entry_rows();
  remember_reference(p, wall_set);
  share_ = nullptr;
}

void NeighborSearch::adopt(PairList pair_list, WallList wall_list, std::vector<Vec3> x_ref,
                           std::vector<Vec3> body_ref, std::vector<double> angle_ref,
                           std::uint64_t rebuilds) {
  pairs = std::move(pair_list);
  walls = std::move(wall_list);
  build_transpose();
  free_memory(fill_);
  rebuilds_ = rebuilds;
  set_reference(std::move(x_ref), std::move(body_ref), std::move(angle_ref));
}

bool NeighborSearch::keep_old_lists(std::size_t n) {
  // Indexed by the old particle order, to carry the springs of contacts that
  // persist.
  const bool carry = built_ && pairs.row_start.size() == n + 1 && walls.row_start.size() == n + 1;
  old_.pair_row.swap(pairs.row_start);
  old_.partner.swap(pairs.partner);
  old_.pair_spring.swap(pairs.spring);
  old_.wall_row.swap(walls.row_start);
  old_.element.swap(walls.element);
  old_.wall_spring.swap(walls.spring);
  walls.mesh_start.clear();
  walls.mesh_triangle.clear();
  return carry;
}

NeighborSearch::Grid NeighborSearch::sort_by_cell(Particles& p) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  const Grid grid =
      share_ ? Grid::over(share_->lo, share_->hi, share_->particles, 2.0 * share_->r_max + skin_)
             : Grid::over(p, 2.0 * *std::max_element(p.radius.begin(), p.radius.end()) + skin_);
  // A counting sort, then each cell by id: the order depends on the
  // positions and ids only, not on the order before, so that a rank's
  // particles are in the order a serial run gives them.
  cell_of_.resize(n);
  cell_start_.assign(grid.cells() + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    cell_of_[i] = grid.cell(p.x[i]);
    ++cell_start_[cell_of_[i] + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  order_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i)
    order_[fill_[cell_of_[i]]++] = i;
  for (std::size_t c = 0; c < grid.cells(); ++c)
    if (cell_start_[c + 1] - cell_start_[c] > 1)
      std::sort(order_.begin() + cell_start_[c], order_.begin() + cell_start_[c + 1],
                [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  p.permute(order_, scratch_);
  if (share_) {
    share_->owned_sorted.resize(n);
    for (std::uint32_t k = 0; k < n; ++k)
      share_->owned_sorted[k] = share_->owned[order_[k]];
  }
  scratch_ = {};  // memory: only while permuting
  // Cells in the new order (a cell is a function of the position, which moved
  // with its particle).
  fill_.resize(n);
  for (std::uint32_t k = 0; k < n; ++k)
    fill_[k] = cell_of_[order_[k]];
  cell_of_.swap(fill_);
  return grid;
}

template <class Visit>
void NeighborSearch::for_each_candidate(const Particles& p, const Grid& grid, std::uint32_t i,
                                        Visit&& visit) const {
  const std::uint32_t c = cell_of_[i];
  const int cx = int(c % grid.nx), cy = int(c / grid.nx % grid.ny),
            cz = int(c / (grid.nx * grid.ny));
  const Vec3 xi = p.x[i];
  const double ri = p.radius[i] + skin_;
  for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, grid.nz - 1); ++z)
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, grid.ny - 1); ++y) {
      const int row = (z * grid.ny + y) * grid.nx;
      const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, grid.nx - 1);
      // Cells x0..x1 of this row are contiguous in particle order.
      const std::uint32_t j0 = std::max(cell_start_[row + x0], i + 1);
      const std::uint32_t j1 = cell_start_[row + x1 + 1];
      for (std::uint32_t j = j0; j < j1; ++j) {
        const double cut = ri + p.radius[j];
        if (norm2(xi - p.x[j]) < cut * cut) visit(j);
      }
    }
}

void NeighborSearch::build_rows(const Particles& p, const WallSet& wall_set, const Grid& grid,
                                bool carry) {
  const std::uint32_t n = static_cast<std::uint32_t>(p.size());
  pairs.row_start.assign(n + 1, 0);
  walls.row_start.assign(n + 1, 0);
  walls.mesh_start.assign(n + 1, 0);
  local_.resize(std::size_t(omp_get_max_threads()));
  wall_local_.resize(std::size_t(omp_get_max_threads()));
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), t = omp_get_thread_num();
    const auto [b, e] = share(n, t, threads);
    std::vector<std::uint32_t>& mine = local_[std::size_t(t)];
    WallRows& mine_walls = wall_local_[std::size_t(t)];
    count_rows(p, wall_set, grid, b, e, mine, mine_walls);
#pragma omp barrier
#pragma omp single
    size_lists(n);
    fill_rows(p, carry, b, e, mine, mine_walls);
  }
}

void NeighborSearch::count_rows(const Particles& p, const WallSet& wall_set, const Grid& grid,
                                std::uint32_t b, std::uint32_t e, std::vector<std::uint32_t>& mine,
                                WallRows& mine_walls) {
  mine.clear();
  mine_walls.ids.clear();
  mine_walls.triangles.clear();
  for (std::uint32_t i = b; i < e; ++i) {
    const std::size_t before = mine.size();
    for_each_candidate(p, grid, i, [&](std::uint32_t j) {
      if (listed(i, j)) mine.push_back(j);
    });
    pairs.row_start[i + 1] = std::uint32_t(mine.size() - before);
    // Under a rank share only the rank's own particles list their walls.
    const bool wall_row = !share_ || share_->owned_sorted[i];
    const auto [entries, triangles] = wall_row ? list_wall_row(p, wall_set, i, mine_walls)
                                               : std::pair<std::uint32_t, std::uint32_t>{0, 0};
    walls.row_start[i + 1] = entries;
    walls.mesh_start[i + 1] = triangles;
  }
}

void NeighborSearch::size_lists(std::uint32_t n) {
  std::partial_sum(pairs.row_start.begin(), pairs.row_start.end(), pairs.row_start.begin());
  std::partial_sum(walls.row_start.begin(), walls.row_start.end(), walls.row_start.begin());
  std::partial_sum(walls.mesh_start.begin(), walls.mesh_start.end(), walls.mesh_start.begin());
  pairs.partner.resize(pairs.row_start[n]);
  pairs.spring.resize(pairs.row_start[n]);
  walls.element.resize(walls.row_start[n]);
  walls.spring.resize(walls.row_start[n]);
  walls.mesh_triangle.resize(walls.mesh_start[n]);
}

void NeighborSearch::fill_rows(const Particles& p, bool carry, std::uint32_t b, std::uint32_t e,
                               const std::vector<std::uint32_t>& mine, const WallRows& mine_walls) {
  std::copy(mine.begin(), mine.end(), pairs.partner.begin() + pairs.row_start[b]);
  for (std::uint32_t i = b; i < e; ++i)
    for (std::uint32_t k = pairs.row_start[i]; k < pairs.row_start[i + 1]; ++k)
      pairs.spring[k] = share_  ? share_->pair_spring(p.id[i], p.id[pairs.partner[k]])
                        : carry ? old_pair_spring(old_.pair_row, old_.partner, old_.pair_spring,
                                                  order_[i], order_[pairs.partner[k]])
                                : Vec3{};
  fill_wall_rows(p, carry, b, e, mine_walls);
}

void NeighborSearch::build_transpose() {
  // Filled in ascending entry order.
  const std::size_t n = pairs.row_start.size() - 1, entries = pairs.row_start[n];
  pairs.col_start.assign(n + 1, 0);
  for (std::uint32_t j : pairs.partner)
    ++pairs.col_start[j + 1];
  std::partial_sum(pairs.col_start.begin(), pairs.col_start.end(), pairs.col_start.begin());
  pairs.col_entry.resize(entries);
  fill_.assign(pairs.col_start.begin(), pairs.col_start.end() - 1);
  for (std::uint32_t e = 0; e < entries; ++e)
    pairs.col_entry[fill_[pairs.partner[e]]++] = e;
}

void NeighborSearch::remember_reference(const Particles& p, const WallSet& wall_set) {
  x_ref_ = p.x;
  body_ref_.resize(wall_set.bodies().size());
  angle_ref_.resize(wall_set.bodies().size());
  for (std::size_t b = 0; b < body_ref_.size(); ++b) {
    body_ref_[b] = wall_set.body_offset(int(b));
    angle_ref_[b] = wall_set.body_angle(int(b));
  }
  built_ = true;
}

}  // namespace demix
