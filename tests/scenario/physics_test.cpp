// Short simulations checked against physics: restitution of head-on and wall
// collisions, the load of a sphere at rest, a poured bed that stays in its box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include "demix/contact/paper_calibration.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/particle_csv.hpp"
#include "demix/scenario/setup.hpp"

namespace demix {
namespace {

namespace fs = std::filesystem;

/// A value of the law as set up (the continuous law's: the value run with
/// the damping calibrated for the step is "<name>_run").
double law_value(const Derived& d, const char* name) {
  const std::optional<double> v = d.law_value(name);
  EXPECT_TRUE(v.has_value()) << name;
  return v.value_or(NAN);
}

/// Scenario defaults (the paper's material) with one size of sphere, no
/// gravity and no walls.
Scenario bare(double radius, double restitution) {
  Scenario sc;
  sc.simulation.gravity = {};
  sc.domain.walls.fill(false);
  sc.particles.radius_min = sc.particles.radius_max = radius;
  sc.contact.settings<contact::PaperLaw>().restitution = restitution;
  return sc;
}

/// Restitution of two spheres of radius r meeting head-on at relative speed
/// 2 v0, the contact starting at `phase` (0..1) of a time step. A small sphere
/// far away gives the time step of a polydisperse bed (set by the smallest
/// pair, r_min = r/2, as in the paper: about 40 steps per collision of r).
/// The velocities are taken once the contact has been over for 10 steps:
/// Gear-6's corrector still moves them for a few steps after the last force.
double head_on(const Scenario& sc, double r, double v0, double phase, double dt_scale = 1.0) {
  Particles p;
  p.add(3, 0.5 * r, sc.material.density, {1.0, 1.0, 1.0});
  Scenario s = sc;
  const double dt = derive(s, p).dt * dt_scale;  // the scenario's dt (auto) for this size range
  s.simulation.dt = dt;
  const double gap = 2.0 * v0 * dt * (5.0 + phase);  // closes after 5 + phase steps
  p.add(1, r, sc.material.density, {0.1 - r - 0.5 * gap, 0.1, 0.1}, {v0, 0, 0});
  p.add(2, r, sc.material.density, {0.1 + r + 0.5 * gap, 0.1, 0.1}, {-v0, 0, 0});
  const Derived d = derive(s, p);
  Simulation sim(p, make_walls(s), make_config(s, d));
  bool touched = false;
  int free_steps = 0;
  for (int k = 0; k < 100000 && free_steps < 10; ++k) {
    sim.step();
    if (sim.last_forces().contacts() > 0)
      touched = true, free_steps = 0;
    else if (touched)
      ++free_steps;
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(free_steps, 10);
  const Particles& q = sim.particles();
  double v1 = 0, v2 = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    (q.id[i] == 1 ? v1 : v2) += q.id[i] == 3 ? 0.0 : q.v[i].x;
  return (v2 - v1) / (2.0 * v0);
}

// The conversion from e to gamma_n is exact for the clamped law
// (tests/unit/contact/paper_calibration_test.cpp); what remains is the time
// discretisation, whose two first-order errors are corrected: the steps in
// which a contact starts or ends get the samples of contact/step_edges.hpp,
// and gamma_n is calibrated for the integrator and dt on this very pair, the
// reference pair of radius 0.01 m (calibrate_for_step, scenario/step_calibration.cpp).
// Measured here (dt = t_c/40 of this pair, set by the smallest one): every
// collision within 1.6e-5 of e, the mean over 8 phases within 1.5e-7 (the
// calibration makes the mean over its own 16 phases exact), at dt/4 within
// 2e-8, with either integrator. Before: within 2 % single and 1 % mean with
// Gear-6, 7 % and 3 % with velocity Verlet (its bias: the damping at the
// half-step velocity).
TEST(Collisions, HeadOnPairReboundsWithTheRequestedRestitution) {
  for (double e : {0.2, 0.5, 0.9}) {
    for (auto integ : {IntegratorKind::kGear6, IntegratorKind::kVerlet}) {
      Scenario sc = bare(0.005, e);
      sc.particles.radius_max = 0.015;  // the paper's range: mean radius 0.01 m
      sc.simulation.integrator = integ;
      const char* name = integ == IntegratorKind::kGear6 ? "gear6" : "verlet";
      double sum = 0;
      const int phases = 8;
      for (int k = 0; k < phases; ++k) {
        const double got = head_on(sc, 0.01, 0.1, (k + 0.5) / phases);
        EXPECT_NEAR(got, e, 5e-5) << name << " e = " << e << " phase " << k;
        sum += got;
      }
      EXPECT_NEAR(sum / phases, e, 1e-6) << name << " e = " << e << ", mean over phases";
      EXPECT_NEAR(head_on(sc, 0.01, 0.1, 0.3, 0.25), e, 1e-7) << name << " e = " << e << ", dt/4";
    }
  }
}

/// e of the continuous paper law for a pair of radius r in scenario sc.
double continuous_pair_restitution(const Scenario& sc, double r) {
  Particles p;
  p.add(1, r, sc.material.density, {0.1, 0.1, 0.1});
  const Derived d = derive(sc, p);
  return contact::paper_collision(
             contact::paper_frequency(law_value(d, "k_n"), 0.5 * r, 0.5 * p.mass[0]),
             law_value(d, "gamma_n"))
      .restitution;
}

// Pairs smaller and larger than the reference one bounce as the continuous
// law says (smaller ones more: e depends on the size), though gamma_n was
// calibrated on the reference pair at another ratio of t_c to dt (here 40,
// the reference pair's 80 or 27). Measured: within 1.2e-5 (Gear-6) and
// 1.3e-4 (Verlet, whose bias depends a little on t_c / dt).
TEST(Collisions, OtherSizesReboundWithTheContinuousLawsRestitution) {
  for (double e : {0.2, 0.5, 0.9}) {
    for (auto integ : {IntegratorKind::kGear6, IntegratorKind::kVerlet}) {
      Scenario sc = bare(0.005, e);
      sc.particles.radius_max = 0.015;
      sc.simulation.integrator = integ;
      const char* name = integ == IntegratorKind::kGear6 ? "gear6" : "verlet";
      for (double r : {0.005, 0.015}) {
        const double expected = continuous_pair_restitution(sc, r);
        for (int k = 0; k < 8; ++k) {
          const double got = head_on(sc, r, 0.1, (k + 0.5) / 8);
          EXPECT_NEAR(got, expected, integ == IntegratorKind::kGear6 ? 5e-5 : 3e-4)
              << name << " e = " << e << " r = " << r << " phase " << k;
        }
      }
    }
  }
}

// Undamped (gamma_n = 0: nothing to calibrate), only the edge corrections
// act: measured within 2.6e-6 of 1 (the tolerance before: 1e-3).
TEST(Collisions, ElasticHeadOnKeepsTheEnergy) {
  Scenario sc = bare(0.005, 1.0);
  sc.particles.radius_max = 0.015;
  for (auto integ : {IntegratorKind::kGear6, IntegratorKind::kVerlet}) {
    sc.simulation.integrator = integ;
    for (int k = 0; k < 8; ++k)
      EXPECT_NEAR(head_on(sc, 0.01, 0.1, (k + 0.5) / 8), 1.0, 1e-5) << "phase " << k;
  }
}

TEST(Collisions, SphereOnWallReboundsWithTheRequestedRestitution) {
  // Against a wall the law has r_eff = r and m_eff = m: the same frequency as
  // a pair of equal spheres, hence the same restitution.
  Scenario sc = bare(0.01, 0.5);
  sc.domain.walls[2] = true;  // floor y = 0
  Particles p;
  p.add(1, 0.01, sc.material.density, {0.1, 0.01 + 1e-4, 0.1}, {0, -0.2, 0});
  const Derived d = derive(sc, p);
  Simulation sim(p, make_walls(sc), make_config(sc, d));
  int free_steps = 0;  // after the contact, as in head_on()
  for (int k = 0; k < 20000 && free_steps < 10; ++k) {
    sim.step();
    free_steps = sim.last_forces().contacts() == 0 && k > 100 ? free_steps + 1 : 0;
  }
  EXPECT_EQ(free_steps, 10);
  EXPECT_NEAR(sim.particles().v[0].y / 0.2, 0.5, 1e-5);  // measured 4.4e-7 (tolerance before: 5e-3)
}

TEST(Resting, SphereOnTheFloorCarriesItsWeight) {
  Scenario sc = bare(0.01, 0.5);
  sc.simulation.gravity = {0, -9.81, 0};
  sc.domain.walls[2] = true;
  Particles p;
  p.add(1, 0.01, sc.material.density, {0.1, 0.01, 0.1});
  const Derived d = derive(sc, p);
  Simulation sim(p, make_walls(sc), make_config(sc, d));
  while (sim.time() < 0.2)
    sim.step();
  const Particles& q = sim.particles();
  const double weight = q.mass[0] * 9.81;
  const double contact = q.force[0].y + weight;  // force = contact + gravity
  // At rest after 0.2 s (the damping has taken the oscillation down by
  // e^-200): measured exactly the weight, and the overlap to 1.1e-11, the
  // round-off of h = r - y. The edge corrections do not act at rest.
  EXPECT_NEAR(contact, weight, 1e-9 * weight);
  // ... and the overlap is the paper law's static one, k_n r h = m g.
  const double h = 0.01 - q.x[0].y;
  EXPECT_NEAR(law_value(d, "k_n") * 0.01 * h, weight, 1e-9 * weight);
}

/// A sphere pressed into the floor to 1.5 times its static overlap h_s and
/// let go oscillates on the contact without leaving it (undamped paper law):
/// y(t) = r - h_s - h_s cos(w t) / 2, w^2 = k_n r / m. Returns |y(t_end) -
/// y(t_end)_exact| with Gear-6 at time step dt, started from the exact scaled
/// derivatives (the engine's start sets only the second); with `corrected`
/// false the law's edge corrections are off.
double gear_oscillation_error(double dt, bool corrected, double* y_end = nullptr) {
  Scenario sc = bare(0.01, 1.0);
  sc.contact.settings<contact::PaperLaw>().youngs_modulus =
      1e5;  // soft: h_s = 3e-5 m, errors far above round-off
  sc.simulation.gravity = {0, -9.81, 0};
  sc.domain.walls[2] = true;
  sc.simulation.dt = dt;
  Particles p;
  p.add(1, 0.01, sc.material.density, {0.1, 0.01, 0.1});
  Derived d = derive(sc, p);
  if (!corrected)
    std::get<contact::PaperLaw>(d.law).params.sampling = contact::StepSampling::kUncorrected;
  const double r = 0.01, m = p.mass[0], h_s = m * 9.81 / (law_value(d, "k_n") * r);
  const double w = std::sqrt(law_value(d, "k_n") * r / m);
  p.x[0].y = r - 1.5 * h_s;
  Simulation sim(p, make_walls(sc), make_config(sc, d));
  // The second and fourth derivatives of y at t = 0 (the odd ones vanish):
  // y2 = h_s w^2 / 2, y4 = -w^2 y2.
  Particles& q = sim.particles();
  q.x_deriv[0][0].y = 0.5 * h_s * w * w * dt * dt / 2.0;
  q.x_deriv[2][0].y = -0.5 * h_s * std::pow(w * dt, 4) / 24.0;
  const double t_end = 2.0 * (2.0 * std::numbers::pi / w);
  const auto steps = std::lround(t_end / dt);
  for (long k = 0; k < steps; ++k)
    sim.step();
  const double t = double(steps) * dt;
  if (y_end) *y_end = q.x[0].y;
  return std::abs(q.x[0].y - (r - h_s - 0.5 * h_s * std::cos(w * t)));
}

// The edge corrections act only in the steps in which a contact starts or
// ends: a contact that lasts is integrated as before, bit for bit, and
// Gear-6 keeps its fifth order on it (tests/unit/integrate: 4.6 .. 5.4 on
// the free oscillator).
TEST(Resting, GearKeepsItsOrderOnALastingContact) {
  Scenario sc = bare(0.01, 1.0);
  sc.contact.settings<contact::PaperLaw>().youngs_modulus = 1e5;
  Particles p;
  p.add(1, 0.01, sc.material.density, {0.1, 0.1, 0.1});
  const double t_c = derive(sc, p).contact_time;  // pi / w for the undamped law
  double y_on = 0, y_off = 0;
  EXPECT_EQ(gear_oscillation_error(t_c / 20, true, &y_on),
            gear_oscillation_error(t_c / 20, false, &y_off));
  EXPECT_EQ(y_on, y_off);
  // Measured: 4.9e-12, 1.6e-13, 5.2e-15 (orders 4.9, 5.0; 4.6 from t_c/20).
  const double e1 = gear_oscillation_error(t_c / 40, true);
  const double e2 = gear_oscillation_error(t_c / 80, true);
  const double e3 = gear_oscillation_error(t_c / 160, true);
  EXPECT_GT(std::log2(e1 / e2), 4.6) << e1 << " " << e2;
  EXPECT_LT(std::log2(e1 / e2), 5.4);
  EXPECT_GT(std::log2(e2 / e3), 4.6) << e2 << " " << e3;
  EXPECT_LT(std::log2(e2 / e3), 5.4);
  EXPECT_GT(e3, 1e-15);  // above round-off
}

/// Runs the demix binary; returns its exit code.
int demix(const std::string& args) {
  return std::system((std::string(DEMIX_BINARY) + " " + args + " > /dev/null 2>&1").c_str()) >> 8;
}

TEST(Pour, TwoHundredSpheresSettleInASmallBoxAndStayInIt) {
  const fs::path dir = fs::temp_directory_path() / ("demix_pour_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "pour.toml") << R"(
[simulation]
duration = 0.6
seed = 3
[domain]
size = [0.08, 0.1, 0.08]
walls = ["x-", "x+", "y-", "z-", "z+"]
[particles]
count = 200
radius = { distribution = "uniform", min = 0.004, max = 0.007 }
[preparation]
settle = true
min_time = 0.4
max_time = 1.5
kinetic_energy = 1e-8
[output]
dir = "out"
sample_interval = 0.05
)";
  ASSERT_EQ(demix("run " + (dir / "pour.toml").string() + " --quiet"), 0);
  const Particles p = read_particle_csv((dir / "out" / "particles_final.csv").string(), 700.0);
  ASSERT_EQ(p.size(), 200u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GT(p.x[i].x, 0.0);
    EXPECT_LT(p.x[i].x, 0.08);
    EXPECT_GT(p.x[i].z, 0.0);
    EXPECT_LT(p.x[i].z, 0.08);
    EXPECT_GT(p.x[i].y, 0.9 * p.radius[i]);  // on or above the floor (overlaps are small)
    EXPECT_LT(p.x[i].y, 0.1);                // below the rim of the box: settled in it
  }
  EXPECT_LT(p.kinetic_energy() / 200.0, 1e-6);
  // The summary says it settled, and the time series has its columns.
  std::ifstream s(dir / "out" / "summary.json");
  std::stringstream ss;
  ss << s.rdbuf();
  EXPECT_NE(ss.str().find("\"settled\": true"), std::string::npos);
  std::ifstream ts(dir / "out" / "timeseries.csv");
  std::string header;
  std::getline(ts, header);
  EXPECT_EQ(
      header.rfind("t,kinetic_energy,rotational_energy,contacts,max_relative_overlap,Pi_x", 0), 0u);
  // A second run into the same folder is refused (exit 2) unless --overwrite.
  EXPECT_EQ(demix("run " + (dir / "pour.toml").string() + " --quiet"), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace demix
