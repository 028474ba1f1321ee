// The load decision at a list rebuild (parallel/load_balance.hpp): a pure
// function, so every rank runs the same cases without communicating.
#include "demix/parallel/load_balance.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace demix::parallel {
namespace {

constexpr double kCost = 50e-9;  // s per particle and step, about a weak run's

TEST(LoadBalance, ASlowerRankIsCutAnewWithHeavierParticles) {
  // Equal particles, rank 1 1.2 times slower per particle: loads 1.0 and 1.2,
  // mean 1.1, so max/mean 1.2 / 1.1 = 1.09 > 1.03.
  const std::vector<RankLoad> loads{{1000, kCost}, {1000, 1.2 * kCost}};
  const LoadDecision slow = decide_load(loads, 2000, 1, Rebalance{});
  EXPECT_DOUBLE_EQ(slow.particles, 1.0);
  EXPECT_TRUE(slow.by_time);
  EXPECT_NEAR(slow.uneven, 1.2 / 1.1, 1e-12);
  EXPECT_TRUE(slow.cut);
  EXPECT_NEAR(slow.weight, 1.2 / 1.1, 1e-6);  // a float
  const LoadDecision fast = decide_load(loads, 2000, 0, Rebalance{});
  EXPECT_NEAR(fast.weight, 1.0 / 1.1, 1e-6);
  EXPECT_TRUE(fast.cut);  // every rank takes the same decision
  EXPECT_DOUBLE_EQ(fast.uneven, slow.uneven);
}

TEST(LoadBalance, WithinTheThresholdNothingIsCut) {
  // 1.05 / 1.025 = 1.024 <= 1.03.
  const std::vector<RankLoad> loads{{1000, kCost}, {1000, 1.05 * kCost}};
  const LoadDecision d = decide_load(loads, 2000, 0, Rebalance{});
  EXPECT_NEAR(d.uneven, 1.05 / 1.025, 1e-12);
  EXPECT_FALSE(d.cut);
}

TEST(LoadBalance, ARankWithoutAnEstimateCountsAtTheMeanTime) {
  // Rank 2 owned nothing until now: its 500 particles count at the mean of
  // the others' 1.0 and 1.1, so loads 1000, 1100, 525 and max/mean
  // 1100 * 3 / 2625 = 1.257 (at no time at all it would be 1.571).
  const std::vector<RankLoad> loads{{1000, kCost}, {1000, 1.1 * kCost}, {500, 0.0}};
  const LoadDecision d = decide_load(loads, 2500, 2, Rebalance{});
  EXPECT_NEAR(d.uneven, 1100.0 * 3 / 2625.0, 1e-12);
  EXPECT_NEAR(d.particles, 1000.0 / (2500.0 / 3), 1e-12);
  EXPECT_NEAR(d.weight, 1.0, 1e-7);
  EXPECT_TRUE(d.cut);
}

TEST(LoadBalance, BeforeAnyEstimateTheParticlesDecide) {
  const std::vector<RankLoad> loads{{1100, 0.0}, {900, 0.0}};
  const LoadDecision d = decide_load(loads, 2000, 0, Rebalance{});
  EXPECT_FALSE(d.by_time);
  EXPECT_NEAR(d.uneven, 1.1, 1e-12);
  EXPECT_TRUE(d.cut);
  EXPECT_FALSE(decide_load(loads, 2000, 0, Rebalance{.above = 1.2}).cut);
}

TEST(LoadBalance, ByParticlesTheTimesAreIgnored) {
  // Twice as slow, but the particles are even: nothing to cut.
  const std::vector<RankLoad> loads{{1000, kCost}, {1000, 2.0 * kCost}};
  const LoadDecision d = decide_load(loads, 2000, 1, Rebalance{.above = 1.03, .by_time = false});
  EXPECT_FALSE(d.by_time);
  EXPECT_DOUBLE_EQ(d.uneven, 1.0);
  EXPECT_FALSE(d.cut);
}

}  // namespace
}  // namespace demix::parallel
