#include "demix/geometry/mesh_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace demix {

namespace {

/// The bounding box of triangle t.
BoundingBox triangle_box(const TriangleMesh& m, std::uint32_t t) {
  const auto& v = m.triangle(t);
  BoundingBox b{m.vertex(v[0]), m.vertex(v[0])};
  for (int k = 1; k < 3; ++k) {
    const Vec3& x = m.vertex(v[k]);
    b.lo = {std::min(b.lo.x, x.x), std::min(b.lo.y, x.y), std::min(b.lo.z, x.z)};
    b.hi = {std::max(b.hi.x, x.x), std::max(b.hi.y, x.y), std::max(b.hi.z, x.z)};
  }
  return b;
}

}  // namespace

int MeshGrid::coord(double v, double lo, int n) const {
  // Clamped before the conversion: a far point must not overflow an int.
  const double c = std::floor((v - lo) * inv_cell_);
  return int(std::clamp(c, 0.0, double(n - 1)));
}

MeshGrid::MeshGrid(const TriangleMesh& mesh, double cell) : requested_(cell) {
  const BoundingBox& box = mesh.bounds();
  lo_ = box.lo;
  const double max_cells = 8.0 * double(mesh.triangle_count()) + 4096.0;
  for (;;) {
    const auto n = [&](double extent) { return int(std::floor(extent / cell)) + 1; };
    nx_ = n(box.hi.x - box.lo.x), ny_ = n(box.hi.y - box.lo.y), nz_ = n(box.hi.z - box.lo.z);
    if (double(nx_) * ny_ * nz_ <= max_cells) break;
    cell *= 1.5;
  }
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  // Each triangle in every cell its bounding box meets: counted, then filled
  // in ascending triangle order.
  start_.assign(cells() + 1, 0);
  const auto for_cells = [&](std::uint32_t t, auto&& f) {
    const BoundingBox b = triangle_box(mesh, t);
    const int x0 = coord(b.lo.x, lo_.x, nx_), x1 = coord(b.hi.x, lo_.x, nx_);
    const int y0 = coord(b.lo.y, lo_.y, ny_), y1 = coord(b.hi.y, lo_.y, ny_);
    const int z0 = coord(b.lo.z, lo_.z, nz_), z1 = coord(b.hi.z, lo_.z, nz_);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
          f(std::size_t((z * ny_ + y) * nx_ + x));
  };
  const auto triangles = std::uint32_t(mesh.triangle_count());
  for (std::uint32_t t = 0; t < triangles; ++t)
    for_cells(t, [&](std::size_t c) { ++start_[c + 1]; });
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  tris_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t t = 0; t < triangles; ++t)
    for_cells(t, [&](std::size_t c) { tris_[fill[c]++] = t; });
}

std::size_t MeshGrid::query(const TriangleMesh& mesh, const Vec3& p, double reach,
                            std::vector<std::uint32_t>& out,
                            std::vector<std::uint32_t>& scratch) const {
  if (!built() || !is_finite(p)) return 0;
  // A point of a triangle within reach of p lies in the cube around p and in
  // the triangle's box, hence in a cell the cube and the triangle share.
  const Vec3 lo = p - Vec3{reach, reach, reach}, hi = p + Vec3{reach, reach, reach};
  const Vec3 top = lo_ + Vec3{nx_ * cell_, ny_ * cell_, nz_ * cell_};
  if (hi.x < lo_.x || hi.y < lo_.y || hi.z < lo_.z || lo.x > top.x || lo.y > top.y || lo.z > top.z)
    return 0;
  const int x0 = coord(lo.x, lo_.x, nx_), x1 = coord(hi.x, lo_.x, nx_);
  const int y0 = coord(lo.y, lo_.y, ny_), y1 = coord(hi.y, lo_.y, ny_);
  const int z0 = coord(lo.z, lo_.z, nz_), z1 = coord(hi.z, lo_.z, nz_);
  scratch.clear();
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y) {
      const std::size_t row = std::size_t((z * ny_ + y) * nx_);
      scratch.insert(scratch.end(), tris_.begin() + start_[row + x0],
                     tris_.begin() + start_[row + x1 + 1]);
    }
  const std::size_t looked = scratch.size();
  std::sort(scratch.begin(), scratch.end());
  scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
  for (std::uint32_t t : scratch)
    if (mesh.closest(t, p).distance < reach) out.push_back(t);
  return looked;
}

std::size_t MeshGrid::memory_bytes() const {
  return (start_.capacity() + tris_.capacity()) * sizeof(std::uint32_t);
}

}  // namespace demix
