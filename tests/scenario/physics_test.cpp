// Short simulations checked against physics: restitution of head-on and wall
// collisions, the load of a sphere at rest, a poured bed that stays in its box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "demix/engine/simulation.hpp"
#include "demix/io/particle_csv.hpp"
#include "demix/scenario/setup.hpp"

namespace demix {
namespace {

namespace fs = std::filesystem;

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
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    if (sim.last_forces().contacts() > 0)
      touched = true;
    else if (touched)
      break;
  }
  EXPECT_TRUE(touched);
  const Particles& q = sim.particles();
  double v1 = 0, v2 = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    (q.id[i] == 1 ? v1 : v2) += q.id[i] == 3 ? 0.0 : q.v[i].x;
  return (v2 - v1) / (2.0 * v0);
}

// The conversion from e to gamma_n is exact for the clamped law
// (tests/unit/contact/paper_calibration_test.cpp); what remains is the time
// discretisation. The damping force of the linear dashpot jumps at the onset
// of a contact, which costs first-order accuracy: at the default dt a single
// collision of a mean pair rebounds within 2 % of e depending on where in a
// step it starts; averaged over onset phases within 1 %; at dt/4 within 0.5 %
// (gear6). Velocity Verlet evaluates the damping with the half-step velocity,
// a first-order bias that grows with the damping: at e = 0.2, 3 % on average
// and up to 7 % for a single collision.
TEST(Collisions, HeadOnPairReboundsWithTheRequestedRestitution) {
  for (double e : {0.2, 0.5, 0.9}) {
    for (auto integ : {IntegratorKind::kGear6, IntegratorKind::kVerlet}) {
      Scenario sc = bare(0.005, e);
      sc.particles.radius_max = 0.015;  // the paper's range: mean radius 0.01 m
      sc.simulation.integrator = integ;
      const bool gear = integ == IntegratorKind::kGear6;
      const char* name = gear ? "gear6" : "verlet";
      const double single = gear ? 0.02 : 0.08, mean = gear ? 0.01 : 0.03,
                   fine = gear ? 0.005 : 0.01;
      double sum = 0;
      const int phases = 8;
      for (int k = 0; k < phases; ++k) {
        const double got = head_on(sc, 0.01, 0.1, (k + 0.5) / phases);
        EXPECT_NEAR(got, e, single * e) << name << " e = " << e << " phase " << k;
        sum += got;
      }
      EXPECT_NEAR(sum / phases, e, mean * e) << name << " e = " << e << ", mean over phases";
      EXPECT_NEAR(head_on(sc, 0.01, 0.1, 0.3, 0.25), e, fine * e)
          << name << " e = " << e << ", dt/4";
    }
  }
}

TEST(Collisions, ElasticHeadOnKeepsTheEnergy) {
  Scenario sc = bare(0.005, 1.0);
  sc.particles.radius_max = 0.015;
  for (double phase : {0.1, 0.6})
    EXPECT_NEAR(head_on(sc, 0.01, 0.1, phase), 1.0, 1e-3);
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
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    if (k > 100 && sim.last_forces().contacts() == 0) break;
  }
  EXPECT_NEAR(sim.particles().v[0].y / 0.2, 0.5, 0.005);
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
  EXPECT_NEAR(contact, weight, 1e-3 * weight);
  // ... and the overlap is the paper law's static one, k_n r h = m g.
  const double h = 0.01 - q.x[0].y;
  EXPECT_NEAR(std::get<contact::PaperLaw>(d.law).params.k_n * 0.01 * h, weight, 1e-3 * weight);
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
