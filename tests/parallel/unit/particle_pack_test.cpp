// parallel/particle_pack: keep_particles compacts every field of a share to
// the rows that stay, in order, and leaves the fields the integrator does not
// use empty; a particle packed and unpacked is the same in every field.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "demix/parallel/particle_pack.hpp"

namespace demix::parallel {
namespace {

/// n spheres whose fields all differ (the Gear derivatives too, if stored).
Particles numbered(std::size_t n, bool gear) {
  Particles p;
  for (std::size_t i = 0; i < n; ++i)
    p.add(std::int64_t(100 + i), 0.001 * double(i + 1), 700.0, {double(i), 0.5, -double(i)},
          {0.1 * double(i), 0.0, 0.0}, {0.0, 0.0, 0.2 * double(i)});
  p.set_gear_storage(gear);
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i] = {double(i), 1.0, 2.0};
    p.torque[i] = {3.0, double(i), 4.0};
    if (!gear) continue;
    for (int k = 0; k < 4; ++k) {
      p.x_deriv[std::size_t(k)][i] = {double(k), double(i), 1.0};
      p.w_deriv[std::size_t(k)][i] = {double(i), double(k), 2.0};
    }
  }
  return p;
}

/// Every field of particle i of a and j of b, bit for bit (names the first that differs).
std::string differs(Particles& a, std::size_t i, Particles& b, std::size_t j) {
  std::vector<std::string> names;
  std::vector<Bytes> of_a, of_b;
  const auto take = [](Particles& p, std::size_t k, std::vector<std::string>& nm,
                       std::vector<Bytes>& out) {
    p.for_each_field([&](std::string_view name, auto& f) {
      nm.emplace_back(name);
      Bytes bytes;
      if (k < f.size()) {
        Packer pk(bytes);
        pk.put(f[k]);
      }
      out.push_back(bytes);
    });
  };
  take(a, i, names, of_a);
  std::vector<std::string> unused;
  take(b, j, unused, of_b);
  for (std::size_t f = 0; f < names.size(); ++f)
    if (of_a[f] != of_b[f]) return names[f];
  return "";
}

TEST(KeepParticles, KeepsTheRowsInOrderInEveryField) {
  for (const bool gear : {true, false}) {
    Particles p = numbered(7, gear);
    Particles before = numbered(7, gear);
    const std::vector<std::uint32_t> rows{0, 2, 3, 6};
    keep_particles(p, rows);
    ASSERT_EQ(p.size(), rows.size());
    p.for_each_field([&](std::string_view name, auto& f) {
      const bool derivative = is_derivative(name);
      EXPECT_EQ(f.size(), derivative && !gear ? 0u : rows.size()) << name;
    });
    for (std::size_t k = 0; k < rows.size(); ++k)
      EXPECT_EQ(differs(p, k, before, rows[k]), "") << "row " << k << ", gear " << gear;
  }
}

TEST(KeepParticles, NoRowsLeavesAnEmptyShare) {
  Particles p = numbered(3, true);
  keep_particles(p, {});
  EXPECT_EQ(p.size(), 0u);
  EXPECT_TRUE(p.id.empty());
  EXPECT_TRUE(p.x_deriv[3].empty());
}

TEST(PutParticle, PackedAndUnpackedIsTheSameParticle) {
  for (const bool gear : {true, false}) {
    Particles p = numbered(4, gear);
    Bytes b;
    Packer out(b);
    put_particle(out, p, 2, gear);
    put_particle(out, p, 0, gear);
    Particles q;
    Unpacker in(b);
    get_particle(in, q, gear);
    get_particle(in, q, gear);
    EXPECT_TRUE(in.done());
    ASSERT_EQ(q.size(), 2u);
    EXPECT_EQ(differs(q, 0, p, 2), "") << "gear " << gear;
    EXPECT_EQ(differs(q, 1, p, 0), "") << "gear " << gear;
  }
}

}  // namespace
}  // namespace demix::parallel
