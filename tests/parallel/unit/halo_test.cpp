// Halo exchange and migration (parallel/): a system stepped over the ranks
// is bit-identical to the same system stepped serially (particles, lists,
// springs), in the situations a decomposition must survive: contacts across
// a boundary, particles that change rank with their springs, a particle that
// crosses two boundaries between rebuilds, ranks that own nothing, a rank
// whose whole subdomain lies inside a body. Run under mpirun with 3 or 4
// ranks.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <memory>
#include <set>

#include "../../unit/engine/engine_fixture.hpp"
#include "../../unit/geometry/mesh_fixtures.hpp"
#include "demix/engine/simulation.hpp"
#include "demix/parallel/comm.hpp"
#include "demix/parallel/ranks.hpp"

namespace demix {
namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || !std::memcmp(a.data(), b.data(), a.size() * sizeof(T)));
}

/// Every particle field, list and spring of the two systems, bit for bit.
void expect_identical(Simulation& serial, Simulation& ranked, std::uint64_t step) {
  Particles& a = serial.particles();
  Particles& b = ranked.particles();
  std::vector<std::string> fields;
  std::vector<bool> same;
  a.for_each_field([&](std::string_view name, auto&) { fields.emplace_back(name); });
  std::size_t k = 0;
  b.for_each_field([&](std::string_view, auto& f) {
    std::size_t m = 0;
    a.for_each_field([&](std::string_view, auto& g) {
      if (m++ == k) {
        if constexpr (std::is_same_v<decltype(f), decltype(g)>) same.push_back(same_bits(f, g));
      }
    });
    ++k;
  });
  for (std::size_t i = 0; i < fields.size(); ++i)
    EXPECT_TRUE(same[i]) << "field " << fields[i] << " differs at step " << step;
  const NeighborSearch& na = serial.neighbors();
  const NeighborSearch& nb = ranked.neighbors();
  EXPECT_TRUE(same_bits(na.pairs.row_start, nb.pairs.row_start)) << "step " << step;
  EXPECT_TRUE(same_bits(na.pairs.partner, nb.pairs.partner)) << "step " << step;
  EXPECT_TRUE(same_bits(na.pairs.spring, nb.pairs.spring)) << "step " << step;
  EXPECT_TRUE(same_bits(na.walls.element, nb.walls.element)) << "step " << step;
  EXPECT_TRUE(same_bits(na.walls.spring, nb.walls.spring)) << "step " << step;
  EXPECT_EQ(serial.last_forces().contacts(), ranked.last_forces().contacts()) << "step " << step;
  EXPECT_EQ(na.rebuilds(), nb.rebuilds());
}

/// Each step's view from rank 0: the whole system stepped by the ranks and
/// the decomposition that placed it.
using Watch = std::function<void(Simulation& serial, Simulation& ranked,
                                 const parallel::Decomposition& d, std::uint64_t step)>;

/// Steps the system over the ranks and serially, comparing every `every`
/// steps (rank 0; the others serve). rebalance: the imbalance threshold,
/// on particle counts (the same cuts in every run).
void step_both(Particles p, const WallSet& walls, const SimulationConfig& cfg, int steps, int every,
               const Watch& watch = {}, double rebalance = 1.2) {
  parallel::Ranks ranks(walls, cfg, {rebalance, false});
  if (parallel::rank() != 0) return ranks.serve();
  Simulation serial(p, walls, cfg);
  Simulation ranked(std::move(p), walls, cfg);
  ranked.attach(&ranks);
  for (int k = 1; k <= steps; ++k) {
    serial.step();
    ranked.step();
    if (k % every && k != steps) continue;
    expect_identical(serial, ranked, std::uint64_t(k));
    if (watch) watch(serial, ranked, ranks.share().decomposition(), std::uint64_t(k));
  }
}

SimulationConfig config(double skin = 1e-3) {
  SimulationConfig c;
  c.dt = 2e-5;
  c.skin = skin;
  c.law = test::paper_law();
  return c;
}

/// The owner of each particle at the last rebuild (rank 0's view).
std::vector<int> owners(Simulation& s, const parallel::Decomposition& d) {
  std::vector<int> o;
  for (const Vec3& x : s.neighbors().reference_positions())
    o.push_back(d.owner(x));
  return o;
}

