// The force pass against a brute-force reference written in the plainest
// way (every pair, every wall element, the paper's law called directly), and
// the neighbour lists against brute force.
#include "demix/engine/forces.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "engine_fixture.hpp"

namespace demix {
namespace {

using contact::ContactState;

struct Reference {
  std::vector<Vec3> force, torque;
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> pair_spring;   // (id of i, id of j)
  std::map<std::pair<std::int64_t, std::uint32_t>, Vec3> wall_spring;  // (id, element)
  std::set<std::pair<std::int64_t, std::uint32_t>> wall_touching;      // contacts taken
  std::uint64_t pair_contacts = 0, wall_contacts = 0;
  double max_rel = 0;
};

/// Every pair i < j and every wall element of every particle, with the
/// springs as the lists hold them (keyed by ids), without any list.
Reference reference_forces(const contact::PaperLaw& law, const Particles& p, const PairList& pl,
                           const WallList& wl, const WallSet& walls, const Vec3& g, double dt) {
  Reference ref;
  const std::size_t n = p.size();
  ref.force.assign(n, Vec3{});
  ref.torque.assign(n, Vec3{});
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t e = pl.row_start[i]; e < pl.row_start[i + 1]; ++e)
      ref.pair_spring[{p.id[i], p.id[pl.partner[e]]}] = pl.spring[e];
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t e = wl.row_start[i]; e < wl.row_start[i + 1]; ++e)
      ref.wall_spring[{p.id[i], wl.element[e]}] = wl.spring[e];
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = p.x[i] - p.x[j];
      const double dist = norm(d), rs = p.radius[i] + p.radius[j];
      if (dist >= rs) continue;
      const Vec3 nrm = d * (1.0 / dist);
      const double h = rs - dist;
      const double arm_i = p.radius[i] - 0.5 * h, arm_j = p.radius[j] - 0.5 * h;
      ContactState s;
      s.n = nrm;
      s.overlap = h;
      s.r_eff = p.radius[i] * p.radius[j] / rs;
      s.m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      s.v_rel = p.v[i] - p.v[j] - arm_i * cross(p.w[i], nrm) - arm_j * cross(p.w[j], nrm);
      s.dt = dt;
      Vec3& spring = ref.pair_spring[{p.id[i], p.id[j]}];
      const Vec3 f = law.pair(s, spring).force;
      ref.force[i] += f;
      ref.force[j] -= f;
      ref.torque[i] -= arm_i * cross(nrm, f);
      ref.torque[j] -= arm_j * cross(nrm, f);
      ++ref.pair_contacts;
      ref.max_rel = std::max(ref.max_rel, h / std::min(p.radius[i], p.radius[j]));
    }
  // Walls: per group, faces always; an edge or corner only if it is the
  // deepest of a group without face contact.
  for (std::uint32_t i = 0; i < n; ++i) {
    std::map<int, std::vector<std::uint32_t>> groups;
    for (std::uint32_t el = 0; el < walls.size(); ++el)
      groups[walls.element(el).group].push_back(el);
    for (const auto& [group, elements] : groups) {
      bool has_face = false;
      double deepest_h = 0;
      std::uint32_t deepest = ~0u;
      for (std::uint32_t el : elements) {
        const WallHit hit = walls.closest(el, p.x[i]);
        const double h = p.radius[i] - hit.distance;
        if (h <= 0) continue;
        if (hit.feature == Feature::kFace)
          has_face = true;
        else if (h > deepest_h)
          deepest_h = h, deepest = el;
      }
      for (std::uint32_t el : elements) {
        const WallHit hit = walls.closest(el, p.x[i]);
        const double h = p.radius[i] - hit.distance;
        const bool face = hit.feature == Feature::kFace;
        const bool take = h > 0 && (face || elements.size() == 1 || (!has_face && el == deepest));
        if (!take) continue;
        const double arm = p.radius[i] - 0.5 * h;
        ContactState s;
        s.n = hit.normal;
        s.overlap = h;
        s.r_eff = p.radius[i];
        s.m_eff = p.mass[i];
        s.v_rel = p.v[i] - arm * cross(p.w[i], hit.normal) - hit.velocity;
        s.dt = dt;
        const Vec3 f = law.wall(s, ref.wall_spring[{p.id[i], el}]).force;
        ref.wall_touching.insert({p.id[i], el});
        ref.force[i] += f;
        ref.torque[i] -= arm * cross(hit.normal, f);
        ++ref.wall_contacts;
        ref.max_rel = std::max(ref.max_rel, h / p.radius[i]);
      }
    }
    ref.force[i] += p.mass[i] * g;
  }
  return ref;
}

