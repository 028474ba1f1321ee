// The contact rule for meshes: one push per contact region. A flat,
// finely triangulated floor pushes exactly as the analytic plane wherever
// the sphere is (face, internal edge, vertex of six triangles), under one
// contact number; a concave crease pushes once per face; a convex edge or
// corner once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "demix/core/rng.hpp"
#include "demix/geometry/mesh_contact.hpp"
#include "demix/geometry/pose.hpp"
#include "demix/geometry/rectangle.hpp"
#include "mesh_fixtures.hpp"

namespace demix {
namespace {

constexpr double kR = 0.005;     // sphere radius, m
constexpr double kSkin = 0.001;  // the neighbour list's reach beyond the radius, m

std::vector<MeshContact> contacts(const TriangleMesh& m, const Vec3& c) {
  return mesh_contacts(m, c, kR, test::near(m, c, kR + kSkin));
}

// Positions over the 8 x 8 floor of 1 cm squares: on faces, on the grid's
// edges, on its diagonals, on vertices shared by six triangles, and at
// random.
std::vector<Vec3> floor_positions(double y) {
  std::vector<Vec3> p = {
      {0.0433, y, 0.0217},  // inside a triangle
      {0.04, y, 0.0237},    // on a grid line x = 0.04
      {0.0433, y, 0.03},    // on a grid line z = 0.03
      {0.045, y, 0.035},    // on a diagonal
      {0.04, y, 0.03},      // a vertex of six triangles
      {0.02, y, 0.06},      // another
  };
  Rng rng(11);
  for (int k = 0; k < 200; ++k)
    p.push_back({rng.uniform(0.01, 0.07), y, rng.uniform(0.01, 0.07)});
  return p;
}

TEST(MeshContact, FlatFloorPushesOnceExactlyAsThePlane) {
  const TriangleMesh m = test::floor_grid(0.08, 8).mesh();
  const Plane plane{{0, 0, 0}, {0, 1, 0}};
  for (double y : {0.004, 0.0049, 0.001}) {
    for (const Vec3& c : floor_positions(y)) {
      const auto found = contacts(m, c);
      ASSERT_EQ(found.size(), 1u) << c.x << " " << c.z;
      // The analytic plane's push, as the wall code computes it.
      const double distance = dot(c - plane.point, plane.normal);
      EXPECT_EQ(found[0].normal, plane.normal);
      EXPECT_EQ(found[0].overlap, kR - distance);
      EXPECT_EQ(found[0].key, m.patch_key(0));
    }
  }
  // From below, the floor pushes down (a mesh is two-sided).
  const auto below = contacts(m, {0.04, -0.003, 0.03});
  ASSERT_EQ(below.size(), 1u);
  EXPECT_EQ(below[0].normal, (Vec3{0, -1, 0}));
  EXPECT_EQ(below[0].overlap, kR - 0.003);
}

TEST(MeshContact, TiltedFloorPushesOnceAsItsPlaneToRoundOff) {
  // The same floor turned by 0.3 rad about (1, 2, 2)/3 and moved: its plane
  // holds the turned origin and normal. Coordinates are below 0.2 m (ulp
  // 2.8e-17 m); a distance sums a few dozen such roundings: 1e-15 m, and
  // 1e-15 for the components of the unit normal.
  const Mat3 R = Mat3::rotation(Vec3{1, 2, 2} * (1.0 / 3.0), 0.3);
  const Vec3 shift{0.05, 0.02, 0.01};
  test::Indexed g = test::floor_grid(0.08, 8);
  for (Vec3& v : g.v)
    v = R * v + shift;
  const TriangleMesh m = g.mesh();
  ASSERT_EQ(m.patch_count(), 1u);
  const Plane plane{shift, R * Vec3{0, 1, 0}};
  std::uint32_t key = UINT32_MAX;
  for (const Vec3& local : floor_positions(0.004)) {
    const Vec3 c = R * local + shift;
    const auto found = contacts(m, c);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_NEAR(norm(found[0].normal - plane.normal), 0.0, 1e-15);
    EXPECT_NEAR(found[0].overlap, kR - dot(c - plane.point, plane.normal), 1e-15);
    if (key == UINT32_MAX) key = found[0].key;
    EXPECT_EQ(found[0].key, key);  // one contact number all over the floor
  }
}

TEST(MeshContact, ConcaveCreasePushesOncePerFace) {
  // Floor y = 0 (x in [0, 0.04]) and wall x = 0 (y in [0, 0.04]), both
  // 4 x 4 grids, normals into the corner's free space.
  test::Indexed g;
  test::add_grid(g, {0, 0, 0}, {0, 0, 0.04}, {0.04, 0, 0}, 4, 4);  // normal +y
  test::add_grid(g, {0, 0, 0}, {0, 0.04, 0}, {0, 0, 0.04}, 4, 4);  // normal +x
  const TriangleMesh m = g.mesh();
  ASSERT_EQ(m.patch_count(), 2u);
  std::size_t concave = 0;
  for (std::uint32_t e = 0; e < m.edge_count(); ++e)
    concave += m.edge(e).kind == EdgeKind::kConcave;
  EXPECT_EQ(concave, 4u);
  for (double z : {0.015, 0.02, 0.01 + 1e-3}) {  // beside a crease vertex, on it, near it
    const Vec3 c{0.0046, 0.0043, z};
    auto found = contacts(m, c);
    ASSERT_EQ(found.size(), 2u) << z;
    std::sort(found.begin(), found.end(),
              [](const MeshContact& a, const MeshContact& b) { return a.normal.x > b.normal.x; });
    EXPECT_EQ(found[0].normal, (Vec3{1, 0, 0}));
    EXPECT_EQ(found[0].overlap, kR - 0.0046);
    EXPECT_EQ(found[1].normal, (Vec3{0, 1, 0}));
    EXPECT_EQ(found[1].overlap, kR - 0.0043);
  }
  // Inside a box's corner, three faces push.
  const TriangleMesh inside = test::box({0, 0, 0}, {0.04, 0.04, 0.04}, 3, false).mesh();
  EXPECT_EQ(contacts(inside, {0.004, 0.0045, 0.0048}).size(), 3u);
}

TEST(MeshContact, ShallowCreaseOfACurvedWallPushesOnceByTheNearerFace) {
  // A drum's wall of 64 facets (radius 0.1 m, axis z through the origin):
  // its creases turn by 5.6 degrees, within the default smooth angle, so the
  // whole wall is one smooth surface. A sphere near a crease overlaps both
  // facets' planes; it is pushed once, by the nearer, as by the wall it
  // stands for. With a smooth angle of 0 each facet pushes, as at any
  // concave crease (the drum's end, ConcaveCreasePushesOncePerFace).
  constexpr int kFacets = 64;
  constexpr double kPi = 3.14159265358979323846, kWall = 0.1;
  MeshReport report;
  const TriangleMesh m = test::tube(0.0, 0.0, kWall, 0.0, 0.05, kFacets).mesh({}, &report);
  ASSERT_EQ(m.patch_count(), std::size_t(kFacets));
  EXPECT_EQ(report.smooth_creases, std::size_t(kFacets));
  EXPECT_EQ(report.smooth_surfaces, 1u);
  for (std::uint32_t p = 0; p < m.patch_count(); ++p)
    EXPECT_EQ(m.smooth_surface(p), 0u);
  MeshOptions every_face;
  every_face.smooth_angle = 0.0;
  const TriangleMesh faceted = test::tube(0.0, 0.0, kWall, 0.0, 0.05, kFacets).mesh(every_face);
  // The crease between the facets centred at -pi/2 (the bottom) and -pi/2 +
  // 2 pi / 64; the inward normals of the two facets.
  const double crease = -0.5 * kPi + kPi / kFacets, half = kPi / kFacets;
  const Vec3 n_bottom{0, 1, 0};
  const Vec3 n_next{-std::sin(2 * half), std::cos(2 * half), 0};
  const double apothem = kWall * std::cos(half);
  const double h = 1e-4;  // each facet's overlap on the bisector, m
  const double d = kWall - (kR - h) / std::cos(half);
  for (double turn : {-2e-4, -1e-6, 1e-6, 2e-4}) {  // rad from the bisector
    const double a = crease + turn;
    const Vec3 c{d * std::cos(a), d * std::sin(a), 0.025};
    // Each facet's plane is at distance apothem from the axis.
    const double h_bottom = kR - (apothem - dot(c, -1.0 * n_bottom));
    const double h_next = kR - (apothem - dot(c, -1.0 * n_next));
    ASSERT_GT(h_bottom, 0.0);
    ASSERT_GT(h_next, 0.0);
    const auto all = mesh_contacts(faceted, c, kR, test::near(faceted, c, kR + kSkin));
    ASSERT_EQ(all.size(), 2u) << turn;
    const auto found = contacts(m, c);
    ASSERT_EQ(found.size(), 1u) << turn;
    const bool bottom = turn < 0.0;  // nearer the bottom facet
    EXPECT_NEAR(found[0].overlap, bottom ? h_bottom : h_next, 1e-15);
    EXPECT_EQ(found[0].overlap, std::max(all[0].overlap, all[1].overlap));
    const Vec3 n = bottom ? n_bottom : n_next;
    EXPECT_LT(norm(found[0].normal - n), 1e-14) << turn;
    EXPECT_EQ(found[0].feature, TriFeature::kFace);
  }
  // Far from a crease the facet alone touches, with or without the rule.
  const Vec3 mid{0.0, -(apothem - kR + h), 0.025};
  ASSERT_EQ(contacts(m, mid).size(), 1u);
  EXPECT_EQ(contacts(m, mid)[0].overlap,
            mesh_contacts(faceted, mid, kR, test::all_triangles(faceted))[0].overlap);
}

TEST(MeshContact, ShallowCreasesOfATightCurveStillPushWhereTheNormalsDisagree) {
  // A tube of 16 facets (creases of 22.5 degrees, one smooth surface) barely
  // wider than the sphere, which sits low in it and overlaps the bottom
  // facet and its neighbours out to 45 degrees. The facets within the smooth
  // angle of the deepest contact (the bottom's) are its region and push
  // once; those beyond it (+-45 degrees) push too, as separate contacts.
  const double R = 0.0062;
  const TriangleMesh m = test::tube(0.0, 0.0, R, -0.01, 0.01, 16).mesh();
  const Vec3 c{0.0, -0.0016, 0.0};
  const auto found = contacts(m, c);
  ASSERT_EQ(found.size(), 3u);
  std::vector<double> angles;
  for (const MeshContact& f : found)
    angles.push_back(std::atan2(f.normal.x, f.normal.y));
  std::sort(angles.begin(), angles.end());
  const double q = 0.25 * 3.14159265358979323846;
  EXPECT_NEAR(angles[0], -q, 1e-12);
  EXPECT_NEAR(angles[1], 0.0, 1e-12);
  EXPECT_NEAR(angles[2], q, 1e-12);
  MeshOptions every_face;
  every_face.smooth_angle = 0.0;
  const TriangleMesh faceted = test::tube(0.0, 0.0, R, -0.01, 0.01, 16).mesh(every_face);
  EXPECT_EQ(mesh_contacts(faceted, c, kR, test::all_triangles(faceted)).size(), 5u);
}

TEST(MeshContact, ConvexEdgeAndCornerPushOnce) {
  // The box [0, 0.04]^3 in 3 x 3 grids: its corner (0.04, 0.04, 0.04), its
  // edges, faces. Beyond an edge or corner the push is from the closest
  // point, along centre - point.
  const TriangleMesh m = test::box({0, 0, 0}, {0.04, 0.04, 0.04}, 3).mesh();
  struct Case {
    Vec3 c, q;  // centre, closest point of the box
  };
  const double d = 0.0025;
  const double g = 0.04 / 3;  // a grid vertex on the box's edges
  const Case cases[] = {
      {{0.04 + d, 0.04 + d, 0.02}, {0.04, 0.04, 0.02}},                  // mid-edge
      {{0.04 + d, 0.04 + d, g}, {0.04, 0.04, g}},                        // an edge's grid vertex
      {{0.04 + d, 0.04 + 0.5 * d, 0.04 + 0.7 * d}, {0.04, 0.04, 0.04}},  // the corner
      {{0.04 + 0.8 * d, 0.039, 0.02}, {0.04, 0.039, 0.02}},  // the side face, near the edge
      {{0.04 + d, 0.04 + d, 0.04 + 1.2 * d}, {0.04, 0.04, 0.04}},
      // Beyond the corner's faces but nearer an edge: the corner's other
      // triangles find the corner, the edge's find the edge; the edge pushes.
      {{0.04 + d, 0.04 + d, 0.04 - 0.0005}, {0.04, 0.04, 0.04 - 0.0005}},
  };
  for (const Case& k : cases) {
    const auto found = contacts(m, k.c);
    ASSERT_EQ(found.size(), 1u) << k.c.x << " " << k.c.y << " " << k.c.z;
    const double dist = norm(k.c - k.q);
    // Coordinates of 0.04 m carry 7e-18 m of rounding: a few of them.
    EXPECT_NEAR(found[0].overlap, kR - dist, 1e-16);
    EXPECT_NEAR(norm(found[0].normal - (k.c - k.q) * (1 / dist)), 0.0, 1e-13);
    EXPECT_NEAR(norm(found[0].point - k.q), 0.0, 1e-16);
  }
}

TEST(MeshContact, NumberFollowsTheRegion) {
  // Sliding across the top of the box: one number on the top face, another
  // on the edge, another on the side.
  const TriangleMesh m = test::box({0, 0, 0}, {0.04, 0.04, 0.04}, 3).mesh();
  const auto key_at = [&](const Vec3& c) {
    const auto f = contacts(m, c);
    EXPECT_EQ(f.size(), 1u);
    return f.empty() ? UINT32_MAX : f[0].key;
  };
  const std::uint32_t top = key_at({0.005, 0.044, 0.02});
  for (double x = 0.005; x < 0.04; x += 0.0011)
    EXPECT_EQ(key_at({x, 0.044, 0.02 + 0.1 * x}), top);
  const std::uint32_t edge = key_at({0.042, 0.042, 0.02});
  // Along the box's edge, across the grid's vertices on it: one number.
  for (double z = 0.005; z < 0.035; z += 0.0013)
    EXPECT_EQ(key_at({0.042, 0.0425, z}), edge);
  const std::uint32_t side = key_at({0.044, 0.02, 0.02});
  EXPECT_NE(edge, top);
  EXPECT_NE(edge, side);
  EXPECT_NE(side, top);
}

TEST(MeshContact, DoesNotDependOnTheCandidatesOrder) {
  const TriangleMesh m = test::box({0, 0, 0}, {0.04, 0.04, 0.04}, 3).mesh();
  Rng rng(5);
  for (int k = 0; k < 100; ++k) {
    const Vec3 c{rng.uniform(-0.006, 0.046), rng.uniform(-0.006, 0.046), 0.044};
    std::vector<std::uint32_t> cand = test::near(m, c, kR + kSkin);
    const auto a = mesh_contacts(m, c, kR, cand);
    std::reverse(cand.begin(), cand.end());
    cand.push_back(cand.empty() ? 0 : cand[0]);  // a repeated candidate too
    const auto b = mesh_contacts(m, c, kR, cand);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].key, b[i].key);
      EXPECT_EQ(a[i].overlap, b[i].overlap);
      EXPECT_EQ(a[i].normal, b[i].normal);
    }
  }
}

}  // namespace
}  // namespace demix

