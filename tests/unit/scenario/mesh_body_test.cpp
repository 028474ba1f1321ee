// [[body]] mesh: the string and the table form, what reading the file finds,
// the echo, and the rotate motion's keys.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "demix/core/error.hpp"
#include "demix/scenario/meshes.hpp"
#include "demix/scenario/scenario_json.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {
namespace {

namespace fs = std::filesystem;

/// A folder with tri.stl: two triangles of a square in y = 0.05 (mm), and a
/// degenerate one (three collinear corners) in between. One per test and
/// process: ctest runs these tests side by side, and each removes its own.
struct MeshFolder {
  fs::path dir = fs::temp_directory_path() /
                 ("demix_mesh_body_" +
                  std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                  std::to_string(::getpid()));
  MeshFolder() {
    fs::create_directories(dir);
    std::ofstream f(dir / "tri.stl");
    const auto facet = [&](const char* a, const char* b, const char* c) {
      f << "facet normal 0 0 0\nouter loop\nvertex " << a << "\nvertex " << b << "\nvertex " << c
        << "\nendloop\nendfacet\n";
    };
    f << "solid t\n";
    facet("10 50 10", "10 50 90", "90 50 10");
    facet("10 50 10", "50 50 50", "90 50 90");  // collinear: dropped
    facet("90 50 10", "10 50 90", "90 50 90");
    f << "endsolid t\n";
  }
  ~MeshFolder() { fs::remove_all(dir); }
  Scenario read(const std::string& body, const std::string& size = "0.1") const {
    return read_scenario_string("[domain]\nsize = [" + size + ", " + size + ", " + size +
                                    "]\n[[body]]\nname = \"m\"\n" + body,
                                "test.toml", dir.string());
  }
};

TEST(MeshBody, TableFormScalesAndOffsetsAndCountsDroppedTriangles) {
  const MeshFolder f;
  const Scenario sc =
      f.read("mesh = { file = \"tri.stl\", scale = 0.001, offset = [0.0, 0.01, 0.0] }\n");
  ASSERT_TRUE(sc.bodies[0].shape);
  const BodyMesh& m = *sc.bodies[0].shape;
  EXPECT_EQ(m.mesh.triangle_count(), 2u);
  EXPECT_EQ(m.report.degenerate, 1u);
  EXPECT_DOUBLE_EQ(m.mesh.bounds().lo.y, 0.06);
  EXPECT_DOUBLE_EQ(m.mesh.bounds().hi.x, 0.09);
  ASSERT_FALSE(mesh_warnings(sc).empty());
  EXPECT_NE(mesh_warnings(sc)[0].find("degenerate"), std::string::npos);
  const std::vector<std::string> lines = mesh_summaries(sc);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("2 triangles, 1 degenerate"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("static"), std::string::npos);
  // The echo writes the table form, whatever form the file used.
  const std::string echo = scenario_json(sc).dump();
  EXPECT_NE(echo.find("\"scale\": 0.001"), std::string::npos) << echo;
}

TEST(MeshBody, StringFormAndRotateMotion) {
  const MeshFolder f;
  const Scenario sc = f.read(
      "mesh = \"tri.stl\"\nmotion = { type = \"rotate\", axis = [0.0, 2.0, 0.0], center = "
      "[50.0, 0.0, 50.0], angular_velocity = -1.5, spin_up = 2.0 }\n",
      "100.0");
  const Body& b = sc.bodies[0];
  ASSERT_TRUE(b.shape);
  EXPECT_DOUBLE_EQ(b.mesh.scale, 1.0);
  EXPECT_EQ(b.motion.type, Motion::Type::kRotate);
  EXPECT_EQ(b.motion.axis, (Vec3{0, 1, 0}));
  EXPECT_DOUBLE_EQ(b.motion.angular_velocity, -1.5);
  EXPECT_DOUBLE_EQ(b.motion.spin_up, 2.0);
  EXPECT_NE(mesh_summaries(sc)[0].find("rotate about [0, 1, 0]"), std::string::npos);
}

TEST(MeshBody, ErrorsNameTheFile) {
  const MeshFolder f;
  try {
    f.read("mesh = \"missing.stl\"\n");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.stl"), std::string::npos) << e.what();
  }
  // Entirely outside the 0.1 m domain (the file is in millimetres).
  EXPECT_THROW(f.read("mesh = \"tri.stl\"\n"), InputError);
}

}  // namespace
}  // namespace demix
