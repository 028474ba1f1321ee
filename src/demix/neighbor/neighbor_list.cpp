#include "demix/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace demix {

namespace {

/// A contact carried over a rebuild: (row, column) in the new order and spring.
struct Carried {
  std::uint32_t row, col;
  Vec3 spring;
};

/// Sorts carried contacts by (row, col) and returns CSR offsets by row.
std::vector<std::uint32_t> index_rows(std::vector<Carried>& c, std::size_t rows) {
  std::sort(c.begin(), c.end(), [](const Carried& a, const Carried& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  std::vector<std::uint32_t> start(rows + 1, 0);
  for (const Carried& k : c)
    ++start[k.row + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  return start;
}

/// Uniform grid of cubic cells over the particles' bounding box.
struct Grid {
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
};

Grid make_grid(const Particles& p, double cell_size) {
  Vec3 lo = p.x[0], hi = p.x[0];
  for (const Vec3& x : p.x) {
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  // Keep the number of cells O(N) even if a particle flies far away.
  const double max_cells = 8.0 * static_cast<double>(p.size()) + 64.0;
  Grid g;
  g.lo = lo;
  for (;;) {
    const auto n = [&](double extent) { return static_cast<int>(extent / cell_size) + 1; };
    g.nx = n(hi.x - lo.x), g.ny = n(hi.y - lo.y), g.nz = n(hi.z - lo.z);
    if (double(g.nx) * g.ny * g.nz <= max_cells) break;
    cell_size *= 1.5;
  }
  g.inv_cell = 1.0 / cell_size;
  return g;
}

}  // namespace

double NeighborSearch::max_displacement2(const Particles& p, std::size_t begin,
                                         std::size_t end) const {
  if (!built_ || x_ref_.size() != p.size()) return INFINITY;
  double m2 = 0.0;
  for (std::size_t i = begin; i < end; ++i)
    m2 = std::max(m2, norm2(p.x[i] - x_ref_[i]));
  return m2;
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
    db = std::max(db, norm(wall_set.body_offset(static_cast<int>(b)) - body_ref_[b]));
  return 2.0 * dp > skin_ || dp + db > skin_;
}

void NeighborSearch::rebuild(Particles& p, const WallSet& wall_set) {
  const std::size_t n = p.size();
  ++rebuilds_;

  // 1. Remember the springs of current contacts, by old index.
  std::vector<Carried> pair_springs, wall_springs;
  if (built_ && pairs.row_start.size() == n + 1) {
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t e = pairs.row_start[i]; e < pairs.row_start[i + 1]; ++e)
        if (pairs.spring[e] != Vec3{})
          pair_springs.push_back({i, pairs.partner[e], pairs.spring[e]});
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t e = walls.row_start[i]; e < walls.row_start[i + 1]; ++e)
        if (walls.spring[e] != Vec3{})
          wall_springs.push_back({i, walls.element[e], walls.spring[e]});
  }

  if (n == 0) {
    pairs = {};
    walls = {};
    pairs.row_start.assign(1, 0);
    pairs.col_start.assign(1, 0);
    walls.row_start.assign(1, 0);
    built_ = true;
    return;
  }

  // 2. Sort particles by cell (counting sort, stable: deterministic).
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  const Grid grid = make_grid(p, 2.0 * r_max + skin_);
  const std::size_t cells = std::size_t(grid.nx) * grid.ny * grid.nz;
  cell_of_.resize(n);
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = grid.cell(p.x[i]);
    ++cell_start_[cell_of_[i] + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  order_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i)
      order_[fill[cell_of_[i]]++] = i;
  }
  p.permute(order_);
  std::vector<std::uint32_t> old_to_new(n);
  for (std::uint32_t k = 0; k < n; ++k)
    old_to_new[order_[k]] = k;
  for (std::uint32_t k = 0; k < n; ++k)
    cell_of_[k] = grid.cell(p.x[k]);

  // Carried springs in the new numbering; a pair's spring belongs to its
  // lower index, so it flips sign when the order of the pair flips.
  for (Carried& c : pair_springs) {
    std::uint32_t a = old_to_new[c.row], b = old_to_new[c.col];
    if (a > b) std::swap(a, b), c.spring = -c.spring;
    c.row = a, c.col = b;
  }
  for (Carried& c : wall_springs)
    c.row = old_to_new[c.row];
  const auto pair_start = index_rows(pair_springs, n);
  const auto wall_start = index_rows(wall_springs, n);

  // 3. Pair rows: count, then fill. Neighbour cells are visited in ascending
  //    cell order, which is ascending particle order: rows come out sorted.
  const auto for_each_candidate = [&](std::uint32_t i, auto&& visit) {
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
  };

  pairs.row_start.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for_each_candidate(i, [&](std::uint32_t) { ++count; });
    pairs.row_start[i + 1] = count;
  }
  std::partial_sum(pairs.row_start.begin(), pairs.row_start.end(), pairs.row_start.begin());
  const std::size_t entries = pairs.row_start[n];
  pairs.partner.resize(entries);
  pairs.spring.assign(entries, Vec3{});
  pairs.reaction_force.assign(entries, Vec3{});
  pairs.reaction_torque.assign(entries, Vec3{});
#pragma omp parallel for schedule(static)
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t e = pairs.row_start[i];
    std::uint32_t k = pair_start[i];
    for_each_candidate(i, [&](std::uint32_t j) {
      while (k < pair_start[i + 1] && pair_springs[k].col < j)
        ++k;
      if (k < pair_start[i + 1] && pair_springs[k].col == j)
        pairs.spring[e] = pair_springs[k].spring;
      pairs.partner[e++] = j;
    });
  }

  // Transpose, filled in ascending entry order.
  pairs.col_start.assign(n + 1, 0);
  for (std::uint32_t j : pairs.partner)
    ++pairs.col_start[j + 1];
  std::partial_sum(pairs.col_start.begin(), pairs.col_start.end(), pairs.col_start.begin());
  pairs.col_entry.resize(entries);
  {
    std::vector<std::uint32_t> fill(pairs.col_start.begin(), pairs.col_start.end() - 1);
    for (std::uint32_t e = 0; e < entries; ++e)
      pairs.col_entry[fill[pairs.partner[e]]++] = e;
  }

  // 4. Wall rows.
  WallList& wl = walls;
  wl.row_start.assign(n + 1, 0);
  wl.element.clear();
  wl.spring.clear();
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t k = wall_start[i];
    for (std::uint32_t el = 0; el < wall_set.size(); ++el) {
      if (wall_set.closest(el, p.x[i]).distance >= p.radius[i] + skin_) continue;
      while (k < wall_start[i + 1] && wall_springs[k].col < el)
        ++k;
      const bool carried = k < wall_start[i + 1] && wall_springs[k].col == el;
      wl.element.push_back(el);
      wl.spring.push_back(carried ? wall_springs[k].spring : Vec3{});
    }
    wl.row_start[i + 1] = static_cast<std::uint32_t>(wl.element.size());
  }

  // 5. Reference state for the rebuild criterion.
  x_ref_ = p.x;
  body_ref_.resize(wall_set.bodies().size());
  for (std::size_t b = 0; b < body_ref_.size(); ++b)
    body_ref_[b] = wall_set.body_offset(int(b));
  built_ = true;
}

}  // namespace demix
