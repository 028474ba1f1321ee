// The force pass's two forms of one computation give the same bits, on
// random blocks: the pair listing's reference (scalar) form and its AVX-512
// form, and each contact kernel's vectorised loop and the same kernel run
// one contact at a time (its scalar form), for every contact law, without
// and with the edge corrections of either integrator (contact/step_edges.hpp;
// every other contact placed near an edge, so that they act).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "demix/core/rng.hpp"
#include "demix/engine/detail/force_kernels.hpp"
#include "engine_fixture.hpp"

namespace demix {
namespace {

using Block = ForceWorkspace::Block;

/// n spheres of radius 5-15 mm placed at random in a cube sized so that
/// each has a few listed neighbours, about half of them touching, with
/// random velocities and spins; sorted by cell by a list build, and random
/// springs on every pair entry (some large enough to slide).
struct RandomBed {
  Particles p;
  NeighborSearch nb{2e-3};
  explicit RandomBed(std::uint64_t seed, std::size_t n = 600) {
    Rng rng(seed);
    const double side = 0.021 * std::cbrt(double(n));  // m
    const auto u = [&](double s) {
      return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)};
    };
    for (std::size_t i = 0; i < n; ++i)
      p.add(std::int64_t(i), rng.uniform(0.005, 0.015), 2500.0,
            Vec3{side, side, side} * 0.5 + u(0.5 * side), u(1.0), u(50.0));
    nb.rebuild(p, WallSet{});
    for (Vec3& s : nb.pairs.spring)
      s = u(rng.uniform(0.0, 1.0) < 0.5 ? 1e-5 : 1e-3);
  }
};

bool same_bits(const double* a, const double* b, std::size_t n) {
  return n == 0 || std::memcmp(a, b, n * sizeof(double)) == 0;
}
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b, std::size_t n) {
  return n == 0 || std::memcmp(a.data(), b.data(), n * sizeof(T)) == 0;
}
bool same_bits(const Vec3Columns& a, const Vec3Columns& b, std::size_t n) {
  return same_bits(a.x, b.x, n) && same_bits(a.y, b.y, n) && same_bits(a.z, b.z, n);
}
bool same_bits(const ContactResults& a, const ContactResults& b, std::size_t n) {
  return same_bits(a.force, b.force, n) && same_bits(a.arm_cross, b.arm_cross, n) &&
         same_bits(a.spring, b.spring, n) && same_bits(a.overlap_ratio, b.overlap_ratio, n);
}

#if DEMIX_AVX512_LISTING
TEST(ForcePaths, PairListingAvx512MatchesTheScalarFormBitForBit) {
  std::size_t touching = 0, apart = 0, blocks = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RandomBed bed(seed);
    const std::uint32_t n = std::uint32_t(bed.p.size());
    const std::uint32_t entries = bed.nb.pairs.row_start[n];
    Rng rng(100 + seed);
    // Blocks of random start and length (1 to 100 rows: runs of eight
    // entries that cross rows, and short tails), and the whole set.
    for (int k = 0; k <= 40; ++k, ++blocks) {
      std::uint32_t i0 = 0, i1 = n;
      if (k < 40) {
        i0 = std::uint32_t(rng.uniform(0.0, double(n) - 1e-9));
        i1 = std::min(n, i0 + 1 + std::uint32_t(rng.uniform(0.0, 100.0 - 1e-9)));
      }
      const std::size_t listed = bed.nb.pairs.row_start[i1] - bed.nb.pairs.row_start[i0];
      PairList scalar_list = bed.nb.pairs, avx_list = bed.nb.pairs;
      std::vector<std::uint32_t> scalar_slot(entries, 0xdeadbeefu), avx_slot = scalar_slot;
      Block a, b;
      a.reserve_pairs(listed + 8);
      b.reserve_pairs(listed + 8);
      const std::size_t nc = detail::list_touching_pairs_scalar(bed.p, scalar_list, i0, i1, a,
                                                                scalar_slot.data(), entries);
      ForceWorkspace ws;
      ParticleRecords records = ws.records(n);
      // Every other block with the large beds' prefetches, which read the
      // partners of entries up to the list's end: hints only, the same lists.
      records.prefetch_ahead = k % 2 ? 16 : 0;
      detail::fill_records(bed.p, records, 0, n);
      const std::size_t nc_avx = detail::list_touching_pairs_avx512(
          avx_list, bed.nb.entry_rows().data(), records, i0, i1, b, avx_slot.data(), entries);
      ASSERT_EQ(nc_avx, nc) << "rows " << i0 << "-" << i1;
      touching += nc, apart += listed - nc;
      EXPECT_TRUE(same_bits(a.pair_i, b.pair_i, nc));
      EXPECT_TRUE(same_bits(a.pair_j, b.pair_j, nc));
      EXPECT_TRUE(same_bits(a.pair_entry, b.pair_entry, nc));
      const PairColumns ca = a.pair.columns(), cb = b.pair.columns();
      EXPECT_TRUE(same_bits(ca.d, cb.d, nc)) << "rows " << i0 << "-" << i1;
      EXPECT_TRUE(same_bits(ca.d2, cb.d2, nc));
      EXPECT_TRUE(same_bits(ca.radius_i, cb.radius_i, nc));
      EXPECT_TRUE(same_bits(ca.radius_j, cb.radius_j, nc));
      EXPECT_TRUE(same_bits(ca.spring_in, cb.spring_in, nc));
      EXPECT_TRUE(same_bits(scalar_slot, avx_slot, entries)) << "rows " << i0 << "-" << i1;
      EXPECT_TRUE(same_bits(scalar_list.spring, avx_list.spring, entries))
          << "rows " << i0 << "-" << i1;
    }
  }
  // Both outcomes of the test, in quantity.
  EXPECT_GT(touching, 2000u);
  EXPECT_GT(apart, 2000u);
  EXPECT_GT(blocks, 100u);
}
#else
TEST(ForcePaths, PairListingAvx512MatchesTheScalarFormBitForBit) {
  GTEST_SKIP() << "this build has no AVX-512 listing (it lists with the scalar form only)";
}
#endif

