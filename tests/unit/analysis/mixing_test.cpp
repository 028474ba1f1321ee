// Tests of the mixing parameters Π (Eqs. 3-7) and P_B (Eqs. 8-9).
#include "demix/analysis/mixing.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

constexpr double kRv = 0.03;

struct Config {
  std::vector<Vec3> x, v;
};

/// Uniform random positions in [0, L]^3 (with L = lx, ly, lz) and velocities
/// with components uniform in [-vmax, vmax].
Config random_config(std::size_t n, Vec3 box, double vmax, std::uint64_t seed) {
  Rng rng(seed);
  Config c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back({rng.uniform(0, box.x), rng.uniform(0, box.y), rng.uniform(0, box.z)});
    c.v.push_back({rng.uniform(-vmax, vmax), rng.uniform(-vmax, vmax), rng.uniform(-vmax, vmax)});
  }
  return c;
}

/// A polydisperse packing: radii uniform in [0.005, 0.015] m, placed at random
/// without overlap (random sequential addition) in a 0.2 x 0.3 x 0.2 m box.
Config polydisperse_config(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  Config c;
  std::vector<double> r;
  while (c.x.size() < n) {
    const double ri = rng.uniform(0.005, 0.015);
    const Vec3 xi{rng.uniform(ri, 0.2 - ri), rng.uniform(ri, 0.3 - ri), rng.uniform(ri, 0.2 - ri)};
    bool free = true;
    for (std::size_t j = 0; j < c.x.size() && free; ++j)
      free = norm(xi - c.x[j]) >= ri + r[j];
    if (!free) continue;
    c.x.push_back(xi);
    r.push_back(ri);
    c.v.push_back({rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)});
  }
  return c;
}

/// Eq. 4 by its definition: O(N^2), j in index order.
std::vector<Vec3> brute_force_local_mean(const Config& c, double r_v,
                                         std::vector<std::uint32_t>* counts = nullptr) {
  std::vector<Vec3> mean(c.x.size());
  if (counts) counts->assign(c.x.size(), 0);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    Vec3 sum{};
    std::uint32_t count = 0;
    for (std::size_t j = 0; j < c.x.size(); ++j) {
      if (norm2(c.x[j] - c.x[i]) <= r_v * r_v) {
        sum += c.v[j];
        ++count;
      }
    }
    mean[i] = {sum.x / count, sum.y / count, sum.z / count};
    if (counts) (*counts)[i] = count;
  }
  return mean;
}

TEST(Mixing, DyadicRigidTranslationIsExactlyZero) {
  // All v = u with dyadic components: each neighbour sum is exactly count * u
  // and the division gives exactly u, so every v' is exactly 0.
  Config c = random_config(2000, {0.2, 0.2, 0.2}, 0.0, 11);
  for (auto& v : c.v)
    v = {0.25, -0.5, 1.0};
  MixingMeter m(kRv);
  const MixingResult r = m.measure(c.x, c.v);
  EXPECT_EQ(r.pi, 0.0);
  EXPECT_EQ(r.n, 2000u);
}

TEST(Mixing, RigidTranslationIsZeroToRoundOff) {
  // A generic u: the recursive sum of `count` copies of u_k is within
  // (count - 1) eps |u_k| of count u_k (Higham, Accuracy and Stability, 4.2), and
  // the division adds eps/2: |V_k - u_k| <= count eps |u_k|, hence Π_k too.
  Config c = random_config(3000, {0.2, 0.2, 0.2}, 0.0, 12);
  const Vec3 u{0.012345678901, -0.0345, 0.0071};
  for (auto& v : c.v)
    v = u;
  MixingMeter m(kRv);
  const MixingResult r = m.measure(c.x, c.v);
  std::uint32_t max_count = 0;
  for (const auto k : m.neighbour_count())
    max_count = std::max(max_count, k);
  ASSERT_GT(max_count, 10u);  // the configuration really has neighbours
  EXPECT_LE(r.pi_x, max_count * DBL_EPSILON * std::abs(u.x));
  EXPECT_LE(r.pi_y, max_count * DBL_EPSILON * std::abs(u.y));
  EXPECT_LE(r.pi_z, max_count * DBL_EPSILON * std::abs(u.z));
}

TEST(Mixing, ParticlesFartherApartThanRvHaveNoFluctuation) {
  // A lattice of spacing 0.05 m > R_V: each particle is alone in its sphere,
  // V_i = v_i / 1 = v_i exactly and Π = 0 exactly, whatever the velocities.
  Config c;
  Rng rng(3);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 5; ++k) {
        c.x.push_back({0.02 + 0.05 * i, 0.02 + 0.05 * j, 0.02 + 0.05 * k});
        c.v.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
      }
  MixingMeter m(kRv);
  const MixingResult r = m.measure(c.x, c.v);
  EXPECT_EQ(r.pi, 0.0);
  for (const auto k : m.neighbour_count())
    EXPECT_EQ(k, 1u);
}

