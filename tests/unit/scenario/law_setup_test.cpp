// The contact-law part of the scenario: which keys each model takes, and
// what derive() makes of them (restitution, time step, damping check).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "demix/contact/hertz_calibration.hpp"
#include "demix/core/error.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {
namespace {

Scenario read(const std::string& text) {
  return read_scenario_string(text, "test.toml", ".");
}

Particles two_sizes(double density) {
  Particles p;
  p.add(1, 0.005, density, {0.05, 0.1, 0.1});
  p.add(2, 0.015, density, {0.15, 0.1, 0.1});
  return p;
}

/// The message of the InputError that reading and deriving `text` throws.
std::string error_of(const std::string& text) {
  try {
    const Scenario sc = read(text);
    derive(sc, two_sizes(sc.material.density));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double sphere_mass(double r, double rho) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
}

const char* kHooke = R"(
[contact]
model = "hooke"
k_n = 5000.0
gamma_n = 795.776
)";

TEST(LawKeys, ForeignKeysAreRefusedNamingTheirModel) {
  const std::string hooke_with_e = std::string(kHooke) + "[material]\nyoungs_modulus = 1e7\n";
  const std::string msg = error_of(hooke_with_e);
  EXPECT_NE(msg.find("material.youngs_modulus"), std::string::npos) << msg;
  EXPECT_NE(msg.find("belongs to contact.model \"paper\" and \"hertz_mindlin\""), std::string::npos)
      << msg;
  EXPECT_NE(error_of("[contact]\nmodel = \"paper\"\nk_n = 1.0\n")
                .find("contact.k_n: belongs to "
                      "contact.model \"hooke\""),
            std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = \"hertz_mindlin\"\n[material]\ngamma_n = 10.0\n")
                .find("material.gamma_n: belongs to contact.model \"paper\""),
            std::string::npos);
  EXPECT_NE(error_of("[contact]\nimpact_velocity = 1.0\n").find("\"hertz_mindlin\""),
            std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = \"hooke\"\ngamma_n = 1.0\n").find("contact.k_n: missing"),
            std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = \"hooke\"\nk_n = 1.0\n").find("contact.gamma_n: missing"),
            std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = \"hertz\"\n").find("unknown value \"hertz\""),
            std::string::npos);
  EXPECT_NE(error_of("[contact]\nmodel = \"hertz_mindlin\"\nimpact_velocity = -1.0\n")
                .find("must be > 0"),
            std::string::npos);
}

TEST(LawKeys, HookeDefaultsAreLammpsNulls) {
  const Scenario sc = read(kHooke);
  const auto& hooke = sc.contact.settings<contact::HookeLaw>();
  EXPECT_DOUBLE_EQ(hooke.k_t, 2.0 / 7.0 * 5000.0);
  EXPECT_DOUBLE_EQ(hooke.gamma_t, 0.5 * 795.776);
}

TEST(LawSetup, HookeContactTimeAndRestitution) {
  const Scenario sc = read(kHooke);
  const Derived d = derive(sc, two_sizes(sc.material.density));
  ASSERT_TRUE(std::holds_alternative<contact::HookeLaw>(d.law));
  // The shortest contact is the lightest pair, two 5 mm spheres.
  const double m = 0.5 * sphere_mass(0.005, 700.0), beta = 0.5 * 795.776;
  const double t_c = std::numbers::pi / std::sqrt(5000.0 / m - beta * beta);
  EXPECT_NEAR(d.contact_time, t_c, 1e-12 * t_c);
  EXPECT_LE(d.dt, t_c / 20.0);
  EXPECT_DOUBLE_EQ(d.damping_rate, std::max(795.776, 3.5 * 0.5 * 795.776));
  EXPECT_LE(d.damping_rate * d.dt, kGearDampingLimit * (1 + 1e-12));
  // Reference pair: the middle of the default size range, r = 0.01 m (contact.txt: e = 0.5).
  EXPECT_NEAR(d.restitution, 0.5, 5e-4);
}

TEST(LawSetup, HookeOverdampedIsRefused) {
  const std::string msg = error_of("[contact]\nmodel = \"hooke\"\nk_n = 1.0\ngamma_n = 1e6\n");
  EXPECT_NE(msg.find("overdamps"), std::string::npos) << msg;
}

