// The paper's bar as an STL mesh (scenarios/paper-mesh.toml) against the bar
// as two rectangles (scenarios/paper.toml): the same <y>(t) of the small, the
// large and all particles within 2 mm over the first second of stirring,
// after the same preparation (docs/validation.md, "Mesh bodies").
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace demix {
namespace {

namespace fs = std::filesystem;

/// The columns of a CSV with a header, by name.
std::map<std::string, std::vector<double>> read_columns(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');)
    names.push_back(cell);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string cell; std::getline(ls, cell, ',') && k < names.size(); ++k)
      cols[names[k]].push_back(std::strtod(cell.c_str(), nullptr));
  }
  return cols;
}

/// Runs `scenario` with `sets` into dir/name; returns its time series.
std::map<std::string, std::vector<double>> run(const fs::path& scenario, const fs::path& dir,
                                               const std::string& name, const std::string& sets) {
  const std::string cmd = std::string(DEMIX_BINARY) + " run " + scenario.string() + " --out " +
                          (dir / name).string() + " --quiet --threads 1 " + sets +
                          " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return read_columns(dir / name / "timeseries.csv");
}

/// scenarios/<name>.toml in dir, its particles read from `start` instead of
/// being placed (the meshes beside it, as in scenarios/).
fs::path from_file(const fs::path& dir, const std::string& name, const fs::path& start) {
  std::ifstream in(fs::path(DEMIX_SOURCE_DIR) / "scenarios" / (name + ".toml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string count = "count = 1600\n";
  const std::size_t c = s.find(count);
  const std::size_t r = s.find("radius = {", c);
  EXPECT_NE(c, std::string::npos);
  EXPECT_NE(r, std::string::npos);
  s.replace(c, s.find('\n', r) + 1 - c, "file = \"" + start.string() + "\"\n");
  const fs::path out = dir / (name + ".toml");
  std::ofstream(out) << s;
  return out;
}

// The paper's bed after its preparation, stirred for 1 s by the bar as two
// rectangles and by the bar as a mesh of 2 x 64 squares from that same state.
// The mesh's faces are the rectangles' planes, but its contacts are computed
// another way (in the body frame, by the mesh rule), so the runs part by
// round-off, which the bed's chaos amplifies: <y> may differ, but by much less
// than the 2 mm the issue allows (a fifth of the smallest diameter). (Each
// preparation on its own settles another bed: the two beds' <y> of the small
// spheres differ by 8.7 mm at t = 0, before the bar has moved.)
TEST(PaperMesh, BarAsAMeshGivesTheRectanglesMeanHeights) {
  const fs::path dir =
      fs::temp_directory_path() / ("demix_paper_mesh_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_directory_symlink(fs::path(DEMIX_SOURCE_DIR) / "scenarios" / "meshes", dir / "meshes");
  // The settled bed: the rectangles' preparation (and a step of stirring).
  run(fs::path(DEMIX_SOURCE_DIR) / "scenarios" / "paper.toml", dir, "prepared",
      "--set simulation.duration=1e-4");
  const fs::path start = dir / "prepared" / "particles_initial.csv";
  const double seconds = 1.0;
  const std::string sets =
      "--set preparation.settle=false --set simulation.duration=" + std::to_string(seconds);
  auto rect = run(from_file(dir, "paper", start), dir, "paper", sets);
  auto mesh = run(from_file(dir, "paper-mesh", start), dir, "paper-mesh", sets);
  ASSERT_EQ(rect["t"].size(), mesh["t"].size());
  ASSERT_GE(rect["t"].size(), 20u);
  EXPECT_NEAR(rect["t"].back(), seconds, 1e-9);
  // The bar moves in both: the same displacement column.
  ASSERT_EQ(rect["bar_displacement"], mesh["bar_displacement"]);
  EXPECT_NEAR(rect["bar_displacement"].back(), 0.01, 1e-12);
  for (const char* col : {"y_small", "y_large", "y_all"}) {
    double worst = 0;
    for (std::size_t k = 0; k < rect["t"].size(); ++k)
      worst = std::max(worst, std::abs(rect[col][k] - mesh[col][k]));
    std::printf("%s: the largest difference over %g s: %.3g m\n", col, seconds, worst);
    EXPECT_LT(worst, 0.002) << col;
  }
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);  // kept to look at otherwise
}

}  // namespace
}  // namespace demix
