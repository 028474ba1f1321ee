// The triangles of a mesh binned once into a uniform grid of cubic cells in
// the body frame, so that the triangles near a point are found by looking at
// the few cells around it, not at every triangle: the neighbour search of
// mesh bodies and the random placement query it with a particle centre
// mapped into the body frame (Pose::to_body).
#pragma once

#include <cstdint>
#include <vector>

#include "demix/geometry/mesh.hpp"

namespace demix {

class MeshGrid {
 public:
  MeshGrid() = default;
  /// Cells of at least `cell` (m) over the mesh's bounding box; larger if
  /// the box would need more than 8 cells per triangle (plus 4096), so that
  /// the grid's memory stays proportional to the mesh.
  MeshGrid(const TriangleMesh& mesh, double cell);

  /// The triangles whose closest point to p (body frame) is nearer than
  /// `reach` (m), appended to `out` in ascending order. `scratch` is a buffer
  /// kept by the caller (no allocation once warm). Returns how many
  /// triangle entries of the cells were looked at: the query's cost, which
  /// depends on the cells around p, not on the size of the mesh.
  std::size_t query(const TriangleMesh& mesh, const Vec3& p, double reach,
                    std::vector<std::uint32_t>& out, std::vector<std::uint32_t>& scratch) const;

  bool built() const { return !start_.empty(); }
  double cell() const { return cell_; }
  std::size_t cells() const { return std::size_t(nx_) * ny_ * nz_; }
  /// The cell size asked for when the grid was made (cell() may be larger).
  double requested_cell() const { return requested_; }
  std::size_t memory_bytes() const;

 private:
  int coord(double v, double lo, int n) const;

  Vec3 lo_;
  double cell_ = 0, inv_cell_ = 0, requested_ = 0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<std::uint32_t> start_;  ///< cells + 1 offsets into tris_
  std::vector<std::uint32_t> tris_;   ///< ascending within a cell
};

}  // namespace demix
