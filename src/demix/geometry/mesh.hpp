// Triangle meshes with topology: welded vertices, triangles, edges with their
// adjacent triangles, and flat patches (coplanar triangles joined by edges,
// which contacts treat as one plane). Every edge and vertex is classified as
// flat, convex, concave (a saddle for vertices), boundary or non-manifold.
//
// A mesh is stored once, in its body's frame; the body's pose places it.
// Everything here is pure: build once from a triangle soup, then query.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "demix/core/vec3.hpp"
#include "demix/geometry/pose.hpp"
#include "demix/geometry/triangle.hpp"

namespace demix {

/// Triangles as a file gives them: three corners each, with where each came
/// from (for messages).
struct TriangleSoup {
  std::string file;             ///< as messages name it
  bool origin_is_line = false;  ///< origin[k] is a line (text) or a triangle number (binary)
  std::vector<std::array<Vec3, 3>> triangles;  ///< m
  std::vector<std::uint32_t> origin;           ///< per triangle; empty: the triangle number, from 1

  /// "file:line" or "file: triangle n".
  std::string where(std::size_t k) const;
};

/// The default of MeshOptions::smooth_angle, rad: 30 degrees.
inline constexpr double kDefaultSmoothAngle = std::numbers::pi / 6.0;

struct MeshOptions {
  /// Corners closer than this times the bounding-box diagonal are one vertex.
  double weld_tolerance = 1e-6;
  /// Triangles whose vertices lie within this times the diagonal of a common
  /// plane, joined by edges, form one flat patch.
  double flat_tolerance = 1e-7;
  /// Concave creases whose faces turn by at most this (rad) are the facets
  /// of a smooth curved surface (a drum's wall): across them a sphere is
  /// pushed once, by the nearer face. 30 degrees, the feature angle of
  /// VTK's vtkFeatureEdges and vtkPolyDataNormals.
  double smooth_angle = kDefaultSmoothAngle;
};

/// What building a mesh found and did.
struct MeshReport {
  std::size_t triangles_read = 0;
  std::size_t degenerate = 0;   ///< dropped: zero area (after welding)
  std::size_t duplicates = 0;   ///< dropped: the same three vertices as an earlier triangle
  std::size_t vertices = 0;     ///< after welding
  std::size_t welded_near = 0;  ///< corners merged with a vertex they did not equal exactly
  std::size_t edges = 0, boundary_edges = 0, nonmanifold_edges = 0;
  std::size_t inconsistent_edges = 0;  ///< two triangles winding the edge the same way
  std::size_t patches = 0;
  std::size_t chains = 0;             ///< straight runs of non-flat edges (creases, rims)
  std::size_t smooth_creases = 0;     ///< concave edges within MeshOptions::smooth_angle
  std::size_t smooth_surfaces = 0;    ///< groups of patches joined by smooth creases, of 2 or more
  std::vector<std::string> warnings;  ///< one line each, naming the file
};

enum class EdgeKind : unsigned char { kFlat, kConvex, kConcave, kBoundary, kNonManifold };
enum class VertexKind : unsigned char {
  kFlat,
  kConvex,
  kConcave,
  kSaddle,
  kBoundary,
  kNonManifold
};
const char* edge_kind_name(EdgeKind k);
const char* vertex_kind_name(VertexKind k);

struct BoundingBox {
  Vec3 lo, hi;  ///< m
};

/// The closest point of one triangle of a mesh to a point.
struct MeshHit {
  std::uint32_t triangle = 0;
  TriFeature feature = TriFeature::kFace;
  std::uint32_t id = 0;  ///< the mesh's vertex, edge or (face) triangle number
  Vec3 point;            ///< m
  double distance = 0;   ///< from the point, m (face: to the triangle's plane)
};

class TriangleMesh {
 public:
  struct Edge {
    std::array<std::uint32_t, 2> v{};  ///< vertices, v[0] < v[1]
    EdgeKind kind = EdgeKind::kBoundary;
    /// The turn between the two faces' normals, rad: > 0 convex, < 0
    /// concave, 0 flat (boundary and non-manifold edges: 0).
    double angle = 0;
  };
  struct Plane {
    Vec3 point;   ///< m
    Vec3 normal;  ///< unit
  };

  TriangleMesh() = default;
  /// Welds the corners, drops zero-area and repeated triangles (counted and
  /// named in the report's warnings) and builds the topology. Throws
  /// InputError for a non-finite coordinate or a mesh with no triangle left.
  static TriangleMesh build(const TriangleSoup& soup, const MeshOptions& options = {},
                            MeshReport* report = nullptr);
  /// The same from vertices and index triples (tests, tools).
  static TriangleMesh from_indexed(const std::vector<Vec3>& vertices,
                                   const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                   const MeshOptions& options = {}, MeshReport* report = nullptr);

  std::size_t vertex_count() const { return vertices_.size(); }
  std::size_t triangle_count() const { return triangles_.size(); }
  std::size_t edge_count() const { return edges_.size(); }
  std::size_t patch_count() const { return planes_.size(); }

