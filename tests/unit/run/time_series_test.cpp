// The time series' columns for moving bodies: a translating body's
// displacement along its direction (m), a rotating body's angle (rad; its
// displacement would always be 0), and, with a rotating body, the radial
// segregation measure about its axis.
#include "demix/run/time_series.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "../engine/engine_fixture.hpp"

namespace demix {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line.substr(0, line.find('\n')));
  for (std::string cell; std::getline(ss, cell, ',');)
    out.push_back(cell);
  return out;
}

Body plate(const std::string& name, Motion m) {
  Body b;
  b.name = name;
  b.rectangles = {{{0.0, 0.3, 0.0}, {0.05, 0.0, 0.0}, {0.0, 0.0, 0.05}}};
  b.motion = m;
  return b;
}

WallSet bodies() {
  Motion slide;
  slide.type = Motion::Type::kSine;
  slide.direction = {1, 0, 0};
  slide.amplitude = 0.01;
  slide.frequency = 2.0;
  Motion turn;
  turn.type = Motion::Type::kRotate;
  turn.axis = {0, 0, 1};
  turn.center = {0.1, 0.1, 0.0};
  turn.angular_velocity = 1.5;
  turn.spin_up = 0.01;
  return WallSet({}, {plate("bar", slide), plate("still", Motion{}), plate("drum", turn)});
}

TEST(TimeSeries, ARotatingBodyReportsItsAngleATranslatingOneItsDisplacement) {
  Particles p;
  p.add(1, 0.01, 700.0, {0.1, 0.05, 0.1});
  Simulation sim(std::move(p), bodies(), test::busy_config());
  sim.freeze_bodies(false);
  Sampler sampler(sim.walls(), nullptr);
  const std::vector<std::string> head = split(sampler.header(sim.walls()));
  ASSERT_EQ(head.size(), 7u);
  EXPECT_EQ(head[5], "bar_displacement");
  EXPECT_EQ(head[6], "drum_angle");  // the static body has no column
  for (int k = 0; k < 1000; ++k)
    sim.step();
  const double t = sim.time();
  const std::vector<std::string> row = split(sampler.row(sim, 0.0));
  const Motion& turn = sim.walls().bodies()[2].motion;
  const Motion& slide = sim.walls().bodies()[0].motion;
  EXPECT_EQ(std::stod(row[6]), turn.angle(t));
  EXPECT_NEAR(std::stod(row[6]), 1.5 * (t - 0.005), 1e-12);  // past the spin-up
  EXPECT_EQ(std::stod(row[5]), slide.displacement(t));
  EXPECT_NE(std::stod(row[5]), 0.0);
  const std::vector<std::string> phase = split(sampler.phase_header(sim.walls()));
  EXPECT_EQ(phase[6], "drum_angle");  // after `period`
}

TEST(TimeSeries, ARotatingBodyAddsTheRadialMeasureAboutItsAxis) {
  Particles p;
  p.add(1, 0.003, 700.0, {0.12, 0.1, 0.02});  // small, 2 cm from the axis
  p.add(2, 0.006, 700.0, {0.1, 0.04, 0.02});  // large, 6 cm
  p.add(3, 0.006, 700.0, {0.18, 0.1, 0.03});  // large, 8 cm
  Simulation sim(p, bodies(), test::busy_config());
  PaperAnalysisParams params;
  params.box = {0.2, 0.2, 0.05};
  params.r_min = 0.003;
  params.r_max = 0.006;
  params.axis = Axis{{0.1, 0.1, 0.0}, {0, 0, 1}};
  PaperAnalysis analysis(params, p.id, p.radius);
  Sampler sampler(sim.walls(), &analysis);
  const std::vector<std::string> head = split(sampler.header(sim.walls()));
  ASSERT_GE(head.size(), 3u);
  EXPECT_EQ(std::vector<std::string>(head.end() - 3, head.end()),
            (std::vector<std::string>{"r_axis_small", "r_axis_large", "r_axis_all"}));
  const std::vector<std::string> row = split(sampler.row(sim, 0.0));
  ASSERT_EQ(row.size(), head.size());
  EXPECT_NEAR(std::stod(row[row.size() - 3]), 0.02, 1e-15);
  EXPECT_NEAR(std::stod(row[row.size() - 2]), 0.07, 1e-15);
  EXPECT_NEAR(std::stod(row[row.size() - 1]), 0.16 / 3.0, 1e-15);
  // Without an axis, no radial columns.
  params.axis.reset();
  PaperAnalysis plain(params, p.id, p.radius);
  Sampler without(sim.walls(), &plain);
  EXPECT_EQ(split(without.header(sim.walls())).size(), head.size() - 3);
  EXPECT_EQ(without.header(sim.walls()).find("r_axis"), std::string::npos);
}

TEST(TimeSeries, TheRadialAxisIsTheFirstRotatingBodys) {
  Scenario sc;
  EXPECT_FALSE(analysis_params(sc, Derived{}).axis.has_value());
  const WallSet w = bodies();
  sc.bodies = {w.bodies()[0], w.bodies()[1]};  // a sine and a static body: no axis
  EXPECT_FALSE(analysis_params(sc, Derived{}).axis.has_value());
  Body second = w.bodies()[2];
  second.motion.center = {0.3, 0.3, 0.0};
  second.motion.axis = {0, 1, 0};
  sc.bodies = {w.bodies()[0], w.bodies()[2], second};
  const auto axis = analysis_params(sc, Derived{}).axis;
  ASSERT_TRUE(axis.has_value());
  EXPECT_EQ(axis->point, (Vec3{0.1, 0.1, 0.0}));
  EXPECT_EQ(axis->direction, (Vec3{0, 0, 1}));
}

}  // namespace
}  // namespace demix
