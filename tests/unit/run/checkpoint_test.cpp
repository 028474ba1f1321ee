// Checkpoints: a restored simulation continues bit-identically, and a damaged,
// truncated or foreign file is refused with an InputError.
#include "demix/run/checkpoint.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>

#include "demix/core/error.hpp"
#include "demix/scenario/setup.hpp"

namespace demix {
namespace {

constexpr const char* kScenario = R"(
[simulation]
duration = 0.1
seed = 3
integrator = "INTEGRATOR"
[domain]
size = [0.06, 0.12, 0.06]
[material]
youngs_modulus = 1.0e6
[particles]
count = 60
radius = { min = 0.004, max = 0.007 }
[[body]]
name = "bar"
rectangles = [ { origin = [0.015, 0.0, 0.0], u = [0.0, 0.015, 0.0], v = [0.0, 0.0, 0.06] } ]
motion = { type = "sine", direction = [1.0, 0.0, 0.0], amplitude = 0.01, frequency = 2.0 }
)";

ScenarioSource source(const std::string& integrator) {
  ScenarioSource s;
  s.name = "test.toml";
  s.base_dir = "/tmp";
  s.text = kScenario;
  s.text.replace(s.text.find("INTEGRATOR"), 10, integrator);
  return s;
}

struct TestRun {
  Scenario sc;
  Derived d;
  Simulation sim;
  explicit TestRun(const ScenarioSource& src) : TestRun(src.read()) {}
  explicit TestRun(Scenario s)
      : sc(std::move(s)), d(derive(sc, make_particles(sc))), sim(build()) {}
  Simulation build() { return Simulation(make_particles(sc), make_walls(sc), make_config(sc, d)); }
};

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_identical(Simulation& a, Simulation& b) {
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.neighbors().rebuilds(), b.neighbors().rebuilds());
  a.particles().for_each_field([&](std::string_view name, auto& f) {
    b.particles().for_each_field([&](std::string_view name_b, auto& g) {
      if constexpr (std::is_same_v<decltype(f), decltype(g)>) {
        if (name == name_b) {
          EXPECT_TRUE(same_bytes(f, g)) << "field " << name;
        }
      }
    });
  });
  EXPECT_TRUE(same_bytes(a.neighbors().pairs.partner, b.neighbors().pairs.partner));
  EXPECT_TRUE(same_bytes(a.neighbors().pairs.spring, b.neighbors().pairs.spring));
  EXPECT_TRUE(same_bytes(a.neighbors().walls.spring, b.neighbors().walls.spring));
}

void continues_exactly(const std::string& integrator) {
  const ScenarioSource src = source(integrator);
  TestRun a(src);
  // Settle frozen for a while, then move: the checkpoint falls mid-run.
  a.sim.freeze_bodies(true);
  for (int k = 0; k < 300; ++k)
    a.sim.step();
  a.sim.freeze_bodies(false);
  a.sim.reset_clock(0.0);
  for (int k = 0; k < 700; ++k)
    a.sim.step();
  RunProgress progress;
  progress.phase = RunProgress::Phase::kProduction;
  progress.step = 700;
  progress.overlap_sum = 0.125;
  progress.phase_locked = "0,0,1e-06,2e-06,40\n1,20,3e-06,4e-06,41\n";
  progress.phase_locked_rows = 2;
  const std::string bytes = encode_checkpoint(src, a.d, progress, a.sim, nullptr);

  Checkpoint c = decode_checkpoint(bytes, "ckpt");
  EXPECT_EQ(c.source.text, src.text);
  EXPECT_EQ(c.derived_fingerprint, derived_fingerprint(a.d));
  EXPECT_EQ(c.progress.step, 700u);
  EXPECT_EQ(c.progress.overlap_sum, 0.125);
  EXPECT_EQ(c.progress.phase_locked, progress.phase_locked);
  EXPECT_EQ(c.progress.phase_locked_rows, 2u);
  EXPECT_FALSE(c.analysis);
  TestRun b(c.source);
  restore_simulation(b.sim, std::move(c.simulation), "ckpt");
  expect_identical(a.sim, b.sim);
  for (int k = 0; k < 1500; ++k)
    a.sim.step(), b.sim.step();
  EXPECT_GT(a.sim.neighbors().rebuilds(), 2u);
  expect_identical(a.sim, b.sim);
  // And the state moved: the comparison is not of two idle beds.
  EXPECT_GT(a.sim.particles().kinetic_energy(), 0.0);
}

TEST(Checkpoint, Gear6ContinuesBitIdentically) {
  continues_exactly("gear6");
}
TEST(Checkpoint, VerletContinuesBitIdentically) {
  continues_exactly("verlet");
}

