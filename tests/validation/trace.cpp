// demix_trace: runs a scenario through the library exactly as `demix run`
// sets it up (read_scenario_file, make_particles, derive, make_walls,
// make_config) and writes one CSV row per step about the first particle (the
// lowest id): its contact's signed overlap, the normal force, its velocity
// and angular velocity. The validation suite (validate.py) reads it for
// quantities the runner's outputs sample too coarsely: peak overlap, peak
// force, contact duration.
//
//   demix_trace SCENARIO.toml OUT.csv [--set key=value]...
//   demix_trace --hertz-table      (e <-> damping of hertz_mindlin, as CSV)
//   demix_trace --restitution-table [PHASES]
//                                  (rebound e at PHASES contact phases, default 8,
//                                   every law, integrator, pair / wall; CSV)
//
// The contact is with the second particle if there is one, else with the
// nearest wall element; its overlap is signed (negative: the gap).
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "collision_phases.hpp"
#include "demix/contact/hertz_calibration.hpp"
#include "demix/core/error.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace {

using namespace demix;

struct Probe {
  std::uint32_t a = 0, b = 0;  ///< particle indices (b unused with one particle)
  bool pair = false;
};

double signed_overlap(const Simulation& sim, const Probe& pr) {
  const Particles& p = sim.particles();
  if (pr.pair) return p.radius[pr.a] + p.radius[pr.b] - norm(p.x[pr.a] - p.x[pr.b]);
  double h = -INFINITY;
  for (std::size_t k = 0; k < sim.walls().size(); ++k)
    h = std::max(h, p.radius[pr.a] - sim.walls().closest(k, p.x[pr.a]).distance);
  return h;
}

std::string row(const Simulation& sim, const Probe& pr) {
  const Particles& p = sim.particles();
  const std::uint32_t a = pr.a;
  // Contact force on a: the total force less its weight.
  const Vec3 f = p.force[a] - p.mass[a] * sim.config().gravity;
  return fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n",
                     sim.time(), signed_overlap(sim, pr), norm(f), p.v[a].x, p.v[a].y, p.v[a].z,
                     p.w[a].x, p.w[a].y, p.w[a].z);
}

int trace(const std::string& scenario, const std::string& out,
          const std::vector<std::string>& sets) {
  const Scenario sc = read_scenario_file(scenario, sets);
  Particles particles = make_particles(sc);
  const Derived d = derive(sc, particles);
  Simulation sim(std::move(particles), make_walls(sc), make_config(sc, d));
  const std::vector<std::uint32_t> order = sim.particles().order_by_id();
  Probe pr;
  pr.a = order[0];
  pr.pair = order.size() > 1;
  if (pr.pair) pr.b = order[1];

  std::string csv =
      fmt::format("# dt = {:.17g} s, {} = {:.17g} s\n", d.dt, d.time_scale_name, d.time_scale);
  csv += "t,overlap,normal_force,vx,vy,vz,wx,wy,wz\n";
  csv += row(sim, pr);
  for (std::uint64_t k = 0; k < d.steps; ++k) {
    sim.step();
    csv += row(sim, pr);
  }
  write_file_atomically(out, csv);
  return 0;
}

}  // namespace

/// The calibration of the hertz_mindlin damping against the closed form of
/// Tsuji et al. (1992), as CSV.
int hertz_table() {
  std::printf("e,zeta,zeta_tsuji,e_tsuji_clamped,e_tsuji_unclamped,contact_time\n");
  for (double e : {0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0}) {
    const double zeta = contact::hertz_damping_for_restitution(e);
    const double tsuji = contact::tsuji_damping(e);
    std::printf("%g,%.6f,%.6f,%.4f,%.4f,%.5f\n", e, zeta, tsuji,
                contact::hertz_collision(tsuji).restitution,
                contact::hertz_collision(tsuji, false).restitution,
                contact::hertz_collision(zeta).contact_time);
  }
  return 0;
}

/// The rebound e of every case of validation::phase_cases at `phases`
/// contact phases, at dt = "auto" and at dt = t_c/20 ... t_c/20.75 (4 x
/// `phases` collisions), as CSV: the worst and the mean error over them
/// against the continuous law's e.
int restitution_table(int phases) {
  std::printf(
      "law,integrator,collision,restitution,dt,tc_over_dt,expected,worst_error,mean_error\n");
  for (bool tc20 : {false, true})
    for (const validation::PhaseCase& c : validation::phase_cases(tc20)) {
      const validation::PhaseRun r = validation::restitution_phases(c, phases);
      std::printf("%s,%s,%s,%g,%s,%.2f,%.6f,%.3e,%.3e\n", c.law.c_str(), c.integrator.c_str(),
                  c.wall ? "wall" : "pair", c.restitution, tc20 ? "t_c/20" : "auto",
                  r.contact_time / r.dt, r.expected, r.worst(), r.mean_error());
    }
  return 0;
}

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc), sets;
  if (args.size() == 1 && args[0] == "--hertz-table") return hertz_table();
  if (!args.empty() && args[0] == "--restitution-table" && args.size() <= 2)
    return restitution_table(args.size() == 2 ? std::stoi(args[1]) : 8);
  std::vector<std::string> positional;
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (args[k] == "--set" && k + 1 < args.size())
      sets.push_back(args[++k]);
    else
      positional.push_back(args[k]);
  }
  if (positional.size() != 2) {
    std::fprintf(stderr, "usage: demix_trace SCENARIO.toml OUT.csv [--set key=value]...\n");
    return kExitBadInput;
  }
  try {
    return trace(positional[0], positional[1], sets);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitFailure;
  }
}
