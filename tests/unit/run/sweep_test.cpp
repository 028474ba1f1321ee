// The parts of a study that need no run: --vary parsing, the grid, the
// schedule and the runs' --set and seeds (plan_runs reads the scenario).
#include "demix/run/sweep.hpp"

#include <gtest/gtest.h>

#include "demix/core/error.hpp"
#include "demix/run/paper_study.hpp"

namespace demix {
namespace {

const std::string kSmall = DEMIX_SOURCE_DIR "/tests/sweep/small.toml";

TEST(ParseVary, SplitsAtTopLevelCommas) {
  const Vary v = parse_vary("material.friction=0.2, 0.5,0.8");
  EXPECT_EQ(v.key, "material.friction");
  EXPECT_EQ(v.values, (std::vector<std::string>{"0.2", "0.5", "0.8"}));
  const Vary a = parse_vary("output.snapshots=[0.1,0.2],[0.3]");
  EXPECT_EQ(a.values, (std::vector<std::string>{"[0.1,0.2]", "[0.3]"}));
  const Vary q = parse_vary("contact.model=\"a,b\",'c'");
  EXPECT_EQ(q.values, (std::vector<std::string>{"\"a,b\"", "'c'"}));
}

TEST(ParseVary, RefusesMalformedAndEmptyLists) {
  for (const char* bad : {"material.friction", "=1,2", "material.friction=", "a.b=1,,2", "a.b=1,",
                          "a.b=1,1", "a b=1"})
    EXPECT_THROW(parse_vary(bad), InputError) << bad;
}

TEST(SweepGrid, IsTheProductFirstKeySlowest) {
  const auto g = sweep_grid({{"a.x", {"1", "2"}}, {"b.y", {"u", "[3,4]"}}});
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g[0].label, "a.x=1,b.y=u");
  EXPECT_EQ(g[1].label, "a.x=1,b.y=_3_4_");
  EXPECT_EQ(g[2].label, "a.x=2,b.y=u");
  EXPECT_EQ(g[3].values[1], (std::pair<std::string, std::string>{"b.y", "[3,4]"}));
  // Values that read the same as a folder name: the second one is told apart.
  const auto c = sweep_grid({{"s.k", {"[1]", "(1)"}}});
  EXPECT_NE(c[0].label, c[1].label);
}

TEST(Schedule, AutomaticLeavesNoCoreIdleAtTheEnd) {
  // Fewer runs than cores: all at once, the cores shared out.
  EXPECT_EQ(schedule_runs(1, 2).jobs, 1);
  EXPECT_EQ(schedule_runs(1, 2).threads, 2);
  EXPECT_EQ(schedule_runs(2, 8).threads, 4);
  // The paper's three runs on two cores: three at once (one thread each).
  EXPECT_EQ(schedule_runs(3, 2).jobs, 3);
  EXPECT_EQ(schedule_runs(3, 2).threads, 1);
  EXPECT_EQ(schedule_runs(6, 2).jobs, 2);
  EXPECT_EQ(schedule_runs(15, 2).jobs, 3);  // 5 full waves
  EXPECT_EQ(schedule_runs(5, 2).jobs, 3);   // 3, then 2: both cores busy to the end
  EXPECT_EQ(schedule_runs(13, 4).jobs, 7);  // 13 mod 4, 5, 6 = 1, 3, 1: a core idles
  for (std::size_t runs = 1; runs < 60; ++runs)
    for (int cores = 1; cores <= 8; ++cores) {
      const Schedule s = schedule_runs(runs, cores);
      const int r = int(runs) % s.jobs;
      EXPECT_TRUE(r == 0 || r >= std::min<int>(cores, int(runs))) << runs << " on " << cores;
      EXPECT_GE(s.jobs, std::min<int>(cores, int(runs)));
      EXPECT_GE(s.threads, 1);
    }
  // As asked.
  EXPECT_EQ(schedule_runs(6, 2, 1).jobs, 1);
  EXPECT_EQ(schedule_runs(6, 2, 1).threads, 2);
  EXPECT_EQ(schedule_runs(6, 2, 4, 3).threads, 3);
  EXPECT_EQ(schedule_runs(2, 2, 5).jobs, 2);
}

TEST(PlanRuns, SeedsAreTheScenarioSeedPlusK) {
  StudyOptions o;
  o.scenario = kSmall;  // simulation.seed = 7
  o.seeds = 3;
  o.overrides = {"particles.count=50"};
  StudyDesign d;
  d.points = sweep_grid({{"material.friction", {"0.2", "0.8"}}});
  const auto runs = plan_runs(o, d);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].name, "material.friction=0.2/seed0");
  EXPECT_EQ(runs[1].name, "material.friction=0.8/seed0");  // seed-major
  EXPECT_EQ(runs[5].name, "material.friction=0.8/seed2");
  for (const auto& r : runs) {
    EXPECT_EQ(r.seed, 7u + std::uint64_t(r.seed_index));
    EXPECT_EQ(r.sets.back(), "simulation.seed=" + std::to_string(r.seed));
  }
  EXPECT_EQ(runs[3].sets, (std::vector<std::string>{"material.friction=0.8", "particles.count=50",
                                                    "simulation.seed=8"}));
  // --seeds 1: the scenario's own seed, no seed folder.
  o.seeds = 1;
  o.overrides = {"simulation.seed=11"};
  const auto one = plan_runs(o, d);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0].name, "material.friction=0.2");
  EXPECT_EQ(one[0].seed, 11u);
  EXPECT_EQ(one[0].sets, (std::vector<std::string>{"material.friction=0.2", "simulation.seed=11"}));
}

TEST(PlanRuns, PaperKeepsItsLayoutAndQuickSettings) {
  StudyOptions o;
  o.scenario = DEMIX_SOURCE_DIR "/scenarios/paper.toml";
  o.quick = true;
  StudyRequest req;
  const auto runs = plan_runs(o, paper_design(o, req));
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[1].name, "mu0.5");
  EXPECT_EQ(runs[1].seed, 42u);
  EXPECT_EQ(runs[1].sets,
            (std::vector<std::string>{"material.friction=0.5", "simulation.duration=10",
                                      "output.snapshots=[10]"}));
}

TEST(PlanRuns, RefusesBadGridsBeforeAnything) {
  StudyOptions o;
  o.scenario = kSmall;
  StudyDesign d;
  const auto refused = [&](std::vector<Vary> vary, const std::string& needle) {
    d.points = sweep_grid(vary);
    o.vary = vary;
    try {
      (void)plan_runs(o, d);
      ADD_FAILURE() << "not refused: " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused({{"material.nosuch", {"1"}}}, "--vary material.nosuch (value 1)");
  refused({{"material.friction", {"0.2", "abc"}}}, "must be a number");
  refused({{"material.friction", {"1"}}, {"material.friction", {"2"}}}, "varied twice");
  o.overrides = {"material.friction=0.3"};
  refused({{"material.friction", {"0.2"}}}, "also varied");
  o.overrides = {};
  o.seeds = 2;
  refused({{"simulation.seed", {"1", "2"}}}, "--seeds");
  o.seeds = 0;
  refused({{"material.friction", {"0.2"}}}, "--seeds 0");
  // A value the reader takes but `demix run` refuses at its start (prepare):
  // a time step too large for the damping, at the grid's second point only.
  o.seeds = 1;
  refused({{"simulation.dt", {"1e-6", "0.01"}}}, "simulation.dt: 0.01 s is too large");
}

}  // namespace
}  // namespace demix