TEST(Mixing, OppositePairsGiveKnownPi) {
  // Four pairs 0.01 m apart (< R_V) with velocities +u and -u, the pairs 0.1 m
  // apart (> R_V), plus two lone particles with arbitrary velocities:
  //   pair members: V = (u - u)/2 = 0, v' = +-u;  lone ones: V = v, v' = 0.
  //   Π_k^2 = (8 u_k^2 + 2 * 0) / 10, so with u = (0.3, -0.1, 0.2) m/s:
  //   Π_x^2 = 0.072, Π_y^2 = 0.008, Π_z^2 = 0.032, Π^2 = 0.112.
  const Vec3 u{0.3, -0.1, 0.2};
  Config c;
  for (int p = 0; p < 4; ++p) {
    const Vec3 base{0.05 + 0.1 * p, 0.05, 0.05};
    c.x.push_back(base);
    c.v.push_back(u);
    c.x.push_back(base + Vec3{0.004, 0.006, -0.005});  // |d| = 0.0087 m
    c.v.push_back(-u);
  }
  c.x.push_back({0.05, 0.3, 0.05});
  c.v.push_back({5, 6, 7});
  c.x.push_back({0.25, 0.3, 0.25});
  c.v.push_back({-1, 2, -3});
  MixingMeter m(kRv);
  const MixingResult r = m.measure(c.x, c.v);
  // Round-off: each v'^2 carries eps/2 and the 10-term sum at most 9 eps/2
  // relative: 1e-14 relative is far above it and far below any wrong neighbour.
  EXPECT_NEAR(r.mean_sq.x, 0.072, 1e-14 * 0.072);
  EXPECT_NEAR(r.mean_sq.y, 0.008, 1e-14 * 0.008);
  EXPECT_NEAR(r.mean_sq.z, 0.032, 1e-14 * 0.032);
  EXPECT_NEAR(r.pi_x, std::sqrt(0.072), 1e-14);
  EXPECT_NEAR(r.pi, std::sqrt(0.112), 1e-14);
}

TEST(Mixing, ChainWithUnequalNeighbourhoods) {
  // x = 0, 0.02, 0.04 m on a line, R_V = 0.03: 0 sees {0,1}, 1 sees {0,1,2},
  // 2 sees {1,2}. v_x = 1, 0, -1: V_x = 1/2, 0, -1/2 (all exact), v'_x = 1/2,
  // 0, -1/2, Π_x^2 = (1/4 + 0 + 1/4) / 3 = 1/6, evaluated as 0.5 / 3.
  Config c;
  c.x = {{0.0, 0.1, 0.1}, {0.02, 0.1, 0.1}, {0.04, 0.1, 0.1}};
  c.v = {{1, 0, 0}, {0, 0, 0}, {-1, 0, 0}};
  MixingMeter m(kRv);
  const MixingResult r = m.measure(c.x, c.v);
  EXPECT_EQ(m.local_mean_velocity()[0], (Vec3{0.5, 0, 0}));
  EXPECT_EQ(m.local_mean_velocity()[1], (Vec3{0, 0, 0}));
  EXPECT_EQ(m.local_mean_velocity()[2], (Vec3{-0.5, 0, 0}));
  EXPECT_EQ(m.neighbour_count()[1], 3u);
  EXPECT_EQ(r.mean_sq.x, 0.5 / 3.0);
  EXPECT_EQ(r.pi_y, 0.0);
  EXPECT_EQ(r.pi_z, 0.0);
}

TEST(Mixing, RadiusBoundIsInclusive) {
  // |x_j - x_i| = R_V exactly (0.03 - 0 is exact) counts; one ulp more does not.
  MixingMeter m(kRv);
  const std::vector<Vec3> v = {{1, 0, 0}, {-1, 0, 0}};
  std::vector<Vec3> x = {{0.0, 0.0, 0.0}, {0.03, 0.0, 0.0}};
  EXPECT_EQ(m.measure(x, v).mean_sq.x, 1.0);
  EXPECT_EQ(m.neighbour_count()[0], 2u);
  x[1].x = std::nextafter(0.03, 1.0);
  EXPECT_EQ(m.measure(x, v).mean_sq.x, 0.0);
  EXPECT_EQ(m.neighbour_count()[0], 1u);
}