TEST(Checkpoint, AnalysisStateRoundTrips) {
  const ScenarioSource src = source("gear6");
  TestRun a(src);
  PaperAnalysisParams params;
  params.box = a.sc.domain.size;
  params.r_min = 0.004, params.r_max = 0.007, params.velocity_cell = 0.01;
  PaperAnalysis analysis(params, a.sim.particles().id, a.sim.particles().radius);
  for (int s = 0; s < 5; ++s) {
    for (int k = 0; k < 50; ++k)
      a.sim.step();
    const Particles& p = a.sim.particles();
    analysis.sample(a.sim.time(), p.id, p.x, p.v, p.radius);
  }
  const std::string bytes = encode_checkpoint(src, a.d, RunProgress{}, a.sim, &analysis.state());
  Checkpoint c = decode_checkpoint(bytes, "ckpt");
  ASSERT_TRUE(c.analysis);
  PaperAnalysis fresh(params, a.sim.particles().id, a.sim.particles().radius);
  restore_analysis(fresh, std::move(*c.analysis), "ckpt");
  const PaperAnalysisState &x = analysis.state(), &y = fresh.state();
  EXPECT_EQ(y.pb.samples, 5u);
  EXPECT_EQ(x.pb.integral, y.pb.integral);
  EXPECT_EQ(x.pb.t_last, y.pb.t_last);
  EXPECT_EQ(x.velocity.samples, y.velocity.samples);
  for (int k = 0; k < 3; ++k) {
    const PlaneField &f = x.velocity.plane[k], &g = y.velocity.plane[k];
    EXPECT_TRUE(same_bytes(f.sum_a, g.sum_a));
    EXPECT_TRUE(same_bytes(f.sum_b, g.sum_b));
    EXPECT_TRUE(same_bytes(f.count, g.count));
    EXPECT_TRUE(same_bytes(f.msum_a, g.msum_a));
    EXPECT_TRUE(same_bytes(f.msum_b, g.msum_b));
    EXPECT_TRUE(same_bytes(f.mass, g.mass));
    EXPECT_TRUE(same_bytes(f.tsum_a, g.tsum_a));
    EXPECT_TRUE(same_bytes(f.tsum_b, g.tsum_b));
    EXPECT_TRUE(same_bytes(f.occupied, g.occupied));
  }
  EXPECT_EQ(y.counts.samples, 5u);
  EXPECT_EQ(x.counts.lacey_nan, y.counts.lacey_nan);
  EXPECT_EQ(x.counts.phi_nan, y.counts.phi_nan);
  EXPECT_EQ(x.trajectories.chosen, y.trajectories.chosen);
  EXPECT_TRUE(same_bytes(x.trajectories.rows, y.trajectories.rows));
  EXPECT_EQ(x.histogram.counts, y.histogram.counts);

  // An analysis of other parameters does not take the state.
  PaperAnalysisParams other = params;
  other.velocity_cell = 0.02;
  PaperAnalysis mismatched(other, a.sim.particles().id, a.sim.particles().radius);
  Checkpoint c2 = decode_checkpoint(bytes, "ckpt");
  EXPECT_THROW(restore_analysis(mismatched, std::move(*c2.analysis), "ckpt"), InputError);
}

std::string message_of(const std::string& bytes) {
  try {
    decode_checkpoint(bytes, "run/checkpoint.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Checkpoint, DamagedTruncatedAndForeignFilesAreRefused) {
  const ScenarioSource src = source("gear6");
  TestRun a(src);
  for (int k = 0; k < 20; ++k)
    a.sim.step();
  const std::string good = encode_checkpoint(src, a.d, RunProgress{}, a.sim, nullptr);
  ASSERT_NO_THROW(decode_checkpoint(good, "x"));

  EXPECT_NE(message_of("").find("not a demix checkpoint"), std::string::npos);
  EXPECT_NE(message_of("hello, world, this is a text file\n").find("not a demix checkpoint"),
            std::string::npos);
  // Every truncation, at a spread of lengths.
  for (std::size_t len = 0; len < good.size(); len += 1 + good.size() / 97) {
    const std::string m = message_of(good.substr(0, len));
    EXPECT_TRUE(m.find("truncated") != std::string::npos ||
                m.find("not a demix checkpoint") != std::string::npos)
        << len << ": " << m;
  }
  // Any flipped byte of the payload.
  for (std::size_t at = 32; at < good.size(); at += 1 + good.size() / 101) {
    std::string bad = good;
    bad[at] ^= 0x20;
    EXPECT_NE(message_of(bad).find("corrupt"), std::string::npos) << at;
  }
  // Another format version, another byte order.
  std::string v2 = good;
  v2[8] = char(kCheckpointVersion + 1);
  EXPECT_NE(message_of(v2).find(fmt::format("format version {}", kCheckpointVersion + 1)),
            std::string::npos)
      << message_of(v2);
  std::string swapped = good;
  std::swap(swapped[12], swapped[15]);
  EXPECT_NE(message_of(swapped).find("byte order"), std::string::npos);
  // Every message names the file.
  EXPECT_NE(message_of(v2).find("run/checkpoint.bin"), std::string::npos);
}

TEST(Checkpoint, StateOfAnotherScenarioIsRefused) {
  const ScenarioSource src = source("gear6");
  TestRun a(src);
  Checkpoint c = decode_checkpoint(encode_checkpoint(src, a.d, RunProgress{}, a.sim, nullptr), "c");
  ScenarioSource other = src;
  other.overrides = {"particles.count=61"};
  TestRun b(other);
  try {
    restore_simulation(b.sim, std::move(c.simulation), "c");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("60 particles"), std::string::npos) << e.what();
  }
  ScenarioSource verlet = source("verlet");
  TestRun v(verlet);
  Checkpoint c2 =
      decode_checkpoint(encode_checkpoint(src, a.d, RunProgress{}, a.sim, nullptr), "c");
  EXPECT_THROW(restore_simulation(v.sim, std::move(c2.simulation), "c"), InputError);
}

}  // namespace
}  // namespace demix