double max_norm(const std::vector<Vec3>& v) {
  double m = 0;
  for (const Vec3& a : v)
    m = std::max(m, norm(a));
  return m;
}

TEST(Forces, MatchBruteForceReference) {
  Simulation sim(test::busy_particles(), test::busy_walls(), test::busy_config());
  sim.freeze_bodies(false);
  for (int k = 0; k < 150; ++k)  // springs of every age, a rebuild or two
    sim.step();
  Particles p = sim.particles();
  NeighborSearch nb = sim.neighbors();
  const auto& law = std::get<contact::PaperLaw>(sim.config().law);
  const Vec3 g = sim.config().gravity;
  const double dt = sim.config().dt;
  const Reference ref = reference_forces(law, p, nb.pairs, nb.walls, sim.walls(), g, dt);
  const ForceStats stats = compute_forces(sim.config().law, p, nb, sim.walls(), g, dt);

  ASSERT_GT(ref.pair_contacts, 500u);
  ASSERT_GT(ref.wall_contacts, 15u);
  EXPECT_EQ(stats.pair_contacts, ref.pair_contacts);
  EXPECT_EQ(stats.wall_contacts, ref.wall_contacts);
  EXPECT_EQ(stats.max_relative_overlap, ref.max_rel);
  // Sums in another order: equal to round-off.
  const double f_scale = max_norm(ref.force), t_scale = max_norm(ref.torque);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LE(norm(p.force[i] - ref.force[i]), 1e-13 * f_scale) << "particle " << p.id[i];
    EXPECT_LE(norm(p.torque[i] - ref.torque[i]), 1e-13 * t_scale) << "particle " << p.id[i];
  }
  // Each spring is one contact's own history: a wall's bit-identical (its
  // kernel is the law inlined), a pair's to the round-off of the force
  // pass's own kernel for the law (fast reciprocals and square roots,
  // force_paths_test.cpp), 1e-12 of its length.
  std::size_t wall_springs = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = nb.pairs.row_start[i]; e < nb.pairs.row_start[i + 1]; ++e) {
      const std::uint32_t j = nb.pairs.partner[e];
      const Vec3 d = p.x[i] - p.x[j];
      const bool touching = norm(d) < p.radius[i] + p.radius[j];
      const Vec3 want = touching ? ref.pair_spring.at({p.id[i], p.id[j]}) : Vec3{};
      EXPECT_LE(norm(nb.pairs.spring[e] - want), 1e-12 * norm(want)) << p.id[i] << "-" << p.id[j];
    }
    // A wall entry's spring: the reference's if it took the contact, else
    // cleared.
    for (std::uint32_t e = nb.walls.row_start[i]; e < nb.walls.row_start[i + 1]; ++e) {
      const std::pair<std::int64_t, std::uint32_t> key{p.id[i], nb.walls.element[e]};
      const bool touching = ref.wall_touching.count(key) > 0;
      const Vec3 want = touching ? ref.wall_spring.at(key) : Vec3{};
      EXPECT_EQ(nb.walls.spring[e], want) << "particle " << p.id[i] << ", element " << key.second;
      wall_springs += want != Vec3{};
    }
  }
  EXPECT_GT(wall_springs, 15u) << "the check should see wall contacts with a history";
}

