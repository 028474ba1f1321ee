// The force pass's column tables: one buffer, columns by name, and a layout
// that always points into the table's own buffer (after growing, copying,
// moving); the workspace's buffers freed before a list rebuild; the threads'
// split of the pass's loops by cost and by their measured speed.
#include "demix/engine/force_workspace.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace demix {
namespace {

TEST(ColumnTable, CountsTheColumnsItsLayoutTakes) {
  EXPECT_EQ(ColumnTable<ContactResults>::kColumns, 10u);
  EXPECT_EQ(ColumnTable<PairColumns>::kColumns, 19u);
  EXPECT_EQ(ColumnTable<WallColumns>::kColumns, 20u);
  EXPECT_EQ(ColumnTable<ReactionColumns>::kColumns, 6u);
}

TEST(ColumnTable, ColumnsAreDisjointRowsOfOneBuffer) {
  ColumnTable<PairColumns> t;
  t.reserve(5);
  ASSERT_GE(t.capacity(), 5u);
  const PairColumns& c = t.columns();
  // In the layout's order, one capacity apart.
  const double* cols[] = {c.d.x,
                          c.d.y,
                          c.d.z,
                          c.d2,
                          c.radius_i,
                          c.radius_j,
                          c.spring_in.x,
                          c.spring_in.y,
                          c.spring_in.z,
                          c.out.force.x,
                          c.out.force.y,
                          c.out.force.z,
                          c.out.arm_cross.x,
                          c.out.arm_cross.y,
                          c.out.arm_cross.z,
                          c.out.spring.x,
                          c.out.spring.y,
                          c.out.spring.z,
                          c.out.overlap_ratio};
  for (std::size_t k = 1; k < std::size(cols); ++k)
    EXPECT_EQ(cols[k] - cols[k - 1], std::ptrdiff_t(t.capacity())) << "column " << k;
  EXPECT_EQ(t.bytes(), ColumnTable<PairColumns>::kColumns * t.capacity() * sizeof(double));
}

TEST(ColumnTable, LayoutFollowsTheBufferThroughGrowthCopyAndMove) {
  ColumnTable<ReactionColumns> a;
  a.reserve(4);
  a.columns().torque.store(3, Vec3{1, 2, 3});
  a.reserve(1000);  // grows: contents not kept, layout renewed
  a.columns().torque.store(999, Vec3{4, 5, 6});
  EXPECT_EQ(a.columns().torque.load(999), (Vec3{4, 5, 6}));

  ColumnTable<ReactionColumns> b = a;  // a copy has its own buffer
  a.columns().torque.store(999, Vec3{7, 8, 9});
  EXPECT_EQ(b.columns().torque.load(999), (Vec3{4, 5, 6}));
  EXPECT_NE(b.columns().force.x, a.columns().force.x);

  const double* buffer = a.columns().force.x;
  ColumnTable<ReactionColumns> c = std::move(a);  // a move takes the buffer
  EXPECT_EQ(c.columns().force.x, buffer);
  EXPECT_EQ(c.columns().torque.load(999), (Vec3{7, 8, 9}));
  EXPECT_EQ(a.capacity(), 0u);
  EXPECT_EQ(a.bytes(), 0u);

  b = c;  // copy-assigned: c's values in b's own buffer
  EXPECT_EQ(b.columns().torque.load(999), (Vec3{7, 8, 9}));
  EXPECT_NE(b.columns().force.x, c.columns().force.x);
  b = std::move(c);
  EXPECT_EQ(b.columns().force.x, buffer);
}

TEST(ForceWorkspace, ReleaseFreesEveryBuffer) {
  // Before a list rebuild the step frees the pass's buffers so that the two
  // peaks of memory do not add: nothing may stay allocated (a vector's
  // `= {}` would keep its capacity).
  ForceWorkspace ws;
  ws.ensure_threads(2);
  ws.block(0).reserve_pairs(100);
  ws.block(1).reserve_walls(100);
  ws.reserve_entries(1000);
  ws.records(1000);
  ASSERT_GT(ws.memory_bytes(), 1000u * 52u);
  ws.release();
  EXPECT_EQ(ws.memory_bytes(), 0u);
}

}  // namespace
}  // namespace demix

namespace demix {
namespace {

/// A split of 10 blocks of 64 particles (the last of 40), block b costing
/// b + 1: the later blocks cost more, as a half list's reactions do.
ForceWorkspace::LoopSplit uneven_split() {
  ForceWorkspace::LoopSplit s;
  s.block = 64;
  s.particles = 9 * 64 + 40;
  s.cost.assign(1, 0.0);
  for (int b = 0; b < 10; ++b)
    s.cost.push_back(s.cost.back() + (b + 1));
  return s;
}

/// The cost of particles [a, b) of the split (even within a block).
double cost_of(const ForceWorkspace::LoopSplit& s, std::uint32_t a, std::uint32_t b) {
  double c = 0.0;
  for (std::uint32_t i = a; i < b; ++i) {
    const std::uint32_t blk = i / s.block;
    const std::uint32_t in_block = std::min(s.particles, (blk + 1) * s.block) - blk * s.block;
    c += (s.cost[blk + 1] - s.cost[blk]) / in_block;
  }
  return c;
}

TEST(LoopSplit, ThreadsTakeContiguousRangesOfEqualCost) {
  for (int threads : {1, 2, 3, 5}) {
    ForceWorkspace::LoopSplit s = uneven_split();
    s.prepare(threads);
    EXPECT_EQ(s.edge(0, threads), 0u);
    EXPECT_EQ(s.edge(threads, threads), s.particles);
    for (int t = 0; t < threads; ++t) {
      const std::uint32_t a = s.edge(t, threads), b = s.edge(t + 1, threads);
      ASSERT_LE(a, b);
      // Within one particle's cost (the last block's 10 / 40) of the share.
      EXPECT_NEAR(cost_of(s, a, b), s.cost.back() / threads, 10.0 / 40.0) << t << " of " << threads;
    }
  }
}

TEST(LoopSplit, ASlowerThreadTakesLess) {
  ForceWorkspace::LoopSplit s = uneven_split();
  // Thread 0 takes twice as long for the same cost, pass after pass: its
  // share goes to a third.
  for (int pass = 0; pass < 40; ++pass) {
    s.prepare(2);
    const double c0 = cost_of(s, 0, s.edge(1, 2)), c1 = cost_of(s, s.edge(1, 2), s.particles);
    s.timed(0, 2e-6 * c0);
    s.timed(1, 1e-6 * c1);
    s.learn();
  }
  s.prepare(2);
  EXPECT_NEAR(cost_of(s, 0, s.edge(1, 2)) / s.cost.back(), 1.0 / 3.0, 0.01);
  // A team of another size starts even again.
  s.prepare(3);
  for (int t = 0; t < 3; ++t)
    EXPECT_NEAR(cost_of(s, s.edge(t, 3), s.edge(t + 1, 3)), s.cost.back() / 3, 10.0 / 40.0);
}

}  // namespace
}  // namespace demix
