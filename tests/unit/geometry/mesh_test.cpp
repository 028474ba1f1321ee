// Triangle meshes: welding, dropped triangles, edges and their kinds, flat
// patches, and the domain check.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "demix/core/error.hpp"
#include "demix/geometry/mesh.hpp"
#include "mesh_fixtures.hpp"

namespace demix {
namespace {

using test::Indexed;

TEST(Mesh, WeldsCornersWithinTheToleranceOnly) {
  // Two triangles of a unit square; the second repeats the shared corners
  // off by 1e-9 (within 1e-6 of the diagonal sqrt(2)) and one corner off by
  // 1e-3 (not within).
  TriangleSoup s;
  s.file = "square.stl";
  s.triangles = {{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                 {Vec3{1 + 1e-9, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1 - 1e-9, 0}}};
  MeshReport r;
  const TriangleMesh m = TriangleMesh::build(s, {}, &r);
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(r.welded_near, 2u);
  EXPECT_EQ(m.vertex(1), (Vec3{1, 0, 0}));  // the first corner seen is kept
  EXPECT_EQ(m.edge_count(), 5u);
  EXPECT_EQ(r.boundary_edges, 4u);

  s.triangles[1][0] = {1 + 1e-3, 0, 0};
  MeshReport r2;
  const TriangleMesh m2 = TriangleMesh::build(s, {}, &r2);
  EXPECT_EQ(m2.vertex_count(), 5u);
  EXPECT_EQ(r2.welded_near, 1u);
}

TEST(Mesh, DropsDegenerateAndRepeatedTrianglesNamingThem) {
  TriangleSoup s;
  s.file = "bad.stl";
  s.origin_is_line = true;
  s.triangles = {{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                 {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{2, 0, 0}},     // collinear
                 {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1e-9, 0}},  // welded onto (1, 0, 0)
                 {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 0}}};    // the first again
  s.origin = {2, 9, 16, 23};
  MeshReport r;
  const TriangleMesh m = TriangleMesh::build(s, {}, &r);
  EXPECT_EQ(m.triangle_count(), 1u);
  EXPECT_EQ(r.degenerate, 2u);
  EXPECT_EQ(r.duplicates, 1u);
  ASSERT_EQ(r.warnings.size(), 3u);
  EXPECT_EQ(r.warnings[0], "bad.stl:9: degenerate triangle (zero area) dropped");
  EXPECT_EQ(r.warnings[1], "bad.stl:16: degenerate triangle (zero area) dropped");
  EXPECT_EQ(r.warnings[2], "bad.stl:23: the same triangle as bad.stl:2, dropped");
  EXPECT_EQ(m.source(0), 2u);
}

TEST(Mesh, RefusesNonFiniteAndEmptyMeshes) {
  TriangleSoup s;
  s.file = "nan.stl";
  s.triangles = {{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}},
                 {Vec3{0, 0, 0}, Vec3{NAN, 0, 0}, Vec3{0, 1, 0}}};
  try {
    TriangleMesh::build(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.stl: triangle 2"), std::string::npos) << e.what();
  }
  s.triangles = {{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{2, 0, 0}}};
  EXPECT_THROW(TriangleMesh::build(s), InputError);  // nothing of non-zero area
  s.triangles.clear();
  EXPECT_THROW(TriangleMesh::build(s), InputError);
}

TEST(Mesh, FloorIsOneFlatPatchWithItsExactPlane) {
  const TriangleMesh m = test::floor_grid(0.08, 8).mesh();
  EXPECT_EQ(m.triangle_count(), 128u);
  EXPECT_EQ(m.patch_count(), 1u);
  EXPECT_EQ(m.patch_plane(0).normal, (Vec3{0, 1, 0}));
  EXPECT_EQ(m.patch_plane(0).point.y, 0.0);
  std::size_t six = 0;
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    const bool inner =
        m.vertex(v).x > 0 && m.vertex(v).x < 0.08 && m.vertex(v).z > 0 && m.vertex(v).z < 0.08;
    EXPECT_EQ(m.vertex_kind(v), inner ? VertexKind::kFlat : VertexKind::kBoundary);
    if (inner) {
      EXPECT_EQ(m.vertex_triangles(v).size(), 6u);
      EXPECT_EQ(m.vertex_key(v), m.patch_key(0));
      ++six;
    }
  }
  EXPECT_EQ(six, 49u);
  for (std::uint32_t e = 0; e < m.edge_count(); ++e) {
    const EdgeKind k = m.edge(e).kind;
    EXPECT_TRUE(k == EdgeKind::kFlat || k == EdgeKind::kBoundary) << edge_kind_name(k);
  }
}

TEST(Mesh, CubeEdgesAreConvexOutsideConcaveInside) {
  for (bool outward : {true, false}) {
    MeshReport r;
    const TriangleMesh m = test::box({0, 0, 0}, {0.1, 0.2, 0.3}, 2, outward).mesh({}, &r);
    EXPECT_EQ(m.vertex_count(), 26u);  // 8 corners, 12 x 1 on edges, 6 x 1 in faces
    EXPECT_EQ(m.patch_count(), 6u);
    EXPECT_EQ(r.boundary_edges, 0u);
    EXPECT_EQ(r.inconsistent_edges, 0u);
    std::size_t sharp = 0;
    for (std::uint32_t e = 0; e < m.edge_count(); ++e) {
      const auto& ed = m.edge(e);
      if (ed.kind == EdgeKind::kFlat) continue;
      ++sharp;
      EXPECT_EQ(ed.kind, outward ? EdgeKind::kConvex : EdgeKind::kConcave);
      EXPECT_NEAR(std::abs(ed.angle), std::numbers::pi / 2, 1e-12);
    }
    EXPECT_EQ(sharp, 24u);  // 12 cube edges, two grid edges each
    std::size_t corners = 0;
    for (std::uint32_t v = 0; v < m.vertex_count(); ++v)
      if (m.vertex_kind(v) != VertexKind::kFlat) {
        ++corners;
        EXPECT_EQ(m.vertex_kind(v), outward ? VertexKind::kConvex : VertexKind::kConcave);
      }
    EXPECT_EQ(corners, 20u);  // 8 corners and 12 edge midpoints
    // Each cube edge is one chain of two edges, with its midpoint.
    EXPECT_EQ(m.chain_count(), 12u);
    std::size_t chained = 0;
    for (std::uint32_t v = 0; v < m.vertex_count(); ++v)
      chained += m.vertex_chain(v) != TriangleMesh::kNone;
    EXPECT_EQ(chained, 12u);
  }
}

TEST(Mesh, StraightRimsAreChainsCornersAreNot) {
  const TriangleMesh m = test::floor_grid(0.08, 8).mesh();
  EXPECT_EQ(m.chain_count(), 4u);  // the four sides
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3& x = m.vertex(v);
    const bool corner = (x.x == 0 || x.x == 0.08) && (x.z == 0 || x.z == 0.08);
    const bool side = !corner && (x.x == 0 || x.x == 0.08 || x.z == 0 || x.z == 0.08);
    EXPECT_EQ(m.vertex_chain(v) != TriangleMesh::kNone, side);
  }
}

