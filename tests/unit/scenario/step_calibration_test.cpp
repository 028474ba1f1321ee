// The normal damping calibrated for the run's integrator and dt
// (calibrate_for_step, scenario/step_calibration.hpp).
#include "demix/scenario/step_calibration.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "demix/contact/paper_calibration.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {
namespace {

Derived derived(const std::string& text) {
  const Scenario sc = read_scenario_string(text, "test.toml", ".");
  Particles p;
  p.add(1, 0.005, sc.material.density, {0.05, 0.1, 0.1});
  p.add(2, 0.015, sc.material.density, {0.15, 0.1, 0.1});
  return derive(sc, p);
}

const contact::LawValue* value(const Derived& d, const std::string& name) {
  for (const contact::LawValue& v : d.law_values)
    if (v.name == name) return &v;
  return nullptr;
}

TEST(StepCalibration, TheReferenceCollisionReboundsWithTheContinuousLawsE) {
  for (const char* integ : {"gear6", "verlet"}) {
    const std::string text = std::string("[simulation]\nintegrator = \"") + integ + "\"\n";
    const Derived d = derived(text);
    // The continuous law's values are kept ...
    const double m_ref = 4.0 / 3.0 * std::numbers::pi * 1e-6 * 700.0;  // r = 0.01 m
    const double gamma_n = value(d, "gamma_n")->value;
    const double w = contact::paper_frequency(value(d, "k_n")->value, 0.005, 0.5 * m_ref);
    EXPECT_NEAR(d.restitution, 0.5, 1e-12);
    EXPECT_NEAR(contact::paper_collision(w, gamma_n).restitution, 0.5, 1e-9);
    // ... the reference collision is the reference pair's ...
    EXPECT_EQ(d.reference_collision.radius, 0.01);
    EXPECT_NEAR(d.reference_collision.contact_time,
                contact::paper_collision(w, gamma_n).contact_time, 1e-15);
    // ... and the law runs with the calibrated gamma_n.
    const contact::LawValue* run = value(d, "gamma_n_run");
    ASSERT_NE(run, nullptr) << integ;
    EXPECT_EQ(std::get<contact::PaperLaw>(d.law).params.gamma_n, run->value);
    EXPECT_EQ(run->unit, "1/s");
    const double e = simulated_restitution(
        d.law, std::string(integ) == "verlet" ? IntegratorKind::kVerlet : IntegratorKind::kGear6,
        d.dt, {0.01, 700.0, 1.0}, 16);
    EXPECT_NEAR(e, 0.5, 1e-9) << integ;
    // Velocity Verlet damps with the half-step velocity and over-damps by
    // about gamma_n dt / 2 of the dissipation: its gamma_n is lower, by 1.6 %
    // here; Gear-6's, with the edges corrected, by 2e-5.
    const double ratio = run->value / gamma_n;
    if (std::string(integ) == "verlet") {
      EXPECT_GT(ratio, 0.97);
      EXPECT_LT(ratio, 0.995);
    } else {
      EXPECT_NEAR(ratio, 1.0, 1e-3);
    }
    // Deterministic: the same scenario gives the same bits.
    EXPECT_EQ(value(derived(text), "gamma_n_run")->value, run->value);
  }
}

TEST(StepCalibration, EveryLawIsCalibratedAndAnUndampedOneIsLeftAlone) {
  const Derived hertz = derived(
      "[simulation]\nintegrator = \"verlet\"\n[contact]\nmodel = \"hertz_mindlin\"\n"
      "impact_velocity = 1.0\n");
  const contact::LawValue* zeta = value(hertz, "zeta_n_run");
  ASSERT_NE(zeta, nullptr);
  const auto& hm = std::get<contact::HertzMindlinLaw>(hertz.law);
  EXPECT_EQ(hm.pair_params.damping_n, zeta->value);
  EXPECT_EQ(hm.wall_params.damping_n, zeta->value);
  const double zeta_continuous = value(hertz, "zeta_n")->value;
  EXPECT_NE(zeta->value, zeta_continuous);
  EXPECT_NEAR(zeta->value / zeta_continuous, 1.0, 0.03);
  EXPECT_EQ(zeta->unit, "");
  EXPECT_EQ(hertz.reference_collision.speed, 1.0);  // contact.impact_velocity

  const Derived hooke = derived(
      "[simulation]\nintegrator = \"verlet\"\n[contact]\nmodel = \"hooke\"\nk_n = 5000.0\n"
      "gamma_n = 795.776\n");
  ASSERT_NE(value(hooke, "gamma_n_run"), nullptr);
  EXPECT_EQ(value(hooke, "gamma_n")->value, 795.776);
  EXPECT_LT(std::get<contact::HookeLaw>(hooke.law).params.gamma_n, 795.776);

  const Derived elastic = derived("[material]\nrestitution = 1.0\n");
  EXPECT_EQ(value(elastic, "gamma_n_run"), nullptr);
  EXPECT_EQ(std::get<contact::PaperLaw>(elastic.law).params.gamma_n, 0.0);
}

}  // namespace
}  // namespace demix
