// The neighbour lists against an O(N^2) brute force, and the tangential
// springs across rebuilds.
#include "demix/neighbor/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

/// Random polydisperse spheres (may overlap slightly), in and around a box.
Particles random_particles(std::size_t n, std::uint64_t seed, double box = 0.2) {
  Rng rng(seed);
  Particles p;
  for (std::size_t i = 0; i < n; ++i)
    p.add(std::int64_t(i + 1), rng.uniform(0.005, 0.015), 700.0,
          {rng.uniform(-0.01, box + 0.01), rng.uniform(0.0, box), rng.uniform(0.0, box)});
  return p;
}

WallSet box_with_bar() {
  Body bar;
  bar.name = "bar";
  bar.rectangles = {{{0.05, 0, 0}, {0, 0.05, 0}, {0, 0, 0.2}},
                    {{-0.15, 0.05, 0}, {0.2, 0, 0}, {0, 0, 0.2}}};
  return WallSet(
      {Plane{{0, 0, 0}, {1, 0, 0}}, Plane{{0, 0, 0}, {0, 1, 0}}, Plane{{0.2, 0, 0}, {-1, 0, 0}}},
      {bar});
}

using IdPair = std::pair<std::int64_t, std::int64_t>;

std::set<IdPair> listed_pairs(const Particles& p, const PairList& pl) {
  std::set<IdPair> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
      const std::uint32_t j = pl.partner[e];
      EXPECT_GT(j, i);
      out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return out;
}

TEST(NeighborList, PairsAndWallsMatchBruteForce) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Particles p = random_particles(700, seed);
    const WallSet walls = box_with_bar();
    NeighborSearch nb(0.002);
    nb.rebuild(p, walls);
    std::set<IdPair> brute;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j)
        if (norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j] + 0.002)
          brute.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    EXPECT_EQ(listed_pairs(p, nb.pairs), brute) << "seed " << seed;
    EXPECT_GT(brute.size(), 500u);  // the configuration is dense enough to mean something

    std::set<std::pair<std::int64_t, std::uint32_t>> brute_walls, listed_walls;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      for (std::uint32_t k = 0; k < walls.size(); ++k)
        if (walls.closest(k, p.x[i]).distance < p.radius[i] + 0.002)
          brute_walls.insert({p.id[i], k});
      for (std::uint32_t e = nb.walls.row_start[i]; e < nb.walls.row_start[i + 1]; ++e)
        listed_walls.insert({p.id[i], nb.walls.element[e]});
    }
    EXPECT_EQ(listed_walls, brute_walls);
    EXPECT_GT(brute_walls.size(), 50u);

    // The transpose lists every entry once, under its partner, ascending.
    std::vector<int> seen(nb.pairs.entries(), 0);
    for (std::uint32_t j = 0; j < p.size(); ++j)
      for (std::uint32_t c = nb.pairs.col_start[j]; c < nb.pairs.col_start[j + 1]; ++c) {
        const std::uint32_t e = nb.pairs.col_entry[c];
        EXPECT_EQ(nb.pairs.partner[e], j);
        if (c > nb.pairs.col_start[j]) {
          EXPECT_LT(nb.pairs.col_entry[c - 1], e);
        }
        ++seen[e];
      }
    for (int s : seen)
      EXPECT_EQ(s, 1);
  }
}

TEST(NeighborList, FirstReactionRowOfEachBlockIsItsLowestRowWithAPartnerInIt) {
  Particles p = random_particles(700, 4);
  NeighborSearch nb(0.002);
  nb.rebuild(p, box_with_bar());
  const std::uint32_t n = std::uint32_t(p.size()),
                      blocks = (n + kParticlesPerBlock - 1) / kParticlesPerBlock;
  std::vector<std::uint32_t> lowest(blocks, n);
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t e = nb.pairs.row_start[i]; e < nb.pairs.row_start[i + 1]; ++e) {
      std::uint32_t& l = lowest[nb.pairs.partner[e] / kParticlesPerBlock];
      l = std::min(l, i);
    }
  EXPECT_EQ(nb.first_reaction_rows(), lowest);
  // The force pass gathers a block early only from rows below it: some
  // blocks' reactions start rows before them, in the blocks before.
  std::size_t from_before = 0;
  for (std::uint32_t b = 0; b < blocks; ++b)
    from_before += lowest[b] < b * kParticlesPerBlock;
  EXPECT_GT(from_before, blocks / 2);
}

