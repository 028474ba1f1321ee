// Particle CSV files (read errors, exact round trip) and JSON output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "demix/core/error.hpp"
#include "demix/io/json.hpp"
#include "demix/io/particle_csv.hpp"
#include "demix/io/piece_writer.hpp"

namespace demix {
namespace {

namespace fs = std::filesystem;

class ParticleCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("demix_csv_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& text) {
    const std::string p = (dir_ / "p.csv").string();
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const std::string& text) {
    try {
      read_particle_csv(file(text), 700.0);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(ParticleCsv, RoundTripIsExact) {
  Particles p;
  p.add(5, 0.0071234567891234567, 700.0, {0.1, 1.0 / 3.0, 0.2}, {1e-17, -2.5, 3}, {0.1, 0.2, 0.3});
  p.add(2, 0.01, 700.0, {0.05, 0.06, 0.07});
  const std::string path = (dir_ / "out.csv").string();
  write_particle_csv(path, p);
  const Particles q = read_particle_csv(path, 700.0);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q.id[0], 2);  // written sorted by id
  EXPECT_EQ(q.radius[1], p.radius[0]);
  EXPECT_EQ(q.x[1], p.x[0]);
  EXPECT_EQ(q.v[1], p.v[0]);
  EXPECT_EQ(q.w[1], p.w[0]);
  EXPECT_EQ(particle_csv(q), particle_csv(p));
}

TEST_F(ParticleCsv, ColumnsInAnyOrder) {
  const Particles q = read_particle_csv(
      file("x,y,z,id,radius,vx,vy,vz,wx,wy,wz\n1,2,3,9,0.01,0,0,0,0,0,0\n"), 700.0);
  EXPECT_EQ(q.id[0], 9);
  EXPECT_EQ(q.x[0], (Vec3{1, 2, 3}));
}

TEST_F(ParticleCsv, BadRowsNameLineAndField) {
  const std::string h = "id,radius,x,y,z,vx,vy,vz,wx,wy,wz\n";
  EXPECT_NE(error_of(h + "1,0.01,0,0,0,0,0,0,0,0\n").find("p.csv:2: expected 11 fields, found 10"),
            std::string::npos);
  EXPECT_NE(error_of(h + "1,0.01,abc,0,0,0,0,0,0,0,0\n").find("p.csv:2: x \"abc\" is not a number"),
            std::string::npos);
  EXPECT_NE(error_of(h + "1,0.01,0,nan,0,0,0,0,0,0,0\n").find("p.csv:2: y is nan (must be finite)"),
            std::string::npos);
  EXPECT_NE(error_of(h + "1,-0.01,0,0,0,0,0,0,0,0,0\n").find("particle 1 has radius -0.01"),
            std::string::npos);
  EXPECT_NE(error_of(h + "1,0.01,0,0,0,0,0,0,0,0,0\n1,0.01,1,1,1,0,0,0,0,0,0\n")
                .find("p.csv:3: particle id 1 appears twice"),
            std::string::npos);
  EXPECT_NE(error_of("id,radius,x\n").find("missing column \"y\""), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of(h).find("no particles"), std::string::npos);
}

TEST(Json, WritesOrderedExactNumbers) {
  Json j = Json::object();
  j["b"] = 0.1;
  j["a"] = Json(Vec3{1, 2, 3});
  j["n"] = std::uint64_t(7);
  j["s"] = "q\"uote";
  j["inf"] = 1.0 / 0.0;
  j["whole"] = 2.0;
  EXPECT_EQ(j.dump(),
            "{\n  \"b\": 0.10000000000000001,\n  \"a\": [1.0, 2.0, 3.0],\n  \"n\": 7,\n"
            "  \"s\": \"q\\\"uote\",\n  \"inf\": null,\n  \"whole\": 2.0\n}\n");
}

TEST(PieceWriter, HandsOnTheTextInPiecesOfAtLeastTheirSize) {
  std::vector<std::string> pieces;
  const PieceSink put = [&](std::string_view s) { pieces.emplace_back(s); };
  PieceWriter out(put, 10);
  std::string whole;
  for (int k = 0; k < 25; ++k) {
    out.print("{},{:.3g};", k, 0.5 * k);
    whole += fmt::format("{},{:.3g};", k, 0.5 * k);
  }
  out.flush();
  out.flush();  // nothing more to hand on: no empty piece
  ASSERT_GE(pieces.size(), 2u);
  std::string joined;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (k + 1 < pieces.size()) {
      EXPECT_GE(pieces[k].size(), 10u) << "piece " << k;
    }
    EXPECT_FALSE(pieces[k].empty());
    joined += pieces[k];
  }
  EXPECT_EQ(joined, whole);
}

}  // namespace
}  // namespace demix
