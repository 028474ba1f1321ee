// Tests of the followed particles (Fig. 2 b) and the radius histogram (Fig. 3).
#include "demix/analysis/trajectories.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "demix/analysis/histogram.hpp"

namespace demix {
namespace {

std::vector<std::int64_t> ids_1_to(std::int64_t n) {
  std::vector<std::int64_t> ids(static_cast<std::size_t>(n));
  std::iota(ids.begin(), ids.end(), 1);
  return ids;
}

TEST(Trajectories, ChoiceDependsOnSeedAndIdSetOnly) {
  const auto ids = ids_1_to(1600);
  std::vector<std::int64_t> reversed(ids.rbegin(), ids.rend());
  const TrajectoryRecorder a(ids, 3, 7), b(reversed, 3, 7), c(ids, 3, 8);
  ASSERT_EQ(a.chosen.size(), 3u);
  EXPECT_EQ(a.chosen, b.chosen);  // array order does not matter
  EXPECT_NE(a.chosen, c.chosen);  // the seed does
  std::vector<std::int64_t> s = a.chosen;
  std::sort(s.begin(), s.end());
  EXPECT_EQ(std::adjacent_find(s.begin(), s.end()), s.end());  // distinct
  for (const auto id : a.chosen)
    EXPECT_TRUE(id >= 1 && id <= 1600);
  // All of a small set: a permutation of it.
  const auto three = ids_1_to(3);
  TrajectoryRecorder all(three, 3, 1);
  std::sort(all.chosen.begin(), all.chosen.end());
  EXPECT_EQ(all.chosen, three);
  EXPECT_THROW(TrajectoryRecorder(three, 4, 1), std::invalid_argument);
  const std::vector<std::int64_t> dup = {1, 2, 2};
  EXPECT_THROW(TrajectoryRecorder(dup, 1, 1), std::invalid_argument);
}

TEST(Trajectories, FollowsParticlesByIdAcrossReordering) {
  const std::vector<std::int64_t> ids = {10, 20, 30, 40};
  TrajectoryRecorder rec(ids, 2, 3);
  auto position_of = [](std::int64_t id, double t) {
    return Vec3{0.001 * static_cast<double>(id), t, -t};
  };
  std::vector<Vec3> x;
  for (const auto id : ids)
    x.push_back(position_of(id, 0.0));
  rec.record(0.0, ids, x);
  // The engine reorders its arrays, and one particle is gone.
  const std::vector<std::int64_t> ids2 = {40, 30, 20};
  std::vector<Vec3> x2;
  for (const auto id : ids2)
    x2.push_back(position_of(id, 0.05));
  rec.record(0.05, ids2, x2);
  std::size_t expected_rows = 2;
  for (const auto id : rec.chosen)
    expected_rows += id == 10 ? 0 : 1;
  ASSERT_EQ(rec.rows.size(), expected_rows);
  for (const auto& row : rec.rows)
    EXPECT_EQ(row.x, position_of(row.id, row.t));
  EXPECT_EQ(rec.rows[0].id, rec.chosen[0]);
  EXPECT_EQ(rec.rows[1].id, rec.chosen[1]);
  EXPECT_THROW(rec.record(0.1, ids2, x), std::invalid_argument);
}

TEST(RadiusHistogram, KnownCounts) {
  // 10 bins over [0.005, 0.015] (width 0.001): bin k gets k + 1 radii at its
  // centre; plus r_min (bin 0), r_max (last bin, closed), one below, two above.
  std::vector<double> r;
  for (int k = 0; k < 10; ++k)
    for (int n = 0; n <= k; ++n)
      r.push_back(0.0055 + 0.001 * k);
  r.insert(r.end(), {0.005, 0.015, 0.0049, 0.0151, 0.02});
  const RadiusHistogram h = radius_histogram(r, 0.005, 0.015);
  ASSERT_EQ(h.counts.size(), 10u);
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_EQ(h.counts[k], k + 1 + (k == 0 || k == 9 ? 1 : 0)) << "bin " << k;
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 2u);
  EXPECT_DOUBLE_EQ(h.edge(3), 0.008);
  EXPECT_EQ(h.edge(10), 0.015);
}

TEST(RadiusHistogram, RadiusOnAnEdgeFallsInTheBinItOpens) {
  // Bins are [edge(k), edge(k+1)): a radius equal to edge(k) as reported (and
  // written) counts in bin k, whatever the rounding of the scaled offset.
  for (const std::size_t bins : {3u, 7u, 10u, 13u}) {
    RadiusHistogram probe = radius_histogram({}, 0.005, 0.015, bins);
    for (std::size_t k = 1; k < bins; ++k) {
      const double r = probe.edge(k);
      const RadiusHistogram h = radius_histogram(std::span(&r, 1), 0.005, 0.015, bins);
      EXPECT_EQ(h.counts[k], 1u) << bins << " bins, edge " << k;
    }
  }
  EXPECT_THROW(radius_histogram({}, 0.01, 0.005), std::invalid_argument);
  EXPECT_THROW(radius_histogram({}, -0.01, 0.01), std::invalid_argument);
  EXPECT_THROW(radius_histogram({}, 0.005, 0.015, 0), std::invalid_argument);
}

TEST(RadiusHistogram, EqualSpheresFillOneBin) {
  // r_min = r_max: one bin [r, r] whatever the bins asked for; another radius
  // is outside it.
  const std::vector<double> r = {0.01, 0.01, 0.01, 0.009, 0.02};
  const RadiusHistogram h = radius_histogram(r, 0.01, 0.01, 10);
  ASSERT_EQ(h.counts.size(), 1u);
  EXPECT_EQ(h.counts[0], 3u);
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_EQ(h.edge(0), 0.01);
  EXPECT_EQ(h.edge(1), 0.01);
}

}  // namespace
}  // namespace demix
