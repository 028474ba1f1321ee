// PaperAnalysis for every size distribution: equal spheres, binary and
// ternary mixtures, a uniform distribution, one particle and two. Every
// measure runs; the undefined ones are NaN and named, with the reason, in
// report() (summary.json's "analysis").
#include "demix/analysis/paper_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

struct Bed {
  std::vector<std::int64_t> ids;
  std::vector<double> r;
  std::vector<Vec3> x, v;

  /// n spheres with radii from `radius(i)`, at random in the paper's box,
  /// with random velocities (overlaps do not matter to the measures).
  template <class F>
  Bed(std::size_t n, F radius, std::uint64_t seed = 5) {
    Rng rng(seed);
    for (std::size_t i = 0; i < n; ++i) {
      ids.push_back(std::int64_t(i + 1));
      r.push_back(radius(i, rng));
      x.push_back({rng.uniform(0, 0.2), rng.uniform(0, 0.15), rng.uniform(0, 0.2)});
      v.push_back({rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)});
    }
  }
};

PaperAnalysisParams params(double r_min, double r_max) {
  PaperAnalysisParams p;
  p.r_min = r_min;
  p.r_max = r_max;
  return p;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Runs three samples and returns the last.
PaperSample run(PaperAnalysis& a, Bed& bed) {
  PaperSample s;
  for (int k = 0; k < 3; ++k) {
    for (auto& xi : bed.x)
      xi.y += 0.001;
    s = a.sample(0.05 * k, bed.ids, bed.x, bed.v, bed.r);
  }
  return s;
}

TEST(PaperAnalysis, EqualSpheresRunWithoutClasses) {
  Bed bed(200, [](std::size_t, Rng&) { return 0.01; });
  PaperAnalysis a(params(0.01, 0.01), bed.ids, bed.r);
  EXPECT_FALSE(a.size_classes().defined());
  const PaperSample s = run(a, bed);
  EXPECT_TRUE(std::isnan(s.segregation.y_small) && std::isnan(s.segregation.y_large));
  EXPECT_TRUE(std::isnan(s.segregation.Y_small) && std::isnan(s.segregation.Y_large));
  EXPECT_TRUE(std::isfinite(s.segregation.y_all) && std::isfinite(s.segregation.h_pb));
  EXPECT_GT(s.mixing.pi, 0.0);
  EXPECT_GT(a.pb().pb, 0.0);
  ASSERT_EQ(a.state().histogram.counts.size(), 1u);
  EXPECT_EQ(a.state().histogram.counts[0], 200u);
  const std::string j = a.report().dump();
  EXPECT_TRUE(has(j, "\"rule\": \"none\"")) << j;
  EXPECT_TRUE(has(j, "\"distinct_radii\": 1,")) << j;
  EXPECT_TRUE(has(j, "\"small\": null")) << j;
  for (const char* col :
       {"\"y_small\": \"one radius (0.01", "\"Y_small\"", "\"y_large\"", "\"Y_large\"",
        "\"M_lacey\": \"one radius", "\"S_y\": \"one radius", "\"S_com\": \"one radius"})
    EXPECT_TRUE(has(j, col)) << col << " in " << j;
  EXPECT_TRUE(std::isnan(s.indices.lacey.m) && std::isnan(s.indices.com.s_y));
  EXPECT_TRUE(std::isfinite(s.indices.solid_fraction));
  // Not counted as NaN samples of an index that exists: it does not.
  EXPECT_FALSE(has(j, "M_lacey: NaN in")) << j;
  EXPECT_TRUE(has(j, "radius_histogram.csv: one radius, a single bin")) << j;
}

TEST(PaperAnalysis, BinaryMixtureHasItsSpeciesAsClasses) {
  // 2 mm and 3 mm spheres, two to one; the range is that of the particles.
  Bed bed(90, [](std::size_t i, Rng&) { return i % 3 ? 0.002 : 0.003; });
  PaperAnalysis a(params(0.002, 0.003), bed.ids, bed.r);
  EXPECT_EQ(a.size_classes().rule, SizeClasses::Rule::kSpecies);
  const PaperSample s = run(a, bed);
  EXPECT_EQ(s.segregation.n_small, 60u);
  EXPECT_EQ(s.segregation.n_large, 30u);
  double sum_small = 0.0;
  for (std::size_t i = 0; i < bed.r.size(); ++i)
    if (bed.r[i] == 0.002) sum_small += bed.x[i].y;
  EXPECT_DOUBLE_EQ(s.segregation.y_small, sum_small / 60);
  const std::string j = a.report().dump();
  EXPECT_TRUE(has(j, "\"rule\": \"species\"")) << j;
  EXPECT_TRUE(has(j, "\"particles\": 60")) << j;
  EXPECT_TRUE(has(j, "\"particles\": 30")) << j;
  EXPECT_TRUE(has(j, "\"undefined\": {}")) << j;
  // 90 spheres of 2-3 mm in the paper's box: cells of ~16 particles of a
  // packed bed (1.2 cm) hold at most a few of this gas: no index.
  EXPECT_TRUE(std::isnan(s.indices.lacey.m));
  EXPECT_TRUE(has(j, "\"notes\": [\"M_lacey: NaN in 3 of 3 samples")) << j;
  EXPECT_TRUE(has(j, "\"cell_rule\": \"auto\"")) << j;
}

TEST(PaperAnalysis, TernaryMixtureLeavesTheMiddleSpeciesOut) {
  // 5, 6 and 15 mm, 40 of each: small = the 5 mm spheres only.
  Bed bed(120, [](std::size_t i, Rng&) {
    return (i % 3 == 0) ? 0.005 : i % 3 == 1 ? 0.006 : 0.015;
  });
  PaperAnalysis a(params(0.005, 0.015), bed.ids, bed.r);
  const PaperSample s = run(a, bed);
  EXPECT_EQ(a.size_classes().rule, SizeClasses::Rule::kSpecies);
  EXPECT_EQ(s.segregation.n_small, 40u);
  EXPECT_EQ(s.segregation.n_large, 40u);
}

TEST(PaperAnalysis, UniformDistributionIsThePapers) {
  Bed bed(400, [](std::size_t, Rng& rng) { return rng.uniform(0.005, 0.015); });
  PaperAnalysis a(PaperAnalysisParams{}, bed.ids, bed.r);
  EXPECT_EQ(a.size_classes().rule, SizeClasses::Rule::kRangeFraction);
  const PaperSample s = run(a, bed);
  std::size_t small = 0;
  for (const double r : bed.r)
    small += r <= 0.007;
  EXPECT_EQ(s.segregation.n_small, small);
  EXPECT_TRUE(std::isfinite(s.segregation.Y_small) && std::isfinite(s.segregation.Y_large));
  const std::string j = a.report().dump();
  EXPECT_TRUE(has(j, "\"rule\": \"range_fraction\"")) << j;
  EXPECT_TRUE(has(j, "\"undefined\": {}")) << j;
}

TEST(PaperAnalysis, AFewSpheresOfADistributionCanLeaveAClassEmpty) {
  // Six spheres of the paper's distribution, none of them below 7 mm: the
  // paper's rule applies (six distinct radii) and the small class is empty.
  const std::vector<double> radii = {0.008, 0.009, 0.010, 0.011, 0.012, 0.014};
  Bed bed(6, [&](std::size_t i, Rng&) { return radii[i]; });
  PaperAnalysis a(PaperAnalysisParams{}, bed.ids, bed.r);
  const PaperSample s = run(a, bed);
  EXPECT_TRUE(std::isnan(s.segregation.y_small));
  EXPECT_TRUE(std::isfinite(s.segregation.y_large));
  const std::string j = a.report().dump();
  EXPECT_TRUE(has(j, "\"y_small\": \"no particle has a radius in the small class")) << j;
  EXPECT_FALSE(has(j, "\"y_large\"")) << j;
}

TEST(PaperAnalysis, OneParticle) {
  Bed bed(1, [](std::size_t, Rng&) { return 0.01; });
  PaperAnalysis a(params(0.01, 0.01), bed.ids, bed.r);  // three trajectories asked for
  const PaperSample s = run(a, bed);
  EXPECT_EQ(s.mixing.pi, 0.0);  // its own neighbourhood: v' = 0
  EXPECT_EQ(a.pb().pb, 0.0);
  EXPECT_EQ(s.segregation.y_all, bed.x[0].y);
  EXPECT_TRUE(std::isnan(s.segregation.y_small));
  EXPECT_EQ(a.state().trajectories.chosen, std::vector<std::int64_t>{1});
  EXPECT_EQ(a.state().trajectories.rows.size(), 3u);
  const std::string j = a.report().dump();
  EXPECT_TRUE(has(j, "trajectories.csv: 1 particle(s) followed of the 3 requested")) << j;
  EXPECT_TRUE(has(j, "\"rule\": \"none\"")) << j;
}

TEST(PaperAnalysis, TwoParticlesOfTwoRadii) {
  Bed bed(2, [](std::size_t i, Rng&) { return i ? 0.004 : 0.012; });
  PaperAnalysis a(params(0.004, 0.012), bed.ids, bed.r);
  const PaperSample s = run(a, bed);
  EXPECT_EQ(a.size_classes().rule, SizeClasses::Rule::kSpecies);
  EXPECT_EQ(s.segregation.y_small, bed.x[1].y);
  EXPECT_EQ(s.segregation.y_large, bed.x[0].y);
  EXPECT_EQ(a.state().trajectories.chosen.size(), 2u);
  std::uint64_t counted = 0;
  for (const auto c : a.state().histogram.counts)
    counted += c;
  EXPECT_EQ(counted, 2u);
}

TEST(PaperAnalysis, StandardIndicesOfAUniformBed) {
  // 1600 spheres of the paper's distribution at random (overlapping) in the
  // bottom 0.15 m: the indices of a random state. Lacey's M near 1: 48 cells
  // of ~33 particles, σ² scattering as a chi-square of 47 degrees of freedom
  // (relative spread 0.21) about σ_R² = σ0² / 34, so M by ~0.0063: within
  // 0.03 (5 sd). S_y near 0: the means of ~300 heights uniform on 0.15 m
  // differ by ~0.0034 m, over L ~ 0.13 m: sd ~0.027, within 0.12 (4.5 sd).
  // The solid fraction that of the gas, Σ V_i / (0.2 x 0.15 x 0.2), within
  // 20 % (the control volume holds ~550 centres: ~4 % plus the spread of
  // their volumes, ~5 %: 3 sd).
  Bed bed(1600, [](std::size_t, Rng& rng) { return rng.uniform(0.005, 0.015); });
  PaperAnalysis a(PaperAnalysisParams{}, bed.ids, bed.r);
  SampleContext ctx;
  ctx.pair_contacts = 2400;
  ctx.wall_contacts = 160;
  ctx.body_heights = {{0.0, 0.05}, {0.3, 0.5}};  // a bar below the bed, a lid above it
  const PaperSample s = a.sample(0.0, bed.ids, bed.x, bed.v, bed.r, ctx);
  EXPECT_EQ(s.indices.lacey.cells, 48u);
  EXPECT_NEAR(s.indices.lacey.m, 1.0, 0.03);
  EXPECT_NEAR(s.indices.com.s_y, 0.0, 0.12);
  EXPECT_DOUBLE_EQ(s.indices.coordination.pp, 3.0);
  EXPECT_DOUBLE_EQ(s.indices.coordination.pw, 0.1);
  // The control volume: above the bar, below the bed's top, 0.015 m inside.
  EXPECT_DOUBLE_EQ(s.indices.control_volume.lo.y, 0.065);
  EXPECT_DOUBLE_EQ(s.indices.control_volume.hi.y, s.segregation.h_pb - 0.015);
  EXPECT_DOUBLE_EQ(s.indices.solid_fraction,
                   solid_fraction(bed.x, bed.r, s.indices.control_volume));
  double volume = 0.0;
  for (const double r : bed.r)
    volume += 4.0 / 3.0 * M_PI * r * r * r;
  const double gas = volume / (0.2 * 0.15 * 0.2);
  EXPECT_NEAR(s.indices.solid_fraction, gas, 0.2 * gas);
  const std::string j = a.report().dump();
  EXPECT_TRUE(has(j, "\"cells\": [4, 8, 4]")) << j;
  EXPECT_TRUE(has(j, "\"boundary_layer\": 0.01499999")) << j;
}

TEST(PaperAnalysis, MeasureAccumulatesNothing) {
  Bed bed(300, [](std::size_t, Rng& rng) { return rng.uniform(0.005, 0.015); });
  PaperAnalysis a(PaperAnalysisParams{}, bed.ids, bed.r);
  const PaperSample s = a.sample(0.0, bed.ids, bed.x, bed.v, bed.r);
  const PaperSample m = a.measure(0.05, bed.x, bed.v, bed.r);
  EXPECT_EQ(a.state().pb.samples, 1u);
  EXPECT_EQ(a.state().velocity.samples, 1u);
  EXPECT_EQ(a.state().trajectories.rows.size(), 3u);
  EXPECT_EQ(a.state().counts.samples, 1u);
  // The same measures as a sample of the same state.
  EXPECT_EQ(m.mixing.pi, s.mixing.pi);
  EXPECT_EQ(m.segregation.h_pb, s.segregation.h_pb);
  EXPECT_EQ(m.indices.lacey.m, s.indices.lacey.m);
  EXPECT_EQ(m.indices.solid_fraction, s.indices.solid_fraction);
}

TEST(PaperAnalysis, AThinBedHasNoSolidFractionAndSaysSo) {
  // The bed's top at ~0.03 m: no control volume above two layers of 15 mm.
  Bed bed(50, [](std::size_t, Rng& rng) { return rng.uniform(0.005, 0.015); });
  for (auto& p : bed.x)
    p.y = 0.01;
  PaperAnalysis a(PaperAnalysisParams{}, bed.ids, bed.r);
  a.sample(0.0, bed.ids, bed.x, bed.v, bed.r);
  a.sample(0.05, bed.ids, bed.x, bed.v, bed.r);
  const std::string j = a.report().dump();
  EXPECT_TRUE(has(j, "phi_bed: NaN in 2 of 2 samples")) << j;
}

}  // namespace
}  // namespace demix