/// Copies row c of a's pair inputs to row 0 of one.
void copy_pair(Block& a, std::size_t c, Block& one) {
  const PairColumns from = a.pair.columns(), to = one.pair.columns();
  to.d.store(0, from.d.load(c));
  to.d2[0] = from.d2[c];
  to.radius_i[0] = from.radius_i[c];
  to.radius_j[0] = from.radius_j[c];
  to.spring_in.store(0, from.spring_in.load(c));
  one.pair_i[0] = a.pair_i[c], one.pair_j[0] = a.pair_j[c];
}

/// Every `stride`-th of the nc listed pairs moved within the steps in which
/// a contact starts or ends (or about to): overlaps below 1e-5 m, less than
/// the approach of one step at most of the bed's speeds (up to 1.7 m/s, and
/// up to 0.9 m/s of spin at the contact).
void place_near_edges(const PairColumns& in, std::size_t nc, std::size_t stride,
                      std::uint64_t seed) {
  Rng rng(seed);
  for (std::size_t c = 0; c < nc; c += stride) {
    const double rs = in.radius_i[c] + in.radius_j[c], dist = std::sqrt(in.d2[c]);
    const Vec3 d = in.d.load(c) * ((rs - rng.uniform(0.0, 1e-5)) / dist);
    in.d.store(c, d);
    in.d2[c] = norm2(d);
  }
}

/// The three laws with the edge corrections of `sampling`.
std::vector<contact::ContactLaw> laws(contact::StepSampling sampling) {
  return {test::paper_law(sampling), test::hooke_law(sampling), test::hertz_mindlin_law(sampling)};
}

constexpr contact::StepSampling kSamplings[] = {contact::StepSampling::kUncorrected,
                                                contact::StepSampling::kPredicted,
                                                contact::StepSampling::kKickDrift};

/// The number of the n contacts whose results differ between a and b.
std::size_t count_differing(const ContactResults& a, const ContactResults& b, std::size_t n) {
  std::size_t k = 0;
  for (std::size_t c = 0; c < n; ++c)
    k += !same_bits(a.from(c), b.from(c), 1);
  return k;
}

/// A copy of the n results of `from`.
ColumnTable<ContactResults> copy_results(const ContactResults& from, std::size_t n) {
  ColumnTable<ContactResults> t;
  t.reserve(n);
  const ContactResults to = t.columns();
  for (std::size_t c = 0; c < n; ++c) {
    to.force.store(c, from.force.load(c));
    to.arm_cross.store(c, from.arm_cross.load(c));
    to.spring.store(c, from.spring.load(c));
    to.overlap_ratio[c] = from.overlap_ratio[c];
  }
  return t;
}

