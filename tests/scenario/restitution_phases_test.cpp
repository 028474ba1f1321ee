// The requested restitution at every contact phase (issue 9, section 2): a
// head-on pair of 10 mm spheres closing at 1 m/s and one sphere onto a wall,
// for paper, hooke and hertz_mindlin, Gear-6 and velocity Verlet, e = 0.5
// and e = 1, at dt = "auto" and at dt = t_c/20 (t_c/20 ... t_c/20.75, so that
// the release too falls anywhere in a step), the first touch at 8 positions
// within a step. Every collision rebounds within 0.005 of the continuous
// law's e, an elastic one within 1e-4 of 1. Before the edge corrections and
// the calibration of the damping for the integrator the worst were 0.036
// (hooke, Verlet) and 2.4e-3 (elastic); docs/validation.md has the table.
#include <gtest/gtest.h>

#include "../validation/collision_phases.hpp"

namespace demix {
namespace {

void expect_target(const std::string& law) {
  for (bool tc20 : {false, true})
    for (const validation::PhaseCase& c : validation::phase_cases(tc20)) {
      if (c.law != law) continue;
      const validation::PhaseRun r = validation::restitution_phases(c, 8);
      const double bound = c.restitution == 1.0 ? 1e-4 : 0.005;
      ASSERT_EQ(r.e.size(), tc20 ? 32u : 8u);
      for (std::size_t k = 0; k < r.e.size(); ++k)
        EXPECT_NEAR(r.e[k], r.expected, bound)
            << c.law << " " << c.integrator << (c.wall ? " wall" : " pair")
            << " e = " << c.restitution << (tc20 ? " dt = t_c/20" : " dt = auto") << ", collision "
            << k;
    }
}

TEST(RestitutionPhases, PaperLawAtEveryPhase) {
  expect_target("paper");
}

TEST(RestitutionPhases, HookeAtEveryPhase) {
  expect_target("hooke");
}

TEST(RestitutionPhases, HertzMindlinAtEveryPhase) {
  expect_target("hertz_mindlin");
}

}  // namespace
}  // namespace demix
