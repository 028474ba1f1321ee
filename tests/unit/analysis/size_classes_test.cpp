// Tests of the choice of "small" and "large" (Eq. 10) for any size
// distribution (docs/analysis.md, "Small and large").
#include "demix/analysis/size_classes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

constexpr std::size_t kSpecies = 5;  // PaperAnalysisParams::max_species

SizeClasses choose(const std::vector<double>& r, double r_min = 0.005, double r_max = 0.015) {
  return choose_size_classes(r, r_min, r_max, 0.2, kSpecies);
}

TEST(SizeClasses, OneRadiusHasNoClasses) {
  for (const std::vector<double>& r :
       {std::vector<double>(100, 0.01), std::vector<double>{0.01}, std::vector<double>{}}) {
    const SizeClasses c = choose(r, 0.01, 0.01);
    EXPECT_EQ(c.rule, SizeClasses::Rule::kNone);
    EXPECT_FALSE(c.defined());
    EXPECT_EQ(c.rule_name(), "none");
    EXPECT_FALSE(c.is_small(0.01));
    EXPECT_FALSE(c.is_large(0.01));
    EXPECT_TRUE(std::isnan(c.small_min) && std::isnan(c.large_max));
  }
  // Also when the study's nominal range is wider (one sphere of a uniform
  // distribution): there is still only one radius.
  EXPECT_FALSE(choose({0.0123}).defined());
}

TEST(SizeClasses, BinaryMixtureIsItsTwoSpecies) {
  std::vector<double> r;
  for (int k = 0; k < 30; ++k)
    r.push_back(k % 3 ? 0.002 : 0.003);
  const SizeClasses c = choose(r, 0.002, 0.003);
  EXPECT_EQ(c.rule, SizeClasses::Rule::kSpecies);
  EXPECT_EQ(c.rule_name(), "species");
  EXPECT_EQ(c.small_min, 0.002);
  EXPECT_EQ(c.small_max, 0.002);
  EXPECT_EQ(c.large_min, 0.003);
  EXPECT_EQ(c.large_max, 0.003);
  EXPECT_TRUE(c.is_small(0.002));
  EXPECT_FALSE(c.is_small(0.003));
  EXPECT_TRUE(c.is_large(0.003));
  EXPECT_FALSE(c.is_large(0.002));
  // Nothing but the species themselves: not even the next double.
  EXPECT_FALSE(c.is_small(std::nextafter(0.002, 1.0)));
  EXPECT_FALSE(c.is_large(std::nextafter(0.003, 0.0)));
  // Two particles of different radii are a binary mixture too.
  const SizeClasses pair = choose({0.012, 0.004}, 0.004, 0.012);
  EXPECT_EQ(pair.rule, SizeClasses::Rule::kSpecies);
  EXPECT_TRUE(pair.is_small(0.004) && pair.is_large(0.012));
}

TEST(SizeClasses, TernaryMixtureTakesTheExtremeSpeciesWhereverTheMiddleOneLies) {
  // 5, 6 and 15 mm: the middle species lies in the lowest 20 % of the range
  // ([5, 7] mm), so the paper's rule would count it as small. By species it is
  // in neither class.
  const std::vector<double> r = {0.005, 0.006, 0.015, 0.006, 0.005, 0.015};
  const SizeClasses c = choose(r, 0.005, 0.015);
  EXPECT_EQ(c.rule, SizeClasses::Rule::kSpecies);
  EXPECT_TRUE(c.is_small(0.005));
  EXPECT_FALSE(c.is_small(0.006));
  EXPECT_FALSE(c.is_large(0.006));
  EXPECT_TRUE(c.is_large(0.015));
  // Evenly spaced species (5, 10, 15 mm): the same classes as the paper's rule.
  const SizeClasses even = choose({0.005, 0.010, 0.015});
  const SizeClasses paper = SizeClasses::range_fraction(0.005, 0.015, 0.2);
  for (const double x : {0.005, 0.010, 0.015}) {
    EXPECT_EQ(even.is_small(x), paper.is_small(x)) << x;
    EXPECT_EQ(even.is_large(x), paper.is_large(x)) << x;
  }
}