namespace demix {
namespace {

/// A turned and moved box in 4 x 4 grids: a closed convex mesh whose
/// coordinates are not exact, so that closest points on edges and vertices
/// meet rounding.
TriangleMesh turned_box() {
  test::Indexed g = test::box({-0.02, -0.015, -0.01}, {0.02, 0.015, 0.01}, 4);
  const Mat3 R = Mat3::rotation(Vec3{0.36, 0.48, 0.8}, 0.9);
  for (Vec3& v : g.v)
    v = R * v + Vec3{0.1, 0.07, 0.05};
  return g.mesh();
}

/// The same box seen from inside (normals inward).
TriangleMesh turned_box_inside() {
  test::Indexed g = test::box({-0.02, -0.015, -0.01}, {0.02, 0.015, 0.01}, 4, false);
  const Mat3 R = Mat3::rotation(Vec3{0.36, 0.48, 0.8}, 0.9);
  for (Vec3& v : g.v)
    v = R * v + Vec3{0.1, 0.07, 0.05};
  return g.mesh();
}

/// Distance from c to the convex solid the mesh bounds (0 inside), and the
/// closest point: the least over the triangles.
double exact_distance(const TriangleMesh& m, const Vec3& c, Vec3& q) {
  double best = INFINITY, outside = -INFINITY;
  for (std::uint32_t t = 0; t < m.triangle_count(); ++t) {
    const auto& tr = m.triangle(t);
    const TriangleClosest k =
        closest_on_triangle(c, m.vertex(tr[0]), m.vertex(tr[1]), m.vertex(tr[2]));
    if (norm(c - k.point) < best) best = norm(c - k.point), q = k.point;
    outside = std::max(outside, dot(c - m.vertex(tr[0]), m.normal(t)));
  }
  return outside > 0 ? best : 0.0;
}

TEST(MeshContact, ConvexBodyPushesOnceAtItsClosestPoint) {
  // Outside a convex body the distance has one minimum: every sphere
  // touching it gets exactly one push, at the closest point, by r - d.
  // Numbers of size 0.1 m carry 1.4e-17 m of rounding: 1e-15 m on the
  // overlap and the point (a plane push differs from the triangle's own
  // plane by the patch's fit), 1e-12 on the normal (a rounding of 1e-17 m
  // over a distance of 1e-5 m or more).
  const TriangleMesh m = turned_box();
  Rng rng(3);
  int tested = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 c{rng.uniform(0.07, 0.13), rng.uniform(0.04, 0.10), rng.uniform(0.02, 0.08)};
    Vec3 q;
    const double d = exact_distance(m, c, q);
    if (!(d > 1e-5 && d < kR)) continue;
    ++tested;
    const auto found = contacts(m, c);
    ASSERT_EQ(found.size(), 1u) << c.x << " " << c.y << " " << c.z;
    EXPECT_NEAR(found[0].overlap, kR - d, 1e-15);
    EXPECT_NEAR(norm(found[0].point - q), 0.0, 1e-15);
    EXPECT_NEAR(norm(found[0].normal - (c - q) * (1 / d)), 0.0, 1e-12);
  }
  EXPECT_GT(tested, 500);
}

TEST(MeshContact, InsideABoxEveryNearFacePushes) {
  // Inside a box the local minima are the feet on the faces: every face
  // nearer than r pushes once, by r minus its distance (1e-15 m as above).
  const TriangleMesh m = turned_box_inside();
  ASSERT_EQ(m.patch_count(), 6u);
  Rng rng(9);
  int corners = 0;
  for (int k = 0; k < 3000; ++k) {
    // Uniform in the box's own frame, turned into the world.
    const Vec3 local{rng.uniform(-0.0199, 0.0199), rng.uniform(-0.0149, 0.0149),
                     rng.uniform(-0.0099, 0.0099)};
    const Vec3 c = Mat3::rotation(Vec3{0.36, 0.48, 0.8}, 0.9) * local + Vec3{0.1, 0.07, 0.05};
    std::vector<double> want;
    for (std::uint32_t p = 0; p < 6; ++p) {
      const auto& pl = m.patch_plane(p);
      const double d = std::abs(dot(c - pl.point, pl.normal));
      if (d < kR) want.push_back(kR - d);
    }
    auto found = contacts(m, c);
    ASSERT_EQ(found.size(), want.size());
    std::vector<double> got;
    for (const auto& f : found)
      got.push_back(f.overlap);
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    for (std::size_t i = 0; i < got.size(); ++i)
      EXPECT_NEAR(got[i], want[i], 1e-15);
    corners += want.size() == 3;
  }
  EXPECT_GT(corners, 10);  // some centres near a corner, pushed by three faces
}

TEST(MeshContact, ConvexBodyPushesOnceOnTheBordersOfRegions) {
  // Centres placed exactly where regions meet: above every vertex along
  // each of its faces' normals, along the sum of two faces' normals, along
  // the sum of all (all of them in the vertex's normal cone, the first two
  // on its border with a face's or an edge's region), and above every
  // edge's midpoint along its faces' normals. Rounding decides which
  // triangle reports what; the push must be one, of depth r - 0.6 r, at the
  // vertex or on the edge.
  const TriangleMesh m = turned_box();
  int tested = 0;
  const auto check = [&](const Vec3& base, const Vec3& dir) {
    const Vec3 c = base + dir * (0.6 * kR / norm(dir));
    const auto found = contacts(m, c);
    ASSERT_EQ(found.size(), 1u) << c.x << " " << c.y << " " << c.z;
    EXPECT_NEAR(found[0].overlap, 0.4 * kR, 1e-15);
    EXPECT_NEAR(norm(found[0].point - base), 0.0, 1e-15);
    ++tested;
  };
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    std::vector<Vec3> normals;  // one per patch of the fan
    for (std::uint32_t t : m.vertex_triangles(v)) {
      const Vec3 n = m.patch_plane(m.patch_of(t)).normal;
      if (std::none_of(normals.begin(), normals.end(), [&](const Vec3& x) { return x == n; }))
        normals.push_back(n);
    }
    Vec3 all;
    for (std::size_t i = 0; i < normals.size(); ++i) {
      check(m.vertex(v), normals[i]);
      for (std::size_t j = i + 1; j < normals.size(); ++j)
        check(m.vertex(v), normals[i] + normals[j]);
      all += normals[i];
    }
    check(m.vertex(v), all);
  }
  for (std::uint32_t e = 0; e < m.edge_count(); ++e) {
    const Vec3 mid = (m.vertex(m.edge(e).v[0]) + m.vertex(m.edge(e).v[1])) * 0.5;
    for (std::uint32_t t : m.edge_triangles(e))
      check(mid, m.normal(t));
  }
  // 54 face vertices x 2, 36 edge vertices x 4, 8 corners x 7, 288 edges x 2.
  EXPECT_EQ(tested, 884);
}

}  // namespace
}  // namespace demix