TEST(NeighborList, StaysValidWhileParticlesMoveLessThanHalfTheSkin) {
  Particles p = random_particles(500, 7);
  const WallSet walls = box_with_bar();
  const double skin = 0.002;
  NeighborSearch nb(skin);
  nb.rebuild(p, walls);
  Rng rng(99);
  for (std::size_t i = 0; i < p.size(); ++i) {  // each moves 0.99 * skin/2
    Vec3 d{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    p.x[i] += d * (0.99 * 0.5 * skin / norm(d));
  }
  EXPECT_FALSE(nb.needs_rebuild(p, walls));
  const auto listed = listed_pairs(p, nb.pairs);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j]) {
        EXPECT_TRUE(listed.count({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])}));
      }
  p.x[0].x += skin;  // now one moved too far
  EXPECT_TRUE(nb.needs_rebuild(p, walls));
}

TEST(NeighborList, DisplacementCountsOnlyTheOwnedParticlesOfAShare) {
  Particles p = random_particles(300, 5);
  const WallSet walls = box_with_bar();
  NeighborSearch nb(0.002);
  EXPECT_EQ(nb.max_displacement2(p, 0, p.size()), INFINITY);  // before the first build
  nb.rebuild(p, walls);
  p.x[10].y += 3e-4;  // a rank's own particle
  p.x[20].z -= 5e-4;  // a ghost: its owner measures it
  std::vector<std::uint8_t> owned(p.size(), 1);
  owned[20] = 0;
  EXPECT_NEAR(nb.max_displacement2(p, 0, p.size()), 25e-8, 1e-18);
  EXPECT_NEAR(nb.max_displacement2(p, 0, p.size(), owned.data()), 9e-8, 1e-18);
  EXPECT_EQ(nb.max_displacement2(p, 11, p.size(), owned.data()), 0.0);  // a block without it
  EXPECT_NEAR(nb.max_displacement2(p, 0, 11, owned.data()), 9e-8, 1e-18);
}

TEST(NeighborList, SpringsSurviveRebuildAndReordering) {
  Particles p = random_particles(400, 11);
  const WallSet walls = box_with_bar();
  NeighborSearch nb(0.002);
  nb.rebuild(p, walls);
  // A spring per entry that encodes its pair: +(id_i - id_j) along x, from
  // the lower index's view; and one per wall entry.
  std::map<IdPair, double> expect;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nb.pairs.row_start[i]; e < nb.pairs.row_start[i + 1]; ++e) {
      const std::uint32_t j = nb.pairs.partner[e];
      nb.pairs.spring[e] = {double(p.id[i] - p.id[j]), 0, 0};
      expect[{p.id[i], p.id[j]}] = double(p.id[i] - p.id[j]);
    }
  std::map<std::pair<std::int64_t, std::uint32_t>, double> expect_walls;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nb.walls.row_start[i]; e < nb.walls.row_start[i + 1]; ++e) {
      nb.walls.spring[e] = {0, 0, double(p.id[i])};
      expect_walls[{p.id[i], nb.walls.element[e]}] = double(p.id[i]);
    }
  // A rebuild without motion keeps every spring where it was.
  nb.rebuild(p, walls);
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nb.walls.row_start[i]; e < nb.walls.row_start[i + 1]; ++e)
      ASSERT_EQ(nb.walls.spring[e].z, expect_walls.at({p.id[i], nb.walls.element[e]}));
  // Mirror the configuration in x: every distance between particles stays,
  // the order by cell changes completely, and pairs flip their order.
  for (Vec3& x : p.x)
    x.x = 0.2 - x.x;
  nb.rebuild(p, WallSet{});
  std::size_t checked = 0, flipped = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nb.pairs.row_start[i]; e < nb.pairs.row_start[i + 1]; ++e) {
      const std::uint32_t j = nb.pairs.partner[e];
      // Seen from i now: +(id_i - id_j), whichever order the pair had before.
      ASSERT_EQ(nb.pairs.spring[e].x, double(p.id[i] - p.id[j]));
      flipped += expect.count({p.id[i], p.id[j]}) == 0;
      ++checked;
    }
  EXPECT_EQ(checked, expect.size());
  EXPECT_GT(flipped, 10u);  // the test did exercise the sign flip (27 of 352 pairs)
}

}  // namespace
}  // namespace demix