TEST(SizeClasses, UpToFiveEvenlySpacedSpeciesBothRulesAgree) {
  // k evenly spaced species: the paper's bands hold only the extreme species
  // while the spacing (range / (k - 1)) exceeds 20 % of the range, k <= 5.
  for (int k = 2; k <= 5; ++k) {
    std::vector<double> r;
    for (int i = 0; i < k; ++i)
      r.push_back(0.005 + 0.01 * i / (k - 1));
    const SizeClasses species = choose(r);
    const SizeClasses paper = SizeClasses::range_fraction(0.005, 0.015, 0.2);
    EXPECT_EQ(species.rule, SizeClasses::Rule::kSpecies);
    for (const double x : r) {
      EXPECT_EQ(species.is_small(x), paper.is_small(x)) << k << " species, r = " << x;
      EXPECT_EQ(species.is_large(x), paper.is_large(x)) << k << " species, r = " << x;
    }
  }
  // Six: a distribution, by the paper's rule (the second species, at exactly
  // 20 % of the range, is small).
  std::vector<double> six;
  for (int i = 0; i < 6; ++i)
    six.push_back(0.005 + 0.002 * i);
  const SizeClasses c = choose(six);
  EXPECT_EQ(c.rule, SizeClasses::Rule::kRangeFraction);
  EXPECT_TRUE(c.is_small(six[1]));
  EXPECT_TRUE(c.is_large(six[4]));
}

TEST(SizeClasses, UniformDistributionUsesThePapersTwentyPercent) {
  Rng rng(9);
  std::vector<double> r(1600);
  for (double& x : r)
    x = rng.uniform(0.005, 0.015);
  const SizeClasses c = choose(r);
  EXPECT_EQ(c.rule, SizeClasses::Rule::kRangeFraction);
  EXPECT_EQ(c.rule_name(), "range_fraction");
  EXPECT_EQ(c.small_min, 0.005);
  EXPECT_NEAR(c.small_max, 0.007, 1e-17);  // a few ulps of rounding
  EXPECT_NEAR(c.large_min, 0.013, 1e-17);
  EXPECT_EQ(c.large_max, 0.015);
  // Inclusive, with the slack that keeps a radius written as 0.007 small.
  EXPECT_TRUE(c.is_small(0.007));
  EXPECT_TRUE(c.is_large(0.013));
  EXPECT_FALSE(c.is_small(0.00701));
  EXPECT_FALSE(c.is_large(0.01299));
  std::size_t small = 0, large = 0;
  for (const double x : r)
    small += c.is_small(x), large += c.is_large(x);
  // 20 % of 1600 = 320 each; binomial sd = sqrt(1600 * 0.2 * 0.8) = 16: 4 sd.
  EXPECT_NEAR(double(small), 320.0, 64.0);
  EXPECT_NEAR(double(large), 320.0, 64.0);
}

TEST(SizeClasses, DistinctRadii) {
  EXPECT_EQ(distinct_radii(std::vector<double>{}), 0u);
  EXPECT_EQ(distinct_radii(std::vector<double>{0.01, 0.01, 0.01}), 1u);
  EXPECT_EQ(distinct_radii(std::vector<double>{0.02, 0.01, 0.02, 0.03}), 3u);
  EXPECT_EQ(distinct_radii(std::vector<double>{0.01, std::nextafter(0.01, 1.0)}), 2u);
}

TEST(SizeClasses, BadInput) {
  EXPECT_THROW(SizeClasses::range_fraction(0.01, 0.01, 0.2), std::invalid_argument);
  EXPECT_THROW(SizeClasses::range_fraction(0.0, 0.01, 0.2), std::invalid_argument);
  EXPECT_THROW(SizeClasses::range_fraction(0.005, 0.015, 0.7), std::invalid_argument);
  EXPECT_THROW(SizeClasses::species(0.01, 0.01), std::invalid_argument);
  EXPECT_THROW(choose_size_classes(std::vector<double>{0.01}, 0.01, 0.01, 0.0, kSpecies),
               std::invalid_argument);
  EXPECT_THROW(choose_size_classes(std::vector<double>{0.01}, 0.01, 0.01, 0.2, 1),
               std::invalid_argument);
  EXPECT_THROW(choose({0.01, -0.01}), std::invalid_argument);
  EXPECT_THROW(choose({0.01, NAN}), std::invalid_argument);
  // Many radii but no range to cut: inconsistent, refused.
  EXPECT_THROW(choose({0.001, 0.002, 0.003, 0.004, 0.005, 0.006}, 0.01, 0.01),
               std::invalid_argument);
}

}  // namespace
}  // namespace demix
