// regroup_into_seeds: a one-seed study's run folders become seed 0's when
// the study grows, and a move interrupted between its two renames is
// finished. On fake runs (a summary.json each): no simulation.
#include "demix/run/study_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../test_folder.hpp"
#include "demix/io/json.hpp"

namespace demix {
namespace {

namespace fs = std::filesystem;

class RegroupIntoSeeds : public test::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    fs::create_directories(dir_ / "logs");
  }

  /// A complete run in `run` whose summary.json names `written_to` as its folder.
  void fake_run(const fs::path& run, const std::string& written_to) const {
    fs::create_directories(run);
    std::ofstream(run / "summary.json")
        << "{\"scenario\": {\"output\": {\"dir\": \"" << written_to << "\"}}, \"P_B\": 0.25}\n";
    std::ofstream(run / "particles_final.csv") << "id\n1\n";
  }
  static std::string text(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// The grown study's runs: points mu0.2, mu0.5, mu0.8 and two seeds.
  static std::vector<StudyRun> runs() {
    std::vector<StudyRun> r;
    for (int k = 0; k < 2; ++k)
      for (const char* p : {"mu0.2", "mu0.5", "mu0.8"}) {
        StudyRun x;
        x.seed_index = k;
        x.name = std::string(p) + "/seed" + std::to_string(k);
        r.push_back(x);
      }
    return r;
  }
};

TEST_F(RegroupIntoSeeds, MovesEachRunToSeed0WithItsLogAndFinishesAnInterruptedMove) {
  fake_run(dir_ / "mu0.2", "old/mu0.2");  // the one-seed layout
  std::ofstream(dir_ / "logs" / "mu0.2.log") << "log of mu0.2\n";
  fake_run(dir_ / "mu0.5.seeds" / "seed0", "old/mu0.5");  // between the two renames
  fake_run(dir_ / "mu0.8.seeds" / "seed0", "old/mu0.8");  // ... and an empty folder left
  fs::create_directories(dir_ / "mu0.8");
  StudyRecord before;
  before.run_wall_seconds = {{"mu0.2", 10.0}, {"mu0.5", 20.0}};

  regroup_into_seeds(dir_.string(), runs(), before);

  for (const char* p : {"mu0.2", "mu0.5", "mu0.8"}) {
    const fs::path seed0 = dir_ / p / "seed0";
    EXPECT_TRUE(fs::exists(seed0 / "particles_final.csv")) << p;
    EXPECT_FALSE(fs::exists(dir_ / p / "summary.json")) << p;
    EXPECT_FALSE(fs::exists(dir_ / (std::string(p) + ".seeds"))) << p;
    const Json j = Json::parse(text(seed0 / "summary.json"), "summary.json");
    EXPECT_EQ(*j.find("scenario")->find("output")->find("dir")->as_string(), seed0.string()) << p;
    EXPECT_EQ(j.find("P_B")->as_number(), 0.25) << p << ": the rest of summary.json changed";
  }
  EXPECT_EQ(text(dir_ / "logs" / "mu0.2_seed0.log"), "log of mu0.2\n");
  EXPECT_FALSE(fs::exists(dir_ / "logs" / "mu0.2.log"));
  EXPECT_EQ(before.run_wall_seconds,
            (std::map<std::string, double>{{"mu0.2/seed0", 10.0}, {"mu0.5/seed0", 20.0}}));

  // Again: the layout is the grown one, nothing moves.
  const std::string summary = text(dir_ / "mu0.2" / "seed0" / "summary.json");
  regroup_into_seeds(dir_.string(), runs(), before);
  EXPECT_EQ(text(dir_ / "mu0.2" / "seed0" / "summary.json"), summary);
  EXPECT_FALSE(fs::exists(dir_ / "mu0.2" / "seed0" / "seed0"));
}

}  // namespace
}  // namespace demix