TEST(Halo, ContactsAcrossBoundariesGiveTheSerialForcesOnBothSides) {
  std::uint64_t across = 0;
  step_both(test::busy_particles(), test::busy_walls(), config(), 200, 20,
            [&](Simulation&, Simulation& r, const parallel::Decomposition& d, std::uint64_t) {
              const std::vector<int> o = owners(r, d);
              const Particles& p = r.particles();
              const PairList& pl = r.neighbors().pairs;
              for (std::uint32_t i = 0; i < p.size(); ++i)
                for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e) {
                  const std::uint32_t j = pl.partner[e];
                  across += o[i] != o[j] && norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j];
                }
            });
  // Both particles of every such contact have the serial force (above).
  if (parallel::rank() == 0) {
    EXPECT_GT(across, 100u) << "too few contacts across a boundary";
  }
}

TEST(Migration, AParticleThatChangesRankKeepsItsSprings) {
  // The bar pushes the bed: particles change rank at rebuilds while touching.
  std::uint64_t moved_with_spring = 0;
  std::vector<int> before;
  std::vector<std::int64_t> ids;
  step_both(test::busy_particles(), test::busy_walls(2.0), config(), 400, 10,
            [&](Simulation&, Simulation& r, const parallel::Decomposition& d, std::uint64_t) {
              const std::vector<int> o = owners(r, d);
              const Particles& p = r.particles();
              const PairList& pl = r.neighbors().pairs;
              std::vector<int> now(p.size() + 1);
              std::vector<std::uint8_t> sprung(p.size() + 1, 0);
              for (std::uint32_t i = 0; i < p.size(); ++i) {
                now[std::size_t(p.id[i])] = o[i];
                for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e)
                  if (norm2(pl.spring[e]) > 0.0)
                    sprung[std::size_t(p.id[i])] = sprung[std::size_t(p.id[pl.partner[e]])] = 1;
              }
              if (!before.empty())
                for (std::size_t id = 1; id < now.size(); ++id)
                  moved_with_spring += before[id] != now[id] && sprung[id];
              before = std::move(now);
            });
  // Their springs are the serial run's, bit for bit (above).
  if (parallel::rank() == 0) {
    EXPECT_GT(moved_with_spring, 10u);
  }
}

TEST(Migration, AParticleCrossesTwoBoundariesBetweenRebuilds) {
  // Slabs thinner than half the skin: four columns of spheres 4 mm apart in
  // x (one per rank), a fast one flying through them all.
  Particles p;
  std::int64_t id = 0;
  for (int c = 0; c < 4; ++c)
    for (int ky = 0; ky < 5; ++ky)
      for (int kz = 0; kz < 6; ++kz)
        p.add(++id, 0.0005, 700.0, {0.004 * c, 0.0015 * ky, 0.0015 * kz});
  // Between the rows: it touches nothing on its way.
  p.add(++id, 0.0005, 700.0, {-0.002, 0.00075, 0.00075}, {40.0, 0.0, 0.0});
  const std::int64_t fast = id;
  SimulationConfig cfg = config(0.02);
  cfg.gravity = {};
  int most_crossed = 0;
  Vec3 last{-0.002, 0.00075, 0.00075};
  step_both(
      std::move(p), WallSet{}, cfg, 30, 1,
      [&](Simulation&, Simulation& r, const parallel::Decomposition& d, std::uint64_t) {
        const Particles& q = r.particles();
        for (std::uint32_t i = 0; i < q.size(); ++i) {
          if (q.id[i] != fast) continue;
          const Vec3 now = r.neighbors().reference_positions()[i];
          if (!(now == last)) {  // a rebuild: count the owners along the way
            std::set<int> seen;
            for (int s = 0; s <= 100; ++s)
              seen.insert(d.owner(last + (double(s) / 100.0) * (now - last)));
            most_crossed = std::max(most_crossed, int(seen.size()) - 1);
            last = now;
          }
        }
      },
      1e9);
  if (parallel::rank() == 0 && parallel::ranks() >= 3) {
    EXPECT_GE(most_crossed, 2) << "the fast particle never crossed two boundaries at once";
  }
}

TEST(Halo, RanksThatOwnNothing) {
  // Two touching spheres: on three or more ranks, some own nothing.
  Particles p;
  p.add(1, 0.01, 700.0, {0.0, 0.0, 0.0}, {0.01, 0.0, 0.0}, {0.0, 0.0, 3.0});
  p.add(2, 0.01, 700.0, {0.0199, 0.0, 0.0}, {-0.01, 0.0, 0.0});
  SimulationConfig cfg = config();
  cfg.gravity = {};
  std::set<int> used;
  step_both(std::move(p), WallSet{}, cfg, 300, 10,
            [&](Simulation&, Simulation& r, const parallel::Decomposition& d, std::uint64_t) {
              for (int o : owners(r, d))
                used.insert(o);
            });
  if (parallel::rank() == 0) {
    EXPECT_LT(int(used.size()), parallel::ranks());
  }
}

