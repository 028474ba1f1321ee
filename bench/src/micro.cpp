// Micro-benchmarks of the engine's kernels on the settled bed of the peers'
// scenario (1600 spheres; the /10 variants tile it to 16 000). Rates are per
// particle (items_per_second), except the contact law (per contact).
//
//   build/bench/demix_bench [--benchmark_filter=...] [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <variant>

#include "bed.hpp"
#include "demix/analysis/mixing.hpp"
#include "demix/engine/detail/force_kernels.hpp"

namespace demix::bench {
namespace {

int tiles(const benchmark::State& state) {
  return int(state.range(0));
}
// 1 -> 1 x 1 tile (1600 spheres), 10 -> 5 x 2 tiles (16 000).
int tiles_x(int t) {
  return t == 10 ? 5 : t;
}
int tiles_z(int t) {
  return t == 10 ? 2 : 1;
}

/// The paper law alone, on the contacts of the settled bed (their states as
/// the engine hands them over), one call per contact.
void BM_ContactLaw(benchmark::State& state) {
  Simulation sim = settled_simulation();
  const Particles& p = sim.particles();
  const PairList& pl = sim.neighbors().pairs;
  std::vector<contact::ContactState> states;
  std::vector<Vec3> springs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
      const std::uint32_t j = pl.partner[e];
      const Vec3 d = p.x[i] - p.x[j];
      const double dist = norm(d), rs = p.radius[i] + p.radius[j];
      if (dist >= rs) continue;
      contact::ContactState s;
      s.n = d * (1.0 / dist);
      s.overlap = rs - dist;
      s.r_eff = p.radius[i] * p.radius[j] / rs;
      s.m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      s.v_rel = p.v[i] - p.v[j] - (p.radius[i] - 0.5 * s.overlap) * cross(p.w[i], s.n) -
                (p.radius[j] - 0.5 * s.overlap) * cross(p.w[j], s.n);
      s.dt = sim.config().dt;
      states.push_back(s);
      springs.push_back(pl.spring[e]);
    }
  const auto& law = std::get<contact::PaperLaw>(sim.config().law);
  for (auto _ : state) {
    Vec3 sum{};
    for (std::size_t c = 0; c < states.size(); ++c)
      sum += law.pair(states[c], springs[c]).force;
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(states.size()));
  state.counters["contacts"] = double(states.size());
}
BENCHMARK(BM_ContactLaw);

/// The whole force pass (pairs, walls, gravity; no rebuild).
void BM_ForcePass(benchmark::State& state) {
  Simulation sim = settled_simulation(tiles_x(tiles(state)), tiles_z(tiles(state)));
  ForceWorkspace workspace;
  for (auto _ : state) {
    const ForceStats s =
        compute_forces(sim.config().law, sim.particles(), sim.neighbors(), sim.walls(),
                       sim.config().gravity, sim.config().dt, workspace);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(sim.particles().size()));
  state.counters["contacts"] = double(sim.last_forces().contacts());
}
BENCHMARK(BM_ForcePass)->Arg(1)->Arg(10);

/// The pair kernel alone on the touching pairs of the settled bed, listed
/// once: Arg 0 the generic kernel (the law inlined in a loop the compiler
/// vectorises, IEEE division and square root), Arg 1 the force pass's own
/// kernel for the law (for the paper law with AVX-512: intrinsics, fast
/// reciprocals, whole records instead of gathers). Per pair.
void BM_PairKernel(benchmark::State& state) {
  Simulation sim = settled_simulation(1, 1);
  Particles& p = sim.particles();
  PairList pl = sim.neighbors().pairs;
  std::vector<std::uint32_t> slot(pl.entries());
  ForceWorkspace::Block b;
  b.reserve_pairs(pl.entries() + 8);
  const std::size_t nc = detail::list_touching_pairs_scalar(p, pl, 0, std::uint32_t(p.size()), b,
                                                            slot.data(), pl.entries());
  ColumnTable<ReactionColumns> reactions;
  reactions.reserve(nc);
  for (auto _ : state) {
    if (state.range(0) == 0)
      detail::run_pair_kernel_generic(sim.config().law, p, nc, sim.config().dt, b,
                                      reactions.columns());
    else
      detail::run_pair_kernel(sim.config().law, p, nc, sim.config().dt, b, reactions.columns());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(nc));
}
BENCHMARK(BM_PairKernel)->Arg(0)->Arg(1);

/// Neighbour-list rebuild: cell sort, permutation, pair and wall lists,
/// springs carried over.
void BM_NeighborRebuild(benchmark::State& state) {
  Simulation sim = settled_simulation(tiles_x(tiles(state)), tiles_z(tiles(state)));
  for (auto _ : state)
    sim.neighbors().rebuild(sim.particles(), sim.walls());
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(sim.particles().size()));
  state.counters["entries"] = double(sim.neighbors().pairs.entries());
}
BENCHMARK(BM_NeighborRebuild)->Arg(1)->Arg(10);

/// Gear-6 predictor and corrector over all particles (no forces between).
void BM_Gear6(benchmark::State& state) {
  Simulation sim = settled_simulation();
  Particles& p = sim.particles();
  const Gear6 gear(sim.config().dt);
  for (auto _ : state) {
    gear.predict(p, ParticleRange{0, p.size()});
    gear.correct(p, ParticleRange{0, p.size()});
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(p.size()));
}
BENCHMARK(BM_Gear6);

/// One whole time step (predict, bar, rebuild when due, forces, correct).
void BM_Step(benchmark::State& state) {
  Simulation sim = settled_simulation(tiles_x(tiles(state)), tiles_z(tiles(state)));
  for (auto _ : state)
    sim.step();
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(sim.particles().size()));
}
BENCHMARK(BM_Step)->Arg(1)->Arg(10);

/// The mixing measure Π (Eqs. 3-7) with R_V = 0.03 m.
void BM_MixingMeter(benchmark::State& state) {
  const Particles p = settled_bed(tiles_x(tiles(state)), tiles_z(tiles(state)));
  MixingMeter meter(0.03);
  for (auto _ : state) {
    const MixingResult r = meter.measure(p.x, p.v);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(p.size()));
}
BENCHMARK(BM_MixingMeter)->Arg(1)->Arg(10);

}  // namespace
}  // namespace demix::bench

BENCHMARK_MAIN();
