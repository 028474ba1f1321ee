// Contacts of a sphere with one triangle-mesh body: which of the candidate
// triangles' closest points push the sphere, with what normal and overlap,
// under which contact number. The rule and its reasons are in docs/meshes.md.
//
// In short: a sphere is pushed at every point of the surface where its
// centre's distance to the surface is a local minimum, inside the sphere.
// A triangle's closest point on its face always is one. On an edge it is
// one only if every triangle of that edge has its closest point on the edge
// (or an end of it); at a vertex only if every triangle of the vertex has
// its closest point there (or on an edge from it). One point found by
// several triangles is one contact. A flat patch (coplanar triangles) is one
// plane: every contact on it is pushed by the patch's plane and numbered by
// the patch, so that it keeps its number across the patch's internal edges.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "demix/geometry/mesh.hpp"

namespace demix {

struct MeshContact {
  Vec3 point;                  ///< on the surface, body frame, m
  Vec3 normal;                 ///< unit, from the surface towards the centre
  double overlap = 0;          ///< radius - distance, m (> 0)
  std::uint32_t key = 0;       ///< contact region: TriangleMesh::patch_key / edge_key / vertex_key
  std::uint32_t triangle = 0;  ///< a triangle holding the point
  TriFeature feature = TriFeature::kFace;  ///< of the closest point that made the contact
  std::uint32_t feature_id = 0;            ///< its vertex, edge or triangle number
};

/// Buffers of mesh_contacts, kept between calls so that it does not allocate.
struct MeshContactScratch {
  std::vector<MeshHit> hits;
  std::vector<MeshContact> found;
};

/// The contacts of the sphere (centre, radius), body frame, with the mesh,
/// from the candidate triangles (any order; every triangle within the radius
/// of the centre must be among them, as a neighbour list within radius +
/// skin gives). Appends them to `out` in ascending key order and returns
/// how many. The result does not depend on the candidates' order.
std::size_t mesh_contacts(const TriangleMesh& mesh, const Vec3& centre, double radius,
                          std::span<const std::uint32_t> candidates, std::vector<MeshContact>& out,
                          MeshContactScratch& scratch);

/// The same with temporary buffers, returning the contacts (tests, tools).
std::vector<MeshContact> mesh_contacts(const TriangleMesh& mesh, const Vec3& centre, double radius,
                                       std::span<const std::uint32_t> candidates);

}  // namespace demix
