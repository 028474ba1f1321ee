// STL reading: ASCII and binary give the same mesh, in metres with scale
// and offset; every bad file is an InputError naming the file and the line
// (ASCII) or the triangle (binary).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "demix/core/error.hpp"
#include "demix/io/stl.hpp"

namespace demix {
namespace {

const std::string kData = std::string(DEMIX_TEST_DATA) + "/meshes/";

/// The message of the InputError that f throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string facet(const char* a, const char* b, const char* c) {
  return std::string("facet normal 0 0 1\n outer loop\n  vertex ") + a + "\n  vertex " + b +
         "\n  vertex " + c + "\n endloop\nendfacet\n";
}

/// A binary STL of n copies of one triangle, with `header` in front.
std::string binary(std::uint32_t n, const float (&v)[9], const std::string& header = "bin") {
  std::string s = header;
  s.resize(80, ' ');
  s.append(reinterpret_cast<const char*>(&n), 4);  // the tests run on little-endian machines
  for (std::uint32_t k = 0; k < n; ++k) {
    const float normal[3] = {0, 0, 1};
    s.append(reinterpret_cast<const char*>(normal), 12);
    s.append(reinterpret_cast<const char*>(v), 36);
    s.append(2, '\0');
  }
  return s;
}

TEST(Stl, AsciiAndBinaryCubesAreTheSameMeshInMetres) {
  const StlOptions mm{0.001, {0.05, 0.0, 0.1}};
  const LoadedMesh a = load_stl_mesh(kData + "cube_ascii.stl", mm);
  const LoadedMesh b = load_stl_mesh(kData + "cube_binary.stl", mm);
  EXPECT_FALSE(a.binary);
  EXPECT_TRUE(b.binary);  // even though its header begins with "solid"
  for (const LoadedMesh* l : {&a, &b}) {
    EXPECT_EQ(l->mesh.triangle_count(), 12u);
    EXPECT_EQ(l->mesh.vertex_count(), 8u);
    EXPECT_EQ(l->report.boundary_edges, 0u);
    EXPECT_EQ(l->report.inconsistent_edges, 0u);
    EXPECT_EQ(l->mesh.patch_count(), 6u);
    EXPECT_TRUE(l->report.warnings.empty());
    EXPECT_EQ(l->mesh.bounds().lo, (Vec3{0.05, 0.0, 0.1}));
    EXPECT_NEAR(norm(l->mesh.bounds().hi - Vec3{0.06, 0.01, 0.11}), 0.0,
                1e-17);  // 10 x 0.001 + offset
  }
  for (std::uint32_t v = 0; v < 8; ++v)
    EXPECT_EQ(a.mesh.vertex(v), b.mesh.vertex(v));  // small integers: exact in float too
  for (std::uint32_t e = 0; e < a.mesh.edge_count(); ++e) {
    const EdgeKind k = a.mesh.edge(e).kind;
    EXPECT_TRUE(k == EdgeKind::kFlat || k == EdgeKind::kConvex) << edge_kind_name(k);
  }
  // Where each triangle came from: the ASCII facet's line, the binary number.
  EXPECT_EQ(a.mesh.source(0), 2u);
  EXPECT_EQ(a.mesh.source(1), 9u);
  EXPECT_EQ(b.mesh.source(11), 12u);
}

TEST(Stl, AsciiKeepsItsDigitsAndTakesAnyCaseAndSeveralSolids) {
  const std::string text = "SOLID a b c\n" + facet("0.1234567890123 0 0", "1 0 0", "0 1 0") +
                           "ENDSOLID a\nsolid second\n" + facet("0 0 1", "1 0 1", "0 1 1") +
                           "endsolid\n";
  const TriangleSoup s = parse_stl(text, "two.stl");
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_EQ(s.triangles[0][0].x, 0.1234567890123);  // double, not float
  EXPECT_EQ(s.origin[1], 11u);                      // the second facet's line
  EXPECT_EQ(s.where(1), "two.stl:11");
}

TEST(Stl, BadFilesNameTheFileAndTheLine) {
  const std::string ok = facet("0 0 0", "1 0 0", "0 1 0");
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {"", "f.stl: the STL file is empty"},
      {"solid x\n" + facet("0 0 0", "1 0 nan", "0 1 0") + "endsolid\n",
       "f.stl:5: vertex coordinate \"nan\" is not a finite number"},
      {"solid x\n" + ok + facet("0 0 0", "1 0 inf", "0 1 0") + "endsolid\n",
       "f.stl:12: vertex coordinate \"inf\" is not a finite number"},
      {"solid x\n" + ok + facet("0 0 0", "1 0 1.5e", "0 1 0") + "endsolid\n",
       "f.stl:12: vertex coordinate \"1.5e\" is not a number"},
      {"solid x\n" + ok, "f.stl:9: unexpected end of the file: \"endsolid\" is missing"},
      {"solid x\n" + ok.substr(0, 60), "where \"vertex\" was expected (is the file truncated?)"},
      {"solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n endloop\n",
       "f.stl:6: expected \"vertex\", found \"endloop\""},
      {"solid x\n" + ok + "endsolid x\ngarbage\n",
       "f.stl:10: expected \"solid\" or the end of the file after \"endsolid\""},
      {"solid x\nendsolid x\n", "f.stl: the STL file has no facets"},
      {"not an stl", "f.stl: not an STL file: too short for a binary STL"},
  };
  for (const Case& c : cases) {
    const std::string m = error_of([&] { parse_stl(c.text, "f.stl"); });
    EXPECT_NE(m.find(c.message), std::string::npos) << "got: " << m;
  }
}