TEST(ForcePaths, PairKernelLoopMatchesOneContactAtATimeForEveryLaw) {
  const RandomBed bed(7, 800);
  const std::uint32_t n = std::uint32_t(bed.p.size());
  const double dt = 2e-5;
  for (contact::StepSampling sampling : kSamplings) {
    const std::vector<contact::ContactLaw> corrected = laws(sampling),
                                           plain = laws(contact::StepSampling::kUncorrected);
    for (std::size_t l = 0; l < corrected.size(); ++l) {
      const contact::ContactLaw& law = corrected[l];
      PairList pl = bed.nb.pairs;
      std::vector<std::uint32_t> slot(pl.entries());
      Block all, one;
      all.reserve_pairs(pl.entries() + 8);
      one.reserve_pairs(1);
      const std::size_t nc =
          detail::list_touching_pairs_scalar(bed.p, pl, 0, n, all, slot.data(), pl.entries());
      ASSERT_GT(nc, 1000u);
      place_near_edges(all.pair.columns(), nc, 2, 11);
      ColumnTable<ReactionColumns> reactions, reaction;
      reactions.reserve(nc);
      reaction.reserve(1);
      detail::run_pair_kernel(plain[l], bed.p, nc, dt, all, reactions.columns());
      const ColumnTable<ContactResults> plain_out = copy_results(all.pair.columns().out, nc);
      detail::run_pair_kernel(law, bed.p, nc, dt, all, reactions.columns());
      const ContactResults out = all.pair.columns().out;
      const ReactionColumns rs = reactions.columns();
      // With the corrections on, the edges are exercised: measured, 20 %
      // of the pairs differ from the uncorrected law (hooke: 42 %).
      const std::size_t edged = count_differing(out, plain_out.columns(), nc);
      if (sampling != contact::StepSampling::kUncorrected) {
        EXPECT_GT(edged, nc / 10) << contact::law_name(law);
      }
      std::size_t differ = 0;
      for (std::size_t c = 0; c < nc; ++c) {
        copy_pair(all, c, one);
        detail::run_pair_kernel(law, bed.p, 1, dt, one, reaction.columns());
        const ContactResults o = one.pair.columns().out;
        const ReactionColumns r = reaction.columns();
        differ += !(same_bits(o, out.from(c), 1) && same_bits(r.force, rs.force.from(c), 1) &&
                    same_bits(r.torque, rs.torque.from(c), 1));
      }
      EXPECT_EQ(differ, 0u) << contact::law_name(law) << " sampling " << int(sampling) << ": of "
                            << nc << " pairs";
    }
  }
}

/// The largest difference of a and b's Vec3 columns over n rows, in
/// units of each row's |a| (0 where both are zero).
double max_relative(const Vec3Columns& a, const Vec3Columns& b, std::size_t n) {
  double worst = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const Vec3 x = a.load(c), y = b.load(c);
    const double scale = norm(x);
    for (int k = 0; k < 3; ++k)
      if (x[k] != y[k]) worst = std::max(worst, std::abs(x[k] - y[k]) / scale);
  }
  return worst;
}

// The force pass's own kernel for a law (the paper law with AVX-512: fast
// reciprocals and inverse square roots, engine/paper_pair_kernel.cpp) gives
// the generic kernel's results (the scalar law's, IEEE operations) to
// round-off: every component within 1e-12 of its vector's length, for
// sticking and sliding pairs, with and without the edge corrections. The
// fast operations are within a few units in the last place (2e-16
// relative); the bound leaves room for the cancellations of the law (the
// normal force of a pair near release is a difference of two large terms).
TEST(ForcePaths, OwnPairKernelIsTheGenericKernelToRoundOff) {
  if (!DEMIX_AVX512_LISTING) GTEST_SKIP() << "this build has no kernel of its own for any law";
  const RandomBed bed(17, 800);
  const std::uint32_t n = std::uint32_t(bed.p.size());
  const double dt = 2e-5;
  for (contact::StepSampling sampling : kSamplings) {
    const contact::ContactLaw law = test::paper_law(sampling);
    PairList pl = bed.nb.pairs;
    std::vector<std::uint32_t> slot(pl.entries());
    Block b;
    b.reserve_pairs(pl.entries() + 8);
    const std::size_t nc =
        detail::list_touching_pairs_scalar(bed.p, pl, 0, n, b, slot.data(), pl.entries());
    ASSERT_GT(nc, 1000u);
    const PairColumns in = b.pair.columns();
    place_near_edges(in, nc, 3, 5);
    ColumnTable<ReactionColumns> exact_r, fast_r;
    exact_r.reserve(nc), fast_r.reserve(nc);
    detail::run_pair_kernel_generic(law, bed.p, nc, dt, b, exact_r.columns());
    const ColumnTable<ContactResults> exact = copy_results(b.pair.columns().out, nc);
    detail::run_pair_kernel(law, bed.p, nc, dt, b, fast_r.columns());
    const ContactResults e = exact.columns(), f = b.pair.columns().out;
    std::size_t sliding = 0, differing = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      const Vec3 force = e.force.load(c), nrm = in.d.load(c) * (1.0 / std::sqrt(in.d2[c]));
      const double fn = dot(force, nrm);
      sliding += fn > 0.0 && norm(force - fn * nrm) >= (1.0 - 1e-9) * 0.5 * fn;
      differing += !same_bits(e.from(c), f.from(c), 1);
      const double ratio = e.overlap_ratio[c];
      EXPECT_EQ(f.overlap_ratio[c], ratio) << "pair " << c;  // an IEEE division in both
    }
    const char* name = sampling == contact::StepSampling::kUncorrected ? "uncorrected"
                       : sampling == contact::StepSampling::kPredicted ? "predicted"
                                                                       : "kick-drift";
    EXPECT_GT(sliding, nc / 10) << name;
    EXPECT_LT(sliding, nc - nc / 10) << name;
    const double kBound = 1e-12;
    EXPECT_LE(max_relative(e.force, f.force, nc), kBound) << name;
    EXPECT_LE(max_relative(e.arm_cross, f.arm_cross, nc), kBound) << name;
    EXPECT_LE(max_relative(e.spring, f.spring, nc), kBound) << name;
    EXPECT_LE(max_relative(exact_r.columns().force, fast_r.columns().force, nc), kBound) << name;
    EXPECT_LE(max_relative(exact_r.columns().torque, fast_r.columns().torque, nc), kBound) << name;
    std::printf(
        "%s: %zu pairs, %zu sliding, %zu not bit-identical; worst |dF|/|F| %.2e, "
        "spring %.2e\n",
        name, nc, sliding, differing, max_relative(e.force, f.force, nc),
        max_relative(e.spring, f.spring, nc));
  }
}

