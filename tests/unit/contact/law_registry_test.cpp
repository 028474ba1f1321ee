// The registry of contact laws (contact/laws.hpp): every law named once, its
// keys described once, and set_up_law reaching the law the settings hold;
// and a law's set-up on its own, without a scenario file.
#include "demix/contact/laws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "demix/core/error.hpp"

namespace demix::contact {
namespace {

/// The "section.key" names a law's description gives.
struct Keys : schema::IgnoreChecks {
  std::string current;
  std::vector<std::string> keys;
  template <class T>
  void key(const T&, const schema::Key& k) {
    keys.push_back(current + "." + std::string(k.name));
  }
  template <class F>
  void section(std::string_view name, F&& describe) {
    current = name;
    describe(*this);
  }
};

const LawContext kContext{.file = "test.toml",
                          .density = 700.0,
                          .friction = 0.5,
                          .radius_min = 0.005,
                          .reference_radius = 0.01};

TEST(LawRegistry, EveryLawIsNamedOnceAndDescribesItsKeysOnce) {
  std::set<std::string> names;
  for_each_law([&]<class Law, std::size_t I>() {
    EXPECT_TRUE(names.insert(Law::kName).second) << Law::kName;
    EXPECT_EQ(std::string(law_name(I)), Law::kName);
    EXPECT_NE(std::string(Law::kDoc), "");
    Keys k;
    const typename Law::Settings defaults{};
    Law::Settings::describe(k, defaults);
    const std::set<std::string> unique(k.keys.begin(), k.keys.end());
    EXPECT_EQ(unique.size(), k.keys.size()) << Law::kName;
    for (const std::string& key : k.keys)
      EXPECT_TRUE(key.starts_with("material.") || key.starts_with("contact.")) << key;
  });
  EXPECT_EQ(names.size(), std::variant_size_v<ContactLaw>);
  EXPECT_EQ(std::string(law_name(LawSettings{})), "paper");  // the default
}

TEST(LawRegistry, SetUpReachesTheLawTheSettingsHold) {
  HookeLaw::Settings hooke;
  hooke.k_n = 5000.0;
  hooke.k_t = 1000.0;
  hooke.gamma_n = 795.776;
  hooke.gamma_t = 100.0;
  LawDerived d;
  const ContactLaw law = set_up_law(LawSettings{hooke}, kContext, d);
  ASSERT_TRUE(std::holds_alternative<HookeLaw>(law));
  EXPECT_EQ(std::string(law_name(law)), "hooke");
  EXPECT_EQ(std::get<HookeLaw>(law).params.k_t, 1000.0);
  EXPECT_EQ(std::get<HookeLaw>(law).params.mu, 0.5);
  EXPECT_EQ(d.law_value("k_n"), 5000.0);
  EXPECT_FALSE(d.law_value("E*_pair").has_value());
  LawDerived h;
  EXPECT_TRUE(std::holds_alternative<HertzMindlinLaw>(
      set_up_law(LawSettings{HertzMindlinLaw::Settings{}}, kContext, h)));
  EXPECT_EQ(h.time_scale_name, "t_R");
}

// What the scenario's step calibration needs of every law
// (scenario/step_calibration.hpp): its normal damping by name, readable and
// settable, and the reference collision its set-up describes; and the edge
// corrections of the context reach the law.
TEST(LawRegistry, EveryLawNamesItsDampingAndDescribesItsReferenceCollision) {
  LawContext context = kContext;
  context.sampling = StepSampling::kKickDrift;
  int laws = 0;
  for_each_law([&]<class Law, std::size_t I>() {
    typename Law::Settings settings;
    if constexpr (std::is_same_v<Law, HookeLaw>) settings.k_n = 5000.0, settings.gamma_n = 795.776;
    LawDerived d;
    Law law = Law::set_up(settings, context, d);
    const ReferenceCollision& c = d.reference_collision;
    EXPECT_EQ(c.radius, context.reference_radius) << Law::kName;
    EXPECT_EQ(c.density, context.density) << Law::kName;
    EXPECT_TRUE(c.speed > 0.0 && std::isfinite(c.speed)) << Law::kName;
    EXPECT_TRUE(c.contact_time > 0.0 && std::isfinite(c.contact_time)) << Law::kName;
    // The pair of the reference radius lasts longer than the shortest
    // contact, of the smallest spheres (radius_min < reference_radius).
    EXPECT_GT(c.contact_time, d.contact_time) << Law::kName;
    ASSERT_TRUE(d.law_value(Law::kDampingName).has_value()) << Law::kName;
    EXPECT_EQ(law.normal_damping(), *d.law_value(Law::kDampingName)) << Law::kName;
    // The corrections reach the force: a contact of one step's approach
    // (the first touch within this step) differs from the uncorrected law.
    ContactState s;
    s.n = {1.0, 0.0, 0.0};
    s.overlap = 1e-6;
    s.r_eff = 0.005;
    s.m_eff = 0.5 * sphere_mass(0.01, 700.0);
    s.v_rel = {-1.0, 0.0, 0.0};
    s.dt = 2e-6;
    LawDerived plain_derived;
    const Law plain = Law::set_up(settings, kContext, plain_derived);
    Vec3 spring_a, spring_b;
    EXPECT_NE(law.pair(s, spring_a).normal, plain.pair(s, spring_b).normal) << Law::kName;
    law.set_normal_damping(0.25);
    EXPECT_EQ(law.normal_damping(), 0.25) << Law::kName;
    ++laws;
  });
  EXPECT_EQ(laws, int(std::variant_size_v<ContactLaw>));
}

TEST(LawSetUp, HookeIsLammpsClosedForm) {
  // ../shared/peers/contact.txt: e = 0.5 for two 10 mm spheres, t_c = pi / w
  // for the lightest pair, two 5 mm spheres.
  HookeLaw::Settings s;
  s.k_n = 5000.0;
  s.k_t = 2.0 / 7.0 * s.k_n;
  s.gamma_n = 795.776;
  s.gamma_t = 0.5 * s.gamma_n;
  LawDerived d;
  HookeLaw::set_up(s, kContext, d);
  EXPECT_NEAR(d.restitution, 0.5, 5e-4);
  const double m = 0.5 * sphere_mass(0.005, 700.0), beta = 0.5 * s.gamma_n;
  const double t_c = std::numbers::pi / std::sqrt(s.k_n / m - beta * beta);
  EXPECT_NEAR(d.contact_time, t_c, 1e-12 * t_c);
  EXPECT_EQ(d.time_scale, d.contact_time);
  EXPECT_DOUBLE_EQ(d.damping_rate, std::max(s.gamma_n, kSlipFactor * s.gamma_t));
  s.gamma_n = 1e6;  // overdamped: the spheres would never separate
  EXPECT_THROW(HookeLaw::set_up(s, kContext, d), InputError);
}

TEST(LawSetUp, PaperGivesTheRequestedRestitution) {
  PaperLaw::Settings s;
  s.restitution = 0.3;
  LawDerived d;
  const PaperLaw law = PaperLaw::set_up(s, kContext, d);
  EXPECT_NEAR(d.restitution, 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(law.params.gamma_t, 2.0 / 7.0 * law.params.gamma_n);
  EXPECT_DOUBLE_EQ(law.params.k_n, 4.0 / 3.0 * 1.0e7 / (2.0 * 0.7));
  s.restitution.reset();
  s.gamma_n = 1000.0;  // given instead
  EXPECT_EQ(PaperLaw::set_up(s, kContext, d).params.gamma_n, 1000.0);
}

}  // namespace
}  // namespace demix::contact