/// Checks the cell-based V_i and Π against the O(N^2) definition. The sums run
/// over the same neighbours in another order, so they differ by round-off only:
/// at most ~count eps max|v| per component (count < 300 here), 1e-12 max|v| is
/// far above that and far below a missing or extra neighbour (~max|v|/count).
void expect_matches_brute_force(const Config& c, double r_v) {
  std::vector<std::uint32_t> counts;
  const std::vector<Vec3> ref = brute_force_local_mean(c, r_v, &counts);
  double vmax = 0;
  for (const auto& v : c.v)
    vmax = std::max({vmax, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  MixingMeter m(r_v);
  const MixingResult r = m.measure(c.x, c.v);
  Vec3 sum_sq{};
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    ASSERT_EQ(m.neighbour_count()[i], counts[i]) << "particle " << i;
    for (int k = 0; k < 3; ++k)
      ASSERT_NEAR(m.local_mean_velocity()[i][k], ref[i][k], 1e-12 * vmax) << "particle " << i;
    const Vec3 f = c.v[i] - ref[i];
    sum_sq += Vec3{f.x * f.x, f.y * f.y, f.z * f.z};
  }
  const double n = static_cast<double>(c.x.size());
  EXPECT_NEAR(r.mean_sq.x, sum_sq.x / n, 1e-12 * r.mean_sq.x);
  EXPECT_NEAR(r.mean_sq.y, sum_sq.y / n, 1e-12 * r.mean_sq.y);
  EXPECT_NEAR(r.mean_sq.z, sum_sq.z / n, 1e-12 * r.mean_sq.z);
  EXPECT_NEAR(r.pi, std::sqrt((sum_sq.x + sum_sq.y + sum_sq.z) / n), 1e-12 * r.pi);
}

TEST(Mixing, CellsMatchBruteForceOnPolydispersePacking) {
  const Config c = polydisperse_config(600, 21);
  expect_matches_brute_force(c, kRv);
  expect_matches_brute_force(c, 0.011);  // many cells, few neighbours
  expect_matches_brute_force(c, 0.5);    // one cell holding all
}

TEST(Mixing, CellsMatchBruteForceOnDenseRandomCloud) {
  // ~150 neighbours per particle, as in a packed bed.
  expect_matches_brute_force(random_config(1500, {0.2, 0.1, 0.2}, 0.01, 22), kRv);
}

TEST(Mixing, CellsMatchBruteForceForSparseAndFlatBoxes) {
  // A particle 1 km away: the cell count is capped, the cells grow, the answer
  // is unchanged. And a flat bed (all y equal): one cell along y.
  Config far = random_config(400, {0.2, 0.2, 0.2}, 0.01, 23);
  far.x.push_back({1000.0, -300.0, 2000.0});
  far.v.push_back({1, 1, 1});
  expect_matches_brute_force(far, kRv);
  MixingMeter m(kRv);
  m.measure(far.x, far.v);
  const auto g = m.grid_cells();
  EXPECT_LE(g[0] * g[1] * g[2], 4 * far.x.size() + 64);

  Config flat = random_config(500, {0.2, 0.0, 0.2}, 0.01, 24);
  expect_matches_brute_force(flat, kRv);
}

TEST(Mixing, BitIdenticalForAnyThreadCount) {
  // 20000 particles: above the size from which the loop runs in parallel.
  const Config c = random_config(20000, {0.4, 0.2, 0.4}, 0.01, 31);
  const int saved = omp_get_max_threads();
  std::vector<MixingResult> results;
  std::vector<std::vector<Vec3>> means;
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    MixingMeter m(kRv);
    results.push_back(m.measure(c.x, c.v));
    means.emplace_back(m.local_mean_velocity().begin(), m.local_mean_velocity().end());
  }
  omp_set_num_threads(saved);
  for (std::size_t k = 1; k < results.size(); ++k) {
    EXPECT_EQ(std::memcmp(&results[k].mean_sq, &results[0].mean_sq, sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(&results[k].pi, &results[0].pi, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(means[k].data(), means[0].data(), means[0].size() * sizeof(Vec3)), 0);
  }
}

TEST(Mixing, ReusedMeterGivesTheSameAnswer) {
  const Config a = random_config(900, {0.2, 0.2, 0.2}, 0.01, 41);
  const Config b = random_config(300, {0.1, 0.3, 0.2}, 0.02, 42);
  MixingMeter fresh_a(kRv), fresh_b(kRv), reused(kRv);
  const MixingResult ra = fresh_a.measure(a.x, a.v), rb = fresh_b.measure(b.x, b.v);
  EXPECT_EQ(reused.measure(a.x, a.v).pi, ra.pi);
  EXPECT_EQ(reused.measure(b.x, b.v).pi, rb.pi);  // smaller after larger
  EXPECT_EQ(reused.measure(a.x, a.v).pi, ra.pi);
}

TEST(Mixing, EmptyAndBadInput) {
  MixingMeter m(kRv);
  const MixingResult r = m.measure({}, {});
  EXPECT_EQ(r.n, 0u);
  EXPECT_EQ(r.pi, 0.0);
  const std::vector<Vec3> x = {{0, 0, 0}, {NAN, 0, 0}}, v = {{0, 0, 0}, {0, 0, 0}};
  EXPECT_THROW(m.measure(x, v), std::invalid_argument);
  EXPECT_THROW(m.measure(std::span(x).first(1), v), std::invalid_argument);
  // A span wider than the largest double cannot be gridded.
  const std::vector<Vec3> wide = {{-1e308, 0, 0}, {1e308, 0, 0}};
  EXPECT_THROW(m.measure(wide, v), std::invalid_argument);
  // A denormal extent: one cell, both particles neighbours.
  const std::vector<Vec3> tiny = {{0, 0, 0}, {1e-310, 0, 0}};
  m.measure(tiny, v);
  EXPECT_EQ(m.neighbour_count()[0], 2u);
  EXPECT_THROW(MixingMeter(0.0), std::invalid_argument);
  EXPECT_THROW(MixingMeter{std::numeric_limits<double>::infinity()}, std::invalid_argument);
}

MixingResult with_mean_sq(Vec3 ms) {
  MixingResult r;
  r.mean_sq = ms;
  return r;
}

TEST(PbAccumulator, KnownSeriesOverTheRun) {
  // Samples every 0.05 s over [0, 200] s (4001 samples):
  //   Π_x^2 = a + b t       -> time mean a + 100 b (the trapezoid rule is exact)
  //   Π_y^2 = c             -> c
  //   Π_z^2 = sin^2(2 pi t / 20) = (1 - cos(2 pi t / 10)) / 2 -> 1/2 (the
  //           trapezoid rule over whole periods of equally spaced samples is
  //           exact for the cosine)
  // Round-off: 4000 additions, relative <= 4000 eps = 9e-13 in the worst case;
  // a plain mean of the 4001 samples would differ by ~1/4000 (tested below).
  const double a = 1e-6, b = 2e-8, c = 3e-7;
  PbAccumulator acc;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.05 * k;
    const double s = std::sin(2 * std::numbers::pi * t / 20);
    acc.add(t, with_mean_sq({a + b * t, c, s * s}));
  }
  const PbResult r = acc.result();
  EXPECT_EQ(acc.samples, 4001u);
  EXPECT_NEAR(r.pb_x, std::sqrt(a + 100 * b), 1e-12 * r.pb_x);
  EXPECT_NEAR(r.pb_y, std::sqrt(c), 1e-12 * r.pb_y);
  EXPECT_NEAR(r.pb_z, std::sqrt(0.5), 1e-12 * r.pb_z);
  EXPECT_NEAR(r.pb, std::sqrt(a + 100 * b + c + 0.5), 1e-12 * r.pb);
}

TEST(PbAccumulator, TrapezoidOverUnequalIntervals) {
  // t = 0, 1, 3 s with Π_x^2 = 1, 3, 2: ∫ = (1 + 3)/2 * 1 + (3 + 2)/2 * 2 = 7
  // (exact in binary), mean 7/3. A plain mean of the samples would give 2.
  PbAccumulator acc;
  acc.add(0.0, with_mean_sq({1, 0, 0}));
  acc.add(1.0, with_mean_sq({3, 0, 0}));
  acc.add(3.0, with_mean_sq({2, 0, 0}));
  EXPECT_EQ(acc.integral.x, 7.0);
  EXPECT_EQ(acc.result().pb_x, std::sqrt(7.0 / 3.0));
  EXPECT_EQ(acc.result().pb_y, 0.0);
}

TEST(PbAccumulator, FewSamplesAndBadTimes) {
  PbAccumulator acc;
  EXPECT_TRUE(std::isnan(acc.result().pb));
  acc.add(5.0, with_mean_sq({4, 9, 16}));
  EXPECT_EQ(acc.result().pb_x, 2.0);
  EXPECT_EQ(acc.result().pb, std::sqrt(29.0));
  EXPECT_THROW(acc.add(5.0, with_mean_sq({})), std::invalid_argument);
  EXPECT_THROW(acc.add(4.0, with_mean_sq({})), std::invalid_argument);
  EXPECT_THROW(acc.add(NAN, with_mean_sq({})), std::invalid_argument);
}

TEST(PbAccumulator, ComposesWithMixingMeter) {
  // The accumulator averages mean_sq (Π^2 as summed), not pi_x squared again.
  const Config c = random_config(500, {0.2, 0.2, 0.2}, 0.01, 51);
  MixingMeter m(kRv);
  const MixingResult r = m.measure(c.x, c.v);
  PbAccumulator acc;
  acc.add(0.0, r);
  acc.add(0.05, r);
  EXPECT_EQ(acc.integral.x, r.mean_sq.x * 0.05 * 1.0);
  EXPECT_NEAR(acc.result().pb_x, r.pi_x, 1e-15);
}

}  // namespace
}  // namespace demix
