// The integrators' loops over components give the same bits as their
// per-particle form (which reads as the textbook scheme).
#include "demix/integrate/integrators.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "demix/core/rng.hpp"

namespace demix {
namespace {

Particles random_particles(std::size_t n) {
  Rng rng(11);
  Particles p;
  const auto u = [&] { return Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}; };
  for (std::size_t i = 0; i < n; ++i)
    p.add(std::int64_t(i), rng.uniform(0.005, 0.015), 700.0, u(), u(), u());
  p.set_gear_storage(true);
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i] = u(), p.torque[i] = u();
    for (int k = 0; k < 4; ++k)
      p.x_deriv[k][i] = u() * 1e-6, p.w_deriv[k][i] = u() * 1e-3;
  }
  return p;
}

bool same_bits(Particles& a, Particles& b) {
  bool same = true;
  std::vector<std::vector<Vec3>*> fa, fb;
  a.for_each_field([&](std::string_view, auto& f) {
    if constexpr (std::is_same_v<std::remove_reference_t<decltype(f)>, std::vector<Vec3>>)
      fa.push_back(&f);
  });
  b.for_each_field([&](std::string_view, auto& f) {
    if constexpr (std::is_same_v<std::remove_reference_t<decltype(f)>, std::vector<Vec3>>)
      fb.push_back(&f);
  });
  for (std::size_t k = 0; k < fa.size(); ++k)
    same = same && fa[k]->size() == fb[k]->size() &&
           std::memcmp(fa[k]->data(), fb[k]->data(), fa[k]->size() * sizeof(Vec3)) == 0;
  return same;
}

TEST(Gear6, RangeLoopsMatchPerParticleBitForBit) {
  const double dt = 1.3e-5, inv_dt = 1.0 / dt;
  Particles a = random_particles(37), b = a;
  for (std::size_t i = 0; i < a.size(); ++i)
    gear6::predict(a, i, dt, inv_dt);
  gear6::predict_range(b, 0, 20, dt, inv_dt);
  gear6::predict_range(b, 20, b.size(), dt, inv_dt);
  EXPECT_TRUE(same_bits(a, b));
  for (std::size_t i = 0; i < a.size(); ++i)
    gear6::correct(a, i, dt, inv_dt);
  gear6::correct_range(b, 0, 5, dt, inv_dt);
  gear6::correct_range(b, 5, b.size(), dt, inv_dt);
  EXPECT_TRUE(same_bits(a, b));
}

}  // namespace
}  // namespace demix