  const Vec3& vertex(std::uint32_t v) const { return vertices_[v]; }
  /// Vertex numbers, in the file's winding.
  const std::array<std::uint32_t, 3>& triangle(std::uint32_t t) const { return triangles_[t]; }
  /// Edge k of triangle t joins its vertices k and (k + 1) mod 3.
  const std::array<std::uint32_t, 3>& triangle_edges(std::uint32_t t) const {
    return tri_edges_[t];
  }
  /// Unit normal by the right-hand rule of the winding.
  const Vec3& normal(std::uint32_t t) const { return normals_[t]; }
  std::uint32_t patch_of(std::uint32_t t) const { return patch_[t]; }
  const Plane& patch_plane(std::uint32_t p) const { return planes_[p]; }
  const Edge& edge(std::uint32_t e) const { return edges_[e]; }
  /// Triangles holding edge e, ascending.
  std::span<const std::uint32_t> edge_triangles(std::uint32_t e) const {
    return {edge_tris_.data() + edge_start_[e], edge_start_[e + 1] - edge_start_[e]};
  }
  /// Triangles holding vertex v, ascending.
  std::span<const std::uint32_t> vertex_triangles(std::uint32_t v) const {
    return {vertex_tris_.data() + vertex_start_[v], vertex_start_[v + 1] - vertex_start_[v]};
  }
  VertexKind vertex_kind(std::uint32_t v) const { return vertex_kind_[v]; }
  const BoundingBox& bounds() const { return bounds_; }
  /// The welding distance, m.
  double weld_distance() const { return weld_; }
  /// Where triangle t came from, as the soup's where() said it.
  std::uint32_t source(std::uint32_t t) const { return source_[t]; }

  /// The closest point of triangle t to p (body frame).
  MeshHit closest(std::uint32_t t, const Vec3& p) const;

  // Contact regions: one number for each flat patch, each chain of edges and
  // each other vertex. A contact on a flat feature (a face, an edge between
  // two triangles of one patch, a vertex inside a patch) takes its patch's
  // number; one on a straight crease or rim (collinear non-flat edges between
  // the same patches, and the vertices between them) its chain's; so it
  // keeps its number while it moves along the region.
  std::uint32_t patch_key(std::uint32_t p) const { return p; }
  std::uint32_t edge_key(std::uint32_t e) const {
    return edges_[e].kind == EdgeKind::kFlat ? patch_[edge_tris_[edge_start_[e]]]
                                             : std::uint32_t(planes_.size()) + edge_chain_[e];
  }
  std::uint32_t vertex_key(std::uint32_t v) const {
    if (vertex_kind_[v] == VertexKind::kFlat) return patch_[vertex_tris_[vertex_start_[v]]];
    if (vertex_chain_[v] != kNone) return std::uint32_t(planes_.size()) + vertex_chain_[v];
    return std::uint32_t(planes_.size() + chains_) + v;
  }
  /// Keys are below this.
  std::size_t key_count() const { return planes_.size() + chains_ + vertices_.size(); }
  /// The chain of a non-flat edge (kNone for a flat one), and of a vertex
  /// between two edges of one chain (kNone otherwise).
  std::uint32_t edge_chain(std::uint32_t e) const { return edge_chain_[e]; }
  std::uint32_t vertex_chain(std::uint32_t v) const { return vertex_chain_[v]; }
  std::size_t chain_count() const { return chains_; }
  static constexpr std::uint32_t kNone = UINT32_MAX;

  // Smooth surfaces: the patches joined by smooth creases (concave edges
  // that turn by at most MeshOptions::smooth_angle), each numbered by its
  // lowest patch. Two contacts on one smooth surface whose normals differ by
  // at most that angle are one contact (mesh_contacts keeps the deeper).
  std::uint32_t smooth_surface(std::uint32_t patch) const { return surface_[patch]; }
  /// Edge e is a smooth crease.
  bool smooth_crease(std::uint32_t e) const {
    return edges_[e].kind == EdgeKind::kConcave && -edges_[e].angle <= smooth_angle_;
  }
  /// rad
  double smooth_angle() const { return smooth_angle_; }

 private:
  struct Builder;
  std::vector<Vec3> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_, tri_edges_;
  std::vector<Vec3> normals_;
  std::vector<std::uint32_t> patch_, source_;
  std::vector<Plane> planes_;
  std::vector<Edge> edges_;
  std::vector<std::uint32_t> edge_start_, edge_tris_, vertex_start_, vertex_tris_;
  std::vector<VertexKind> vertex_kind_;
  std::vector<std::uint32_t> edge_chain_, vertex_chain_;
  std::size_t chains_ = 0;
  std::vector<std::uint32_t> surface_;  ///< per patch
  double smooth_angle_ = 0;
  BoundingBox bounds_;
  double weld_ = 0;
};

/// How much of a mesh placed by `pose` lies outside the box [lo, hi].
struct BoxCheck {
  bool disjoint = false;  ///< no vertex inside, and the bounding boxes do not meet
  std::size_t vertices_outside = 0;
  double max_outside = 0;  ///< m
};
BoxCheck check_in_box(const TriangleMesh& mesh, const Pose& pose, const Vec3& lo, const Vec3& hi);

/// For the scenario set-up: throws InputError naming `what` (the file and
/// the body) if the mesh lies outside the domain [lo, hi]; returns a
/// warning (empty if none) if part of it does, by more than its welding
/// distance.
std::string require_in_domain(const TriangleMesh& mesh, const Pose& pose, const Vec3& lo,
                              const Vec3& hi, const std::string& what);

}  // namespace demix