TEST(LawSetup, HertzRestitutionIsTheRequestedOneAndDtFollowsRayleigh) {
  const Scenario sc = read(
      "[contact]\nmodel = \"hertz_mindlin\"\n[material]\nrestitution = 0.7\n"
      "youngs_modulus = 1e9\n[simulation]\nintegrator = \"verlet\"\n");
  const Derived d = derive(sc, two_sizes(sc.material.density));
  ASSERT_TRUE(std::holds_alternative<contact::HertzMindlinLaw>(d.law));
  EXPECT_NEAR(d.restitution, 0.7, 1e-10);
  EXPECT_EQ(d.time_scale_name, "t_R");
  const double t_r = contact::rayleigh_time(0.005, 700.0, 1e9 / 2.6, 0.3);
  EXPECT_NEAR(d.time_scale, t_r, 1e-12 * t_r);
  EXPECT_LE(d.dt, t_r / 10.0);
  EXPECT_GT(d.dt, t_r / 10.0 * 0.99);  // Verlet: the damping does not limit it here
  const auto& law = std::get<contact::HertzMindlinLaw>(d.law);
  EXPECT_DOUBLE_EQ(law.wall_params.e_star, 2.0 * law.pair_params.e_star);
  EXPECT_DOUBLE_EQ(law.pair_params.damping_t, 2.0 / 7.0);
}

TEST(LawSetup, HertzImpactVelocitySetsTheContactTime) {
  const Scenario sc = read(
      "[contact]\nmodel = \"hertz_mindlin\"\nimpact_velocity = 2.0\n[material]\nrestitution = "
      "1.0\n");
  const Derived d = derive(sc, two_sizes(sc.material.density));
  // Elastic: the shortest contact is a 5 mm sphere on a wall, t_c = 2.868
  // (m*^2 / (R* E*^2 v))^{1/5} with E* = E / (1 - nu^2), R* = r, m* = m.
  const double m = sphere_mass(0.005, 700.0), e_star = 1e7 / (1.0 - 0.09);
  const double t_c = 2.868 * std::pow(m * m / (0.005 * e_star * e_star * 2.0), 0.2);
  EXPECT_EQ(d.time_scale_name, "t_c");
  EXPECT_NEAR(d.contact_time, t_c, 2e-4 * t_c);
  EXPECT_LE(d.dt, t_c / 20.0);
  EXPECT_EQ(d.damping_rate, 0.0);
}

TEST(LawSetup, HertzDampingLimitsTheStepWithGear) {
  // e = 0.1: strong damping; with Gear-6 the damping check, not t_R, sets dt.
  const Scenario sc = read("[contact]\nmodel = \"hertz_mindlin\"\n[material]\nrestitution = 0.1\n");
  const Derived d = derive(sc, two_sizes(sc.material.density));
  EXPECT_LT(d.dt, d.time_scale / d.auto_steps);
  EXPECT_NEAR(d.damping_rate * d.dt, kGearDampingLimit, 0.01 * kGearDampingLimit);
  const std::string msg = error_of(
      "[contact]\nmodel = \"hertz_mindlin\"\n[material]\nrestitution = 0.1\n[simulation]\n"
      "dt = " +
      std::to_string(2.0 * d.dt) + "\n");
  EXPECT_NE(msg.find("too large for the damping"), std::string::npos) << msg;
  EXPECT_NE(msg.find("raise material.restitution"), std::string::npos) << msg;
}

TEST(LawSetup, DtAboveTheTimeScaleIsRefused) {
  const std::string msg = error_of(
      "[contact]\nmodel = \"hertz_mindlin\"\n[material]\nrestitution = 1.0\n"
      "[simulation]\ndt = 1e-3\n");
  EXPECT_NE(msg.find("above t_R/5"), std::string::npos) << msg;
}

TEST(LawSetup, PaperLawIsUnchanged) {
  const Scenario sc = read("[material]\nrestitution = 0.5\n");
  const Derived d = derive(sc, two_sizes(sc.material.density));
  ASSERT_TRUE(std::holds_alternative<contact::PaperLaw>(d.law));
  EXPECT_NEAR(d.restitution, 0.5, 1e-12);
  const auto& law = std::get<contact::PaperLaw>(d.law);
  // gamma_t is 2/7 of the continuous law's gamma_n; the law runs with
  // gamma_n calibrated for the integrator and dt (scenario/step_calibration.hpp).
  EXPECT_DOUBLE_EQ(law.params.gamma_t, 2.0 / 7.0 * d.law_value("gamma_n").value());
  EXPECT_EQ(law.params.gamma_n, d.law_value("gamma_n_run").value());
  EXPECT_EQ(d.time_scale, d.contact_time);
}

}  // namespace
}  // namespace demix
