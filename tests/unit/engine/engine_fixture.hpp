// A small, busy granular state for engine tests: about 1600 spheres on a
// jittered lattice with slight overlaps, random velocities and spins, in the
// paper's box with its bar moving fast, so that from the first step there
// are pair and wall contacts (faces and the bar's edge), sliding, new and
// ending contacts, and list rebuilds every few dozen steps.
#pragma once

#include "demix/contact/laws.hpp"
#include "demix/core/rng.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/geometry/walls.hpp"

namespace demix::test {

inline WallSet busy_walls(double bar_speed = 0.5) {
  const std::vector<Plane> planes = {
      {{0, 0, 0}, {1, 0, 0}}, {{0.2, 0, 0}, {-1, 0, 0}}, {{0, 0, 0}, {0, 1, 0}},
      {{0, 0, 0}, {0, 0, 1}}, {{0, 0, 0.2}, {0, 0, -1}},
  };
  Body bar;
  bar.name = "bar";
  bar.rectangles = {{{0.05, 0.0, 0.0}, {0.0, 0.05, 0.0}, {0.0, 0.0, 0.2}},
                    {{-0.15, 0.05, 0.0}, {0.2, 0.0, 0.0}, {0.0, 0.0, 0.2}}};
  bar.motion.type = Motion::Type::kTriangle;
  bar.motion.direction = {1, 0, 0};
  bar.motion.speed = bar_speed;
  bar.motion.travel = 0.1;
  return WallSet(planes, {bar});
}

/// Spheres of radius about 0.01 m on a 0.02 m lattice (so that about half the
/// neighbours overlap, by up to 3 %), outside the bar, with velocities up to
/// v_max (m/s) and spins up to 20 rad/s.
inline Particles busy_particles(std::uint64_t seed = 7, double v_max = 0.05) {
  Rng rng(seed);
  Particles p;
  const double a = 0.0200;
  std::int64_t id = 0;
  for (int iy = 0; iy < 20; ++iy)
    for (int iz = 0; iz < 9; ++iz)
      for (int ix = 0; ix < 9; ++ix) {
        const Vec3 x{0.0105 + ix * a + rng.uniform(-1e-4, 1e-4), 0.0105 + iy * a,
                     0.0105 + iz * a + rng.uniform(-1e-4, 1e-4)};
        if (x.x < 0.065 && x.y < 0.065) continue;  // inside or against the bar
        const double r = rng.uniform(0.0098, 0.01015);
        const auto u = [&](double s) {
          return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)};
        };
        p.add(++id, r, 700.0, x, u(v_max), u(20.0));
      }
  // Ids in a shuffled order, so that sorting by cell really permutes.
  for (std::size_t i = p.size(); i > 1; --i)
    std::swap(p.id[i - 1], p.id[std::size_t(rng.uniform(0.0, double(i) - 1e-9))]);
  return p;
}

/// How an integrator samples the forces, for the laws' edge corrections (as
/// the scenario's set-up takes it: contact/step_edges.hpp).
inline contact::StepSampling sampling_of(IntegratorKind integrator) {
  return integrator == IntegratorKind::kVerlet ? contact::StepSampling::kKickDrift
                                               : contact::StepSampling::kPredicted;
}

/// The three laws with parameters for the busy state's spheres (radius
/// 0.01 m, 700 kg/m^3, about 1.5 g of effective mass): contact times of about
/// 40 steps of dt = 2e-5 s, damping rates well inside Gear-6's stable range;
/// the edge corrections of `sampling` (by default none).
inline contact::PaperLaw paper_law(
    contact::StepSampling sampling = contact::StepSampling::kUncorrected) {
  contact::PaperLaw law;
  law.params = contact::paper_stiffness(1e6, 0.3);
  law.params.sampling = sampling;
  law.params.gamma_n = 900.0;
  law.params.gamma_t = 260.0;
  law.params.mu = 0.5;
  return law;
}
inline contact::HookeLaw hooke_law(
    contact::StepSampling sampling = contact::StepSampling::kUncorrected) {
  contact::HookeLaw law;
  law.params.sampling = sampling;
  law.params.k_n = 2e4;  // N/m
  law.params.k_t = 2.0 / 7.0 * law.params.k_n;
  law.params.gamma_n = 900.0;
  law.params.gamma_t = 450.0;
  law.params.mu = 0.5;
  return law;
}
inline contact::HertzMindlinLaw hertz_mindlin_law(
    contact::StepSampling sampling = contact::StepSampling::kUncorrected) {
  contact::HertzMindlinLaw law;
  law.pair_params = contact::hertz_moduli(1e7, 0.3, false);
  law.wall_params = contact::hertz_moduli(1e7, 0.3, true);
  for (contact::HertzMindlinParams* q : {&law.pair_params, &law.wall_params}) {
    q->damping_n = 0.3;
    q->damping_t = 0.5;
    q->mu = 0.5;
    q->sampling = sampling;
  }
  return law;
}

inline SimulationConfig busy_config(IntegratorKind integrator = IntegratorKind::kGear6,
                                    contact::ContactLaw law = paper_law()) {
  SimulationConfig c;
  c.dt = 2e-5;
  c.integrator = integrator;
  c.skin = 1e-3;
  c.law = law;
  return c;
}

}  // namespace demix::test
