// Tests of the CSV writers and of PaperAnalysis, which ties the measures together.
#include "demix/analysis/csv_output.hpp"
#include "demix/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "../test_folder.hpp"
#include "demix/analysis/paper_analysis.hpp"
#include "demix/core/error.hpp"
#include "demix/core/rng.hpp"

namespace demix {
namespace {

namespace fs = std::filesystem;

class CsvOutput : public test::FolderTest {
 protected:
  static std::vector<std::string> lines(const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);)
      out.push_back(l);
    return out;
  }
  static std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string f; std::getline(ss, f, ',');)
      out.push_back(f);
    return out;
  }
};

TEST_F(CsvOutput, AtomicWriteReplacesAndLeavesNoTemporary) {
  const fs::path p = dir_ / "a.txt";
  write_file_atomically(p.string(), "first\n");
  write_file_atomically(p.string(), "second\n");
  EXPECT_EQ(lines(p), std::vector<std::string>{"second"});
  EXPECT_FALSE(fs::exists(dir_ / "a.txt.tmp"));
}

TEST_F(CsvOutput, IoFailuresThrowRunError) {
  // A missing directory: the temporary cannot be opened.
  try {
    write_file_atomically((dir_ / "missing" / "a.csv").string(), "x\n");
    FAIL() << "no exception";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  // The final name is a non-empty directory: the rename fails, the temporary
  // is removed and the directory is untouched.
  const fs::path blocked = dir_ / "blocked.csv";
  fs::create_directories(blocked / "inside");
  EXPECT_THROW(write_file_atomically(blocked.string(), "x\n"), RunError);
  EXPECT_FALSE(fs::exists(dir_ / "blocked.csv.tmp"));
  EXPECT_TRUE(fs::is_directory(blocked / "inside"));
}

TEST_F(CsvOutput, VelocityFieldColumnsAndValues) {
  VelocityFieldAccumulator acc({0.03, 0.02, 0.01}, 0.01);  // 3 x 2 x 1 cells
  const std::vector<Vec3> x = {{0.015, 0.005, 0.005}, {0.012, 0.008, 0.002}};
  const std::vector<Vec3> v = {{0.1, 0.2, 0.3}, {0.3, 0.4, 0.5}};
  const std::vector<double> r = {1.0, 2.0};  // weights 1 and 8
  acc.add(x, v, r);
  acc.add({}, {}, {});  // a second sample, every cell empty
  write_velocity_fields_csv(acc, dir_);
  const auto xy = lines(dir_ / "velocity_field_xy.csv");
  ASSERT_EQ(xy.size(), 1u + 3 * 2);
  EXPECT_EQ(xy[0], "x,y,vx,vy,count,vx_cg,vy_cg,vx_t,vy_t,occupancy");
  // First axis slowest: row 1 + (a * n_b + b); cell (1, 0) holds both.
  const auto row = split(xy[1 + 1 * 2 + 0]);
  ASSERT_EQ(row.size(), 10u);
  EXPECT_DOUBLE_EQ(std::stod(row[0]), 0.015);
  EXPECT_DOUBLE_EQ(std::stod(row[1]), 0.005);
  EXPECT_EQ(std::stod(row[2]), (0.1 + 0.3) / 2);  // %.17g round-trips exactly
  EXPECT_EQ(std::stod(row[3]), (0.2 + 0.4) / 2);
  EXPECT_EQ(row[4], "2");
  EXPECT_EQ(std::stod(row[5]), (0.1 + 8 * 0.3) / 9);  // Σ m v / Σ m
  EXPECT_EQ(std::stod(row[6]), (0.2 + 8 * 0.4) / 9);
  EXPECT_EQ(std::stod(row[7]), (0.1 + 0.3) / 2 / 2);  // held them in one sample of two
  EXPECT_EQ(std::stod(row[8]), (0.2 + 0.4) / 2 / 2);
  EXPECT_EQ(std::stod(row[9]), 0.5);
  for (const std::size_t k : {2u, 4u, 5u, 7u, 9u})
    EXPECT_EQ(split(xy[1])[k], "0") << k;  // empty cell
  EXPECT_EQ(lines(dir_ / "velocity_field_xz.csv")[0],
            "x,z,vx,vz,count,vx_cg,vz_cg,vx_t,vz_t,occupancy");
  EXPECT_EQ(lines(dir_ / "velocity_field_yz.csv")[0],
            "y,z,vy,vz,count,vy_cg,vz_cg,vy_t,vz_t,occupancy");
  EXPECT_EQ(lines(dir_ / "velocity_field_yz.csv").size(), 1u + 2 * 1);
}

TEST_F(CsvOutput, TrajectoriesAndHistogram) {
  TrajectoryRecorder rec;
  rec.chosen = {5};
  rec.rows = {{0.05, 5, {0.1, 1.0 / 3.0, -0.25}}};
  write_trajectories_csv(rec, dir_ / "trajectories.csv");
  const auto t = lines(dir_ / "trajectories.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], "t,id,x,y,z");
  const auto f = split(t[1]);
  EXPECT_EQ(f[1], "5");
  EXPECT_EQ(std::stod(f[3]), 1.0 / 3.0);

  const std::vector<double> r = {0.0051, 0.0052, 0.0149};
  write_radius_histogram_csv(radius_histogram(r, 0.005, 0.015, 2), dir_ / "h.csv");
  const auto h = lines(dir_ / "h.csv");
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0], "r_lo,r_hi,count");
  EXPECT_EQ(split(h[1])[2], "2");
  EXPECT_EQ(std::stod(split(h[2])[1]), 0.015);
  EXPECT_EQ(split(h[2])[2], "1");
}

TEST_F(CsvOutput, PaperAnalysisAccumulatesAndWritesAllFiles) {
  Rng rng(9);
  const std::size_t n = 400;
  std::vector<std::int64_t> ids(n);
  std::iota(ids.begin(), ids.end(), 1);
  std::vector<double> r(n);
  std::vector<Vec3> x(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = rng.uniform(0.005, 0.015);
    x[i] = {rng.uniform(0, 0.2), rng.uniform(0, 0.15), rng.uniform(0, 0.2)};
  }
  PaperAnalysis analysis(PaperAnalysisParams{}, ids, r);
  MixingMeter mixing(0.03);
  SegregationMeter segregation(SegregationParams{});
  PbAccumulator pb;
  for (int k = 0; k < 3; ++k) {
    for (auto& vi : v)
      vi = {rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), 0.0};
    const PaperSample s = analysis.sample(0.05 * k, ids, x, v, r);
    const MixingResult m = mixing.measure(x, v);
    pb.add(0.05 * k, m);
    EXPECT_EQ(s.mixing.pi, m.pi);
    EXPECT_EQ(s.segregation.h_pb, segregation.measure(x, r).h_pb);
  }
  EXPECT_EQ(analysis.pb().pb, pb.result().pb);
  EXPECT_EQ(analysis.state().velocity.samples, 3u);
  EXPECT_EQ(analysis.state().trajectories.rows.size(), 9u);
  std::uint64_t counted = 0;
  for (const auto c : analysis.state().histogram.counts)
    counted += c;
  EXPECT_EQ(counted, n);
  analysis.write_files(dir_);
  for (const char* name : {"velocity_field_xy.csv", "velocity_field_xz.csv",
                           "velocity_field_yz.csv", "trajectories.csv", "radius_histogram.csv"})
    EXPECT_TRUE(fs::exists(dir_ / name)) << name;
  EXPECT_EQ(lines(dir_ / "trajectories.csv").size(), 10u);
}

}  // namespace
}  // namespace demix