/// A channel along x of square section kChannel (planes at y, z = 0 and
/// kChannel, an end wall at x = kChannelEnd) and a piston: a solid box body
/// (a closed mesh, normals outward) filling the section, its front face at
/// x = kPistonFront, moving +x at kPistonSpeed for kPistonTravel, then back.
constexpr double kChannel = 0.025, kChannelEnd = 0.22, kPistonFront = 0.004;
constexpr double kPistonSpeed = 3.0, kPistonTravel = 0.07;
const Vec3 kPistonLo{-0.2, -0.01, -0.01}, kPistonHi{kPistonFront, kChannel + 0.01, kChannel + 0.01};

WallSet piston_channel() {
  const std::vector<Plane> planes = {{{0, 0, 0}, {0, 1, 0}},
                                     {{0, kChannel, 0}, {0, -1, 0}},
                                     {{0, 0, 0}, {0, 0, 1}},
                                     {{0, 0, kChannel}, {0, 0, -1}},
                                     {{kChannelEnd, 0, 0}, {-1, 0, 0}}};
  Body piston;
  piston.name = "piston";
  auto shape = std::make_shared<BodyMesh>();
  shape->mesh = test::box(kPistonLo, kPistonHi, 2).mesh();
  shape->closed_solid = true;
  piston.shape = std::move(shape);
  piston.motion.type = Motion::Type::kTriangle;
  piston.motion.direction = {1, 0, 0};
  piston.motion.speed = kPistonSpeed;
  piston.motion.travel = kPistonTravel;
  return WallSet(planes, {piston});
}

/// Whether the box [lo, hi] clipped to the channel is inside [a, b].
bool inside(Vec3 lo, Vec3 hi, const Vec3& a, const Vec3& b) {
  lo = {std::max(lo.x, 0.0), std::max(lo.y, 0.0), std::max(lo.z, 0.0)};
  hi = {std::min(hi.x, kChannelEnd), std::min(hi.y, kChannel), std::min(hi.z, kChannel)};
  return lo.x < hi.x && a.x <= lo.x && a.y <= lo.y && a.z <= lo.z && hi.x <= b.x && hi.y <= b.y &&
         hi.z <= b.z;
}

TEST(Halo, ARankWhoseSubdomainLiesInsideABody) {
  // Twelve layers of 2 x 2 spheres (radius 5 mm: contacts of about 20
  // steps) fly down the channel a little slower than the piston, which
  // catches up and pushes them: the slabs of the first ranks (the cuts stay
  // those of the start, along x) empty and the piston covers them whole.
  // Such a rank's lists hold nothing, yet its rebuild decision must stay
  // every rank's (the piston's travel since its last rebuild), or the ranks
  // wait for each other for ever; the piston's springs travel with the
  // particles bit for bit, signed zeros included.
  Rng rng(11);
  Particles p;
  std::int64_t id = 0;
  for (int ix = 0; ix < 12; ++ix)
    for (int iy = 0; iy < 2; ++iy)
      for (int iz = 0; iz < 2; ++iz) {
        const Vec3 x{0.01 + 0.0103 * ix, 0.00625 + 0.0125 * iy, 0.00625 + 0.0125 * iz};
        const Vec3 v{kPistonSpeed * rng.uniform(0.95, 0.97), rng.uniform(-0.05, 0.05),
                     rng.uniform(-0.05, 0.05)};
        p.add(++id, rng.uniform(0.0049, 0.005), 700.0, x, v);
      }
  SimulationConfig cfg = config();
  cfg.gravity = {};
  std::uint64_t inside_steps = 0, piston_springs = 0;
  step_both(
      std::move(p), piston_channel(), cfg, 1200, 10,
      [&](Simulation&, Simulation& r, const parallel::Decomposition& d, std::uint64_t) {
        const Vec3 s = r.walls().bodies()[0].motion.offset(r.time());
        const std::vector<int> o = owners(r, d);
        for (int k = 0; k < d.parts(); ++k) {
          Vec3 lo, hi;
          d.box(k, lo, hi);
          if (inside(lo, hi, kPistonLo + s, kPistonHi + s) &&
              std::find(o.begin(), o.end(), k) == o.end()) {
            ++inside_steps;
            break;
          }
        }
        const WallList& wl = r.neighbors().walls;
        for (std::size_t e = 0; e < wl.element.size(); ++e)
          piston_springs += wl.element[e] >= r.walls().key_base(0) && norm2(wl.spring[e]) > 0.0;
      },
      1e9);
  if (parallel::rank() == 0) {
    EXPECT_GE(inside_steps, 10u) << "no rank's subdomain lay inside the piston for long";
    EXPECT_GT(piston_springs, 0u) << "nothing touched the piston";
  }
}

}  // namespace
}  // namespace demix
