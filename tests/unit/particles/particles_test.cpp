#include "demix/particles/particles.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace demix {
namespace {

TEST(Particles, MassAndInertiaFromDensity) {
  Particles p;
  p.add(7, 0.01, 700.0, {1, 2, 3});
  const double m = 4.0 / 3.0 * std::numbers::pi * 1e-6 * 700.0;
  EXPECT_DOUBLE_EQ(p.mass[0], m);
  EXPECT_DOUBLE_EQ(1.0 / p.inv_inertia[0], 0.4 * m * 1e-4);
  EXPECT_EQ(p.id[0], 7);
}

TEST(Particles, PermuteMovesEveryField) {
  Particles p;
  for (int k = 0; k < 4; ++k)
    p.add(k + 1, 0.01 * (k + 1), 700.0, {double(k), 0, 0});
  p.set_gear_storage(true);
  p.x_deriv[3][2] = {5, 5, 5};
  p.permute({2, 0, 3, 1});
  EXPECT_EQ(p.id[0], 3);
  EXPECT_DOUBLE_EQ(p.radius[0], 0.03);
  EXPECT_DOUBLE_EQ(p.x[0].x, 2.0);
  EXPECT_EQ(p.x_deriv[3][0], (Vec3{5, 5, 5}));
  const auto order = p.order_by_id();
  EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 3, 0, 2}));
}

}  // namespace
}  // namespace demix