TEST(ForcePaths, WallKernelLoopMatchesOneContactAtATimeForEveryLaw) {
  const RandomBed bed(8, 800);
  const double dt = 2e-5;
  Rng rng(9);
  const std::size_t nw = 1000;
  Block all, one;
  all.reserve_walls(nw);
  one.reserve_walls(1);
  // Random wall contacts: any particle, normal, overlap (up to 5 % of the
  // radius; every other one below 1e-5 m, within the steps in which a
  // contact starts or ends), wall velocity and spring.
  const WallColumns in = all.wall.columns();
  for (std::size_t c = 0; c < nw; ++c) {
    const auto i = std::uint32_t(rng.uniform(0.0, double(bed.p.size()) - 1e-9));
    const Vec3 n{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    in.normal.store(c, n * (1.0 / norm(n)));
    in.overlap[c] = c % 2 == 0 ? rng.uniform(0.0, 1e-5) : rng.uniform(0.0, 0.05) * bed.p.radius[i];
    in.velocity.store(c, Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    const double s = rng.uniform(0.0, 1.0) < 0.5 ? 1e-5 : 1e-3;
    in.spring_in.store(c, Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)});
    all.wall_i[c] = i;
  }
  for (contact::StepSampling sampling : kSamplings) {
    const std::vector<contact::ContactLaw> corrected = laws(sampling),
                                           plain = laws(contact::StepSampling::kUncorrected);
    for (std::size_t l = 0; l < corrected.size(); ++l) {
      const contact::ContactLaw& law = corrected[l];
      detail::run_wall_kernel(plain[l], bed.p, nw, dt, all);
      const ColumnTable<ContactResults> plain_out = copy_results(all.wall.columns().out, nw);
      detail::run_wall_kernel(law, bed.p, nw, dt, all);
      const ContactResults out = all.wall.columns().out;
      // Measured: 23 % of the contacts differ from the uncorrected law
      // (hooke: 44 %).
      const std::size_t edged = count_differing(out, plain_out.columns(), nw);
      if (sampling != contact::StepSampling::kUncorrected) {
        EXPECT_GT(edged, nw / 10) << contact::law_name(law);
      }
      const WallColumns to = one.wall.columns();
      std::size_t differ = 0;
      for (std::size_t c = 0; c < nw; ++c) {
        to.normal.store(0, in.normal.load(c));
        to.overlap[0] = in.overlap[c];
        to.velocity.store(0, in.velocity.load(c));
        to.spring_in.store(0, in.spring_in.load(c));
        one.wall_i[0] = all.wall_i[c];
        detail::run_wall_kernel(law, bed.p, 1, dt, one);
        const ContactResults o = one.wall.columns().out;
        differ += !same_bits(o, out.from(c), 1);
      }
      EXPECT_EQ(differ, 0u) << contact::law_name(law) << " sampling " << int(sampling) << ": of "
                            << nw << " wall contacts";
    }
  }
}

}  // namespace
}  // namespace demix
