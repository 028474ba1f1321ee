// The damping-stability numbers docs/contact-laws.md quotes for the check in
// derive() (kGearDampingLimit): Gear-6's predictor-corrector integrates
// x'' = -g x' stably only for g dt up to about 0.163.
#include <gtest/gtest.h>

#include <cmath>

#include "demix/integrate/integrators.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {
namespace {

/// |v| after `steps` Gear-6 steps of a free sphere whose force is -m g v,
/// evaluated at the predicted velocity, from v = 1 m/s.
double gear_damped_speed(double g_dt, int steps) {
  Particles p;
  p.add(1, 0.01, 1000.0, {}, {1.0, 0.0, 0.0});
  const double dt = 1e-3, g = g_dt / dt;
  const Gear6 gear(dt);
  const ParticleRange all{0, 1};
  gear.prepare(p);
  p.force[0] = -p.mass[0] * g * p.v[0];
  gear.start(p, all);
  for (int k = 0; k < steps; ++k) {
    gear.predict(p, all);
    p.force[0] = -p.mass[0] * g * p.v[0];
    gear.correct(p, all);
  }
  return std::abs(p.v[0].x);
}

TEST(DampingLimit, Gear6IsStableForDampingTimesDtUpTo0163) {
  EXPECT_LT(gear_damped_speed(0.160, 20000), 1e-6);  // decays (exactly: e^{-3200})
  EXPECT_GT(gear_damped_speed(0.166, 20000), 1.0);   // grows
  // derive()'s limit keeps a margin for the several contacts of a packed bed.
  EXPECT_LT(kGearDampingLimit, 0.163 / 3.0);
}

}  // namespace
}  // namespace demix
