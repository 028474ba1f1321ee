#include "demix/geometry/mesh_contact.hpp"

#include <algorithm>
#include <cmath>

namespace demix {

namespace {

bool has_end(const TriangleMesh::Edge& e, std::uint32_t v) {
  return e.v[0] == v || e.v[1] == v;
}

/// u, a triangle of edge e, agrees that q (on e) is its closest point: it
/// reports e, or an end of e within the welding distance of q.
bool on_edge(const TriangleMesh& m, const MeshHit& u, std::uint32_t e, const Vec3& q) {
  if (u.feature == TriFeature::kEdge) return u.id == e;
  return u.feature == TriFeature::kVertex && has_end(m.edge(e), u.id) &&
         norm(u.point - q) <= m.weld_distance();
}

/// u, a triangle of vertex v, agrees that v is its closest point: it reports
/// v, or a point within the welding distance of v on an edge from v.
bool at_vertex(const TriangleMesh& m, const MeshHit& u, std::uint32_t v) {
  if (u.feature == TriFeature::kVertex) return u.id == v;
  return u.feature == TriFeature::kEdge && has_end(m.edge(u.id), v) &&
         norm(u.point - m.vertex(v)) <= m.weld_distance();
}

/// The contact a hit makes if it is a local minimum of the distance, with
/// its push; false if another triangle of its edge or vertex is nearer
/// (its closest point lies elsewhere), so that the point is not one.
///
/// In exact arithmetic a closest point q on an edge or a vertex is a local
/// minimum over the surface if and only if every triangle holding q has q
/// as its own closest point. Rounding may report, for a triangle whose
/// closest point is q, the feature next to q instead (the edge for a
/// vertex, the end for an edge, the face for either) at a point next to q:
/// accepting those within the welding distance as agreement keeps the true
/// contact whatever the rounding, and the copies it can make are merged
/// afterwards.
bool accept(const TriangleMesh& m, const MeshHit& h, const std::vector<MeshHit>& hits,
            const Vec3& c, double radius, MeshContact& out) {
  const auto hit_of = [&](std::uint32_t u) {
    const auto it =
        std::lower_bound(hits.begin(), hits.end(), u,
                         [](const MeshHit& x, std::uint32_t t) { return x.triangle < t; });
    return it != hits.end() && it->triangle == u ? *it : m.closest(u, c);
  };
  bool flat = true;
  std::uint32_t patch = m.patch_of(h.triangle);
  if (h.feature == TriFeature::kFace) {
    out.key = m.patch_key(patch);
  } else if (h.feature == TriFeature::kEdge) {
    for (std::uint32_t u : m.edge_triangles(h.id))
      if (!on_edge(m, hit_of(u), h.id, h.point)) return false;
    flat = m.edge(h.id).kind == EdgeKind::kFlat;
    out.key = m.edge_key(h.id);
  } else {
    for (std::uint32_t u : m.vertex_triangles(h.id))
      if (!at_vertex(m, hit_of(u), h.id)) return false;
    flat = m.vertex_kind(h.id) == VertexKind::kFlat;
    out.key = m.vertex_key(h.id);
  }
  double distance = h.distance;
  if (flat) {  // the patch's plane, the same wherever on the patch
    const TriangleMesh::Plane& pl = m.patch_plane(patch);
    const double s = dot(c - pl.point, pl.normal);
    distance = std::abs(s);
    out.normal = s < 0.0 ? -pl.normal : pl.normal;
    out.point = c - s * pl.normal;
  } else if (distance > 0.0) {
    out.normal = (c - h.point) * (1.0 / distance);
    out.point = h.point;
  } else {  // the centre on the edge or vertex itself: out along the face's normal
    out.normal = m.normal(h.triangle);
    out.point = h.point;
  }
  out.overlap = radius - distance;
  out.triangle = h.triangle;
  out.feature = h.feature;
  out.feature_id = h.id;
  return out.overlap > 0.0;
}

/// Of two contacts that are one, the one kept: the deeper; at equal depth a
/// vertex before an edge before a face, then the lower triangle.
bool better(const MeshContact& a, const MeshContact& b) {
  if (a.overlap != b.overlap) return a.overlap > b.overlap;
  if (a.feature != b.feature) return a.feature > b.feature;
  return a.triangle < b.triangle;
}

/// A contact on a smooth surface's side of the mesh: a face, a flat edge or
/// vertex, a smooth crease, or a vertex whose non-flat edges all are.
bool on_smooth_surface(const TriangleMesh& m, const MeshContact& c) {
  switch (c.feature) {
    case TriFeature::kFace:
      return true;
    case TriFeature::kEdge:
      return m.edge(c.feature_id).kind == EdgeKind::kFlat || m.smooth_crease(c.feature_id);
    case TriFeature::kVertex:
      break;
  }
  const std::uint32_t v = c.feature_id;
  if (m.vertex_kind(v) == VertexKind::kFlat) return true;
  if (m.vertex_kind(v) != VertexKind::kConcave) return false;
  for (std::uint32_t t : m.vertex_triangles(v))
    for (std::uint32_t e : m.triangle_edges(t))
      if (has_end(m.edge(e), v) && m.edge(e).kind != EdgeKind::kFlat && !m.smooth_crease(e))
        return false;
  return true;
}

}  // namespace

std::size_t mesh_contacts(const TriangleMesh& mesh, const Vec3& centre, double radius,
                          std::span<const std::uint32_t> candidates, std::vector<MeshContact>& out,
                          MeshContactScratch& scratch) {
  auto& hits = scratch.hits;
  auto& found = scratch.found;
  hits.clear();
  found.clear();
  for (std::uint32_t t : candidates)
    hits.push_back(mesh.closest(t, centre));
  std::sort(hits.begin(), hits.end(),
            [](const MeshHit& a, const MeshHit& b) { return a.triangle < b.triangle; });
  hits.erase(
      std::unique(hits.begin(), hits.end(),
                  [](const MeshHit& a, const MeshHit& b) { return a.triangle == b.triangle; }),
      hits.end());
  for (const MeshHit& h : hits) {
    MeshContact c;
    if (h.distance < radius && accept(mesh, h, hits, centre, radius, c)) found.push_back(c);
  }
  // One contact per key: the best of those found.
  std::sort(found.begin(), found.end(), [](const MeshContact& a, const MeshContact& b) {
    return a.key != b.key ? a.key < b.key : better(a, b);
  });
  found.erase(
      std::unique(found.begin(), found.end(),
                  [](const MeshContact& a, const MeshContact& b) { return a.key == b.key; }),
      found.end());
  const double weld = mesh.weld_distance();
  // Contacts at points within the welding distance of each other are one
  // point, which rounding showed to different triangles as different
  // features (a face at its border, the edge or vertex there): the best is
  // kept. (A contact dropped here has a zero overlap.)
  std::sort(found.begin(), found.end(), better);
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (!(found[i].overlap > 0.0)) continue;
    for (std::size_t j = i + 1; j < found.size(); ++j)
      if (norm(found[j].point - found[i].point) <= weld) found[j].overlap = 0.0;
  }
  // Contacts on the facets of one smooth surface whose normals differ by at
  // most its crease angle (the two faces of a drum's shallow crease) are one:
  // the deeper is kept.
  if (found.size() >= 2) {
    const double cos_smooth = std::cos(mesh.smooth_angle());
    for (std::size_t i = 0; i < found.size(); ++i) {
      if (!(found[i].overlap > 0.0) || !on_smooth_surface(mesh, found[i])) continue;
      const std::uint32_t surface = mesh.smooth_surface(mesh.patch_of(found[i].triangle));
      for (std::size_t j = i + 1; j < found.size(); ++j)
        if (found[j].overlap > 0.0 &&
            mesh.smooth_surface(mesh.patch_of(found[j].triangle)) == surface &&
            dot(found[i].normal, found[j].normal) >= cos_smooth &&
            on_smooth_surface(mesh, found[j]))
          found[j].overlap = 0.0;
    }
  }
  std::sort(found.begin(), found.end(),
            [](const MeshContact& a, const MeshContact& b) { return a.key < b.key; });
  std::size_t n = 0;
  for (const MeshContact& c : found)
    if (c.overlap > 0.0) out.push_back(c), ++n;
  return n;
}

std::vector<MeshContact> mesh_contacts(const TriangleMesh& mesh, const Vec3& centre, double radius,
                                       std::span<const std::uint32_t> candidates) {
  std::vector<MeshContact> out;
  MeshContactScratch scratch;
  mesh_contacts(mesh, centre, radius, candidates, out, scratch);
  return out;
}

}  // namespace demix
