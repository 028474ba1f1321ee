// The wall part of a rebuild's rows: for each particle, the planes and
// rectangles within reach (radius + skin), then, for each mesh body, the
// triangles within reach (found through the mesh's grid in its body frame)
// and the contact regions they may touch the particle in.
#include <algorithm>

#include "demix/neighbor/neighbor_list.hpp"

namespace demix {

namespace {

/// The spring an old wall list holds for (old particle i, wall id el).
Vec3 old_wall_spring(const std::vector<std::uint32_t>& row_start,
                     const std::vector<std::uint32_t>& element, const std::vector<Vec3>& spring,
                     std::uint32_t i, std::uint32_t el) {
  for (std::uint32_t e = row_start[i]; e < row_start[i + 1]; ++e)
    if (element[e] == el) return spring[e];
  return Vec3{};
}

/// Distance from p to the segment [a, b].
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / norm2(ab), 0.0, 1.0);
  return norm(p - (a + t * ab));
}

/// The contact regions (TriangleMesh keys) in which the candidate triangles
/// may touch a sphere whose centre q is within `reach` of them: each one's
/// patch, and its edges and vertices within reach. A contact of
/// mesh_contacts is numbered by the feature of a candidate that holds its
/// point, which lies within reach: every contact has its entry. Ascending.
void regions_within(const TriangleMesh& m, const Vec3& q, double reach,
                    const std::vector<std::uint32_t>& candidates,
                    std::vector<std::uint32_t>& keys) {
  keys.clear();
  for (std::uint32_t t : candidates) {
    keys.push_back(m.patch_key(m.patch_of(t)));
    const auto& v = m.triangle(t);
    const auto& e = m.triangle_edges(t);
    for (int k = 0; k < 3; ++k) {
      if (norm(q - m.vertex(v[k])) < reach) keys.push_back(m.vertex_key(v[k]));
      if (segment_distance(q, m.vertex(v[k]), m.vertex(v[(k + 1) % 3])) < reach)
        keys.push_back(m.edge_key(e[k]));
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
}

}  // namespace

void NeighborSearch::bin_meshes(const WallSet& wall_set, double cell) {
  mesh_bins_.resize(wall_set.bodies().size());
  for (std::size_t b = 0; b < mesh_bins_.size(); ++b) {
    const TriangleMesh* m = wall_set.mesh(int(b));
    MeshBins& bins = mesh_bins_[b];
    if (!m) {
      bins = {};
      continue;
    }
    if (bins.mesh == m && bins.grid.requested_cell() == cell) continue;
    bins.mesh = m;
    bins.grid = MeshGrid(*m, cell);
  }
}

std::pair<std::uint32_t, std::uint32_t> NeighborSearch::list_wall_row(const Particles& p,
                                                                      const WallSet& wall_set,
                                                                      std::uint32_t i,
                                                                      WallRows& rows) const {
  const std::size_t ids0 = rows.ids.size(), tris0 = rows.triangles.size();
  const Vec3 x = p.x[i];
  const double reach = p.radius[i] + skin_;
  for (std::uint32_t el = 0; el < wall_set.size(); ++el)
    if (wall_set.closest(el, x).distance < reach) rows.ids.push_back(el);
  for (int b : wall_set.mesh_bodies()) {
    const TriangleMesh& m = *wall_set.mesh(b);
    const Vec3 q = wall_set.body_pose(b).to_body(x);
    rows.found.clear();
    mesh_bins_[std::size_t(b)].grid.query(m, q, reach, rows.found, rows.scratch);
    if (rows.found.empty()) continue;
    for (std::uint32_t t : rows.found)
      rows.triangles.push_back(wall_set.triangle_base(b) + t);
    regions_within(m, q, reach, rows.found, rows.keys);
    for (std::uint32_t key : rows.keys)
      rows.ids.push_back(wall_set.key_base(b) + key);
  }
  return {std::uint32_t(rows.ids.size() - ids0), std::uint32_t(rows.triangles.size() - tris0)};
}

void NeighborSearch::fill_wall_rows(const Particles& p, bool carry, std::uint32_t b,
                                    std::uint32_t e, const WallRows& rows) {
  std::copy(rows.ids.begin(), rows.ids.end(), walls.element.begin() + walls.row_start[b]);
  std::copy(rows.triangles.begin(), rows.triangles.end(),
            walls.mesh_triangle.begin() + walls.mesh_start[b]);
  for (std::uint32_t i = b; i < e; ++i)
    for (std::uint32_t k = walls.row_start[i]; k < walls.row_start[i + 1]; ++k)
      walls.spring[k] = share_  ? share_->wall_spring(p.id[i], walls.element[k])
                        : carry ? old_wall_spring(old_.wall_row, old_.element, old_.wall_spring,
                                                  order_[i], walls.element[k])
                                : Vec3{};
}

}  // namespace demix