TEST(Stl, BadBinaryFilesNameTheTriangle) {
  const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::string good = binary(3, tri);
  EXPECT_EQ(parse_stl(good, "b.stl").triangles.size(), 3u);
  EXPECT_EQ(parse_stl(good, "b.stl").where(2), "b.stl: triangle 3");
  EXPECT_NE(error_of([&] { parse_stl(good.substr(0, good.size() - 7), "b.stl"); })
                .find("b.stl: truncated binary STL: its header announces 3 triangles (234 bytes), "
                      "the file has 227 bytes"),
            std::string::npos);
  // Truncated, with a header that begins with "solid": still binary.
  const std::string solid = binary(3, tri, "solid exported");
  EXPECT_NE(error_of([&] { parse_stl(solid.substr(0, 200), "b.stl"); }).find("truncated binary"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_stl(good + "xx", "b.stl"); }).find("more than the 234"),
            std::string::npos);
  float bad[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  bad[4] = std::numeric_limits<float>::quiet_NaN();
  std::string nan = binary(2, tri);
  std::memcpy(nan.data() + 84 + 50 + 12, bad, 36);  // the second triangle's vertices
  EXPECT_NE(error_of([&] {
              parse_stl(nan, "b.stl");
            }).find("b.stl: triangle 2 of 2: a vertex coordinate is not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_stl(binary(0, tri), "b.stl"); }).find("has no triangles"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_stl(good, "b.stl", {0.0, {}});
            }).find("scale must be"),
            std::string::npos);
}

TEST(Stl, MissingEmptyAndFolderFiles) {
  const std::string dir = testing::TempDir() + "/demix_stl_test";
  std::filesystem::create_directories(dir);
  EXPECT_EQ(error_of([&] { read_stl(dir + "/none.stl"); }),
            dir + "/none.stl: cannot open the mesh file");
  std::ofstream(dir + "/empty.stl").close();
  EXPECT_EQ(error_of([&] { read_stl(dir + "/empty.stl"); }),
            dir + "/empty.stl: the STL file is empty");
  EXPECT_EQ(error_of([&] { read_stl(dir); }), dir + ": is a folder, not an STL file");
  std::filesystem::remove_all(dir);
}

TEST(Stl, DegenerateTrianglesAreDroppedWithAWarningAndCounted) {
  const std::string text = "solid x\n" + facet("0 0 0", "1 0 0", "0 1 0") +
                           facet("0 0 0", "1 0 0", "2 0 0") + facet("1 0 0", "1 1 0", "0 1 0") +
                           facet("0 0 0", "0 0 0", "0 1 0") + "endsolid\n";
  MeshReport r;
  const TriangleMesh m = TriangleMesh::build(parse_stl(text, "d.stl"), {}, &r);
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(r.triangles_read, 4u);
  EXPECT_EQ(r.degenerate, 2u);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0], "d.stl:9: degenerate triangle (zero area) dropped");
  EXPECT_EQ(r.warnings[1], "d.stl:23: degenerate triangle (zero area) dropped");
}

}  // namespace
}  // namespace demix