TEST(Forces, NewtonsThirdLawForPairs) {
  Particles p = test::busy_particles();
  NeighborSearch nb(1e-3);
  nb.rebuild(p, WallSet{});
  const auto cfg = test::busy_config();
  compute_forces(cfg.law, p, nb, WallSet{}, Vec3{}, cfg.dt);
  Vec3 sum{};
  double scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    sum += p.force[i], scale = std::max(scale, norm(p.force[i]));
  EXPECT_LE(norm(sum), 1e-12 * scale * double(p.size()));
}

/// The lists against brute force: every pair closer than the skin (and no
/// other), rows ascending, the transpose exact, every wall element closer
/// than the skin; springs of persisting pairs carried over a rebuild that
/// reorders the particles.
TEST(NeighborSearch, ListsMatchBruteForceAndCarrySprings) {
  Simulation sim(test::busy_particles(), test::busy_walls(), test::busy_config());
  sim.freeze_bodies(false);
  for (int k = 0; k < 120; ++k)
    sim.step();
  Particles p = sim.particles();
  NeighborSearch nb = sim.neighbors();
  const double skin = nb.skin();
  // Remember the springs by id pair, move the particles a little and rebuild.
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> before;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nb.pairs.row_start[i]; e < nb.pairs.row_start[i + 1]; ++e)
      if (nb.pairs.spring[e] != Vec3{}) {
        before[{p.id[i], p.id[nb.pairs.partner[e]]}] = nb.pairs.spring[e];
        before[{p.id[nb.pairs.partner[e]], p.id[i]}] = -nb.pairs.spring[e];
      }
  ASSERT_GT(before.size(), 500u);
  Rng rng(3);
  for (Vec3& x : p.x)
    x += Vec3{rng.uniform(-2e-4, 2e-4), rng.uniform(-2e-4, 2e-4), rng.uniform(-2e-4, 2e-4)};
  nb.rebuild(p, sim.walls());

  const std::size_t n = p.size();
  std::set<std::pair<std::uint32_t, std::uint32_t>> want, got;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j] + skin) {
        want.insert({i, j});
      }
  std::size_t carried = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t e = nb.pairs.row_start[i]; e < nb.pairs.row_start[i + 1]; ++e) {
      const std::uint32_t j = nb.pairs.partner[e];
      got.insert({i, j});
      if (e > nb.pairs.row_start[i]) {
        EXPECT_LT(nb.pairs.partner[e - 1], j);
      }
      const auto it = before.find({p.id[i], p.id[j]});
      EXPECT_EQ(nb.pairs.spring[e], it == before.end() ? Vec3{} : it->second);
      carried += it != before.end();
    }
  EXPECT_EQ(got, want);
  EXPECT_EQ(carried, before.size() / 2);
  // Transpose.
  std::vector<std::vector<std::uint32_t>> col(n);
  for (std::uint32_t e = 0; e < nb.pairs.entries(); ++e)
    col[nb.pairs.partner[e]].push_back(e);
  for (std::uint32_t j = 0; j < n; ++j) {
    const std::vector<std::uint32_t> c(nb.pairs.col_entry.begin() + nb.pairs.col_start[j],
                                       nb.pairs.col_entry.begin() + nb.pairs.col_start[j + 1]);
    EXPECT_EQ(c, col[j]);
  }
  // Walls.
  const WallSet& walls = sim.walls();
  for (std::uint32_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> els;
    for (std::uint32_t el = 0; el < walls.size(); ++el)
      if (walls.closest(el, p.x[i]).distance < p.radius[i] + skin) {
        els.push_back(el);
      }
    const std::vector<std::uint32_t> listed(nb.walls.element.begin() + nb.walls.row_start[i],
                                            nb.walls.element.begin() + nb.walls.row_start[i + 1]);
    EXPECT_EQ(listed, els) << "particle " << p.id[i];
  }
}

}  // namespace
}  // namespace demix