TEST(Mesh, FacetedCylinderIsNotOnePatch) {
  // A cylinder of 256 facets: neighbours turn by 2 pi / 256 = 0.0245 rad and
  // their far vertices leave the seed's plane by about 0.1 x 0.0245^2 = 6e-5
  // m, far beyond the flat distance 1e-7 x diagonal: every facet is a patch
  // and every edge between facets is convex.
  Indexed g;
  const int n = 256;
  const double R = 0.1, H = 0.05;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    g.add({R * std::cos(a), 0, R * std::sin(a)});
    g.add({R * std::cos(a), H, R * std::sin(a)});
  }
  for (int k = 0; k < n; ++k) {
    const std::uint32_t a = 2 * k, b = 2 * k + 1, c = 2 * ((k + 1) % n), d = c + 1;
    g.t.push_back({a, b, c});  // outward normals
    g.t.push_back({c, b, d});
  }
  const TriangleMesh m = g.mesh();
  EXPECT_EQ(m.patch_count(), std::size_t(n));
  // Vertical creases and rim edges: none collinear with the next.
  EXPECT_EQ(m.chain_count(), std::size_t(3 * n));
  for (std::uint32_t e = 0; e < m.edge_count(); ++e) {
    const auto& ed = m.edge(e);
    if (ed.kind == EdgeKind::kBoundary || ed.kind == EdgeKind::kFlat) continue;
    EXPECT_EQ(ed.kind, EdgeKind::kConvex);
    EXPECT_NEAR(ed.angle, 2 * std::numbers::pi / n, 1e-12);
  }
}

TEST(Mesh, FoldedSheetIsTwoPatchesAndWindingDoesNotMatterForFlatness) {
  // Two triangles on one plane, the second folded back over the first.
  Indexed fold;
  fold.v = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0.5, 0, 0.8}};
  fold.t = {{0, 2, 1}, {0, 1, 3}};
  EXPECT_EQ(fold.mesh().patch_count(), 2u);
  // A square whose two triangles wind in opposite senses: one plane.
  Indexed flip;
  flip.v = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};
  flip.t = {{0, 2, 1}, {0, 2, 3}};
  MeshReport r;
  const TriangleMesh m = flip.mesh({}, &r);
  EXPECT_EQ(m.patch_count(), 1u);
  EXPECT_EQ(r.inconsistent_edges, 1u);
}

TEST(Mesh, DomainCheckRefusesAMeshOutsideAndWarnsForOneStickingOut) {
  const TriangleMesh m = test::box({0.05, 0.05, 0.05}, {0.1, 0.1, 0.1}, 1).mesh();
  const Vec3 lo{0, 0, 0}, hi{0.2, 0.4, 0.2};
  EXPECT_EQ(require_in_domain(m, Pose{}, lo, hi, "bar.stl (body[0])"), "");
  Pose far;
  far.shift = {1.0, 0, 0};  // millimetres read as metres, say
  try {
    require_in_domain(m, far, lo, hi, "bar.stl (body[0])");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bar.stl (body[0]): the mesh lies outside the domain"),
              std::string::npos)
        << e.what();
  }
  Pose out;
  out.shift = {0.125, 0, 0};  // x in [0.175, 0.225]: 4 of 8 corners beyond x = 0.2
  const BoxCheck c = check_in_box(m, out, lo, hi);
  EXPECT_FALSE(c.disjoint);
  EXPECT_EQ(c.vertices_outside, 4u);
  EXPECT_NEAR(c.max_outside, 0.025, 1e-15);
  EXPECT_NE(require_in_domain(m, out, lo, hi, "bar.stl").find("4 of the mesh's 8 vertices"),
            std::string::npos);
}

}  // namespace
}  // namespace demix
