// MeshGrid: the triangles near a point, found from the cells around it.
#include "demix/geometry/mesh_grid.hpp"

#include <gtest/gtest.h>

#include "demix/core/rng.hpp"
#include "demix/geometry/mesh_solid.hpp"
#include "mesh_fixtures.hpp"

namespace demix {
namespace {

// The query returns exactly the triangles within reach (checked against
// every triangle), ascending, at random points above and beside a floor.
TEST(MeshGrid, FindsExactlyTheTrianglesWithinReach) {
  const TriangleMesh m = test::floor_grid(1.0, 30).mesh();
  const MeshGrid grid(m, 0.02);
  Rng rng(3);
  std::vector<std::uint32_t> got, scratch;
  for (int k = 0; k < 300; ++k) {
    const Vec3 p{rng.uniform(-0.05, 1.05), rng.uniform(-0.03, 0.03), rng.uniform(-0.05, 1.05)};
    const double reach = rng.uniform(0.001, 0.03);
    got.clear();
    grid.query(m, p, reach, got, scratch);
    std::vector<std::uint32_t> want;
    for (std::uint32_t t = 0; t < m.triangle_count(); ++t)
      if (m.closest(t, p).distance < reach) want.push_back(t);
    EXPECT_EQ(got, want) << "point " << k;
  }
}

// 10^5 triangles (a floor of 2 x 230 x 230, squares of 4.3 mm): a query
// for a sphere (reach 11 mm, cells of 2 cm) looks at the entries of at most
// 3 x 3 cells of about 60 triangles each, as many as for a mesh of the same
// triangles 25 times smaller, never at the whole mesh.
TEST(MeshGrid, QueryCostDoesNotGrowWithTheMesh) {
  const TriangleMesh big = test::floor_grid(1.0, 230).mesh();
  const TriangleMesh small = test::floor_grid(0.2, 46).mesh();
  ASSERT_GE(big.triangle_count(), 100000u);
  const MeshGrid gb(big, 0.02), gs(small, 0.02);
  std::vector<std::uint32_t> out, scratch;
  Rng rng(5);
  std::size_t worst_big = 0, worst_small = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 p{rng.uniform(0.02, 0.08), rng.uniform(0.0, 0.01), rng.uniform(0.02, 0.08)};
    out.clear();
    worst_big = std::max(worst_big, gb.query(big, p, 0.011, out, scratch));
    out.clear();
    worst_small = std::max(worst_small, gs.query(small, p, 0.011, out, scratch));
  }
  EXPECT_LT(worst_big, 9u * 70u);
  EXPECT_LE(worst_big, worst_small);
  // The grid's memory stays proportional to the mesh.
  EXPECT_LT(gb.memory_bytes(), 64 * big.triangle_count() * sizeof(std::uint32_t));
}

// Closure and the winding number: a box wound outward is a solid (inside 1,
// outside 0), wound inward a container; a floor is open.
TEST(MeshSolid, ClosureAndWindingNumber) {
  const TriangleMesh out = test::box({0, 0, 0}, {1, 2, 3}, 3, true).mesh();
  const TriangleMesh in = test::box({0, 0, 0}, {1, 2, 3}, 3, false).mesh();
  EXPECT_EQ(mesh_closure(out), MeshClosure::kSolid);
  EXPECT_EQ(mesh_closure(in), MeshClosure::kContainer);
  EXPECT_EQ(mesh_closure(test::floor_grid(1.0, 4).mesh()), MeshClosure::kOpen);
  EXPECT_NEAR(signed_volume(out), 6.0, 1e-12);
  EXPECT_NEAR(signed_volume(in), -6.0, 1e-12);
  EXPECT_NEAR(winding_number(out, {0.5, 1.0, 1.5}), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(out, {1.5, 1.0, 1.5}), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(in, {0.5, 0.1, 2.9}), -1.0, 1e-9);
}

}  // namespace
}  // namespace demix
