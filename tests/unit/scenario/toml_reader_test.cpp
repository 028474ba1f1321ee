// Reading scenarios: defaults, overrides, and errors that name key and line.
#include "demix/scenario/toml_reader.hpp"

#include <gtest/gtest.h>

#include "demix/core/error.hpp"

namespace demix {
namespace {

Scenario read(const std::string& text, const std::vector<std::string>& sets = {}) {
  return read_scenario_string(text, "test.toml", "/base", sets);
}

/// The message of the InputError that reading `text` throws.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    read(text, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TomlReader, DefaultsAreThePapersModel) {
  const Scenario sc = read("[simulation]\nduration = 1.0\n");
  EXPECT_EQ(sc.simulation.duration, 1.0);
  EXPECT_FALSE(sc.simulation.dt.has_value());
  EXPECT_EQ(sc.material.density, 700.0);
  const auto& paper = sc.contact.settings<contact::PaperLaw>();  // the default law
  EXPECT_EQ(paper.youngs_modulus, 1.0e7);
  EXPECT_EQ(paper.restitution.value(), 0.5);
  EXPECT_EQ(sc.particles.count, 1600);
  EXPECT_EQ(sc.domain.walls, (std::array<bool, 6>{true, true, true, false, true, true}));
  EXPECT_EQ(sc.output.dir, "/base/out/run");  // relative to the scenario's folder
}

TEST(TomlReader, ReadsBodiesAndMotion) {
  const Scenario sc = read(R"(
[[body]]
name = "bar"
rectangles = [ { origin = [0.05, 0, 0], u = [0, 0.05, 0], v = [0, 0, 0.2] } ]
motion = { type = "triangle", direction = [2.0, 0.0, 0.0], speed = 0.01, travel = 0.1 }
)");
  ASSERT_EQ(sc.bodies.size(), 1u);
  EXPECT_EQ(sc.bodies[0].name, "bar");
  EXPECT_EQ(sc.bodies[0].motion.type, Motion::Type::kTriangle);
  EXPECT_EQ(sc.bodies[0].motion.direction.x, 1.0);  // normalised
  EXPECT_EQ(sc.bodies[0].rectangles[0].u.y, 0.05);
}

TEST(TomlReader, OverridesReplaceAndCreateKeys) {
  const std::string text = R"(
[material]
friction = 0.5
[[body]]
rectangles = [ { origin = [0, 0, 0], u = [1, 0, 0], v = [0, 0, 1] } ]
motion = { type = "triangle", speed = 0.01, travel = 0.1 }
)";
  const Scenario sc = read(text, {"material.friction=0.2", "simulation.dt=1e-6",
                                  "output.dir=elsewhere", "body.0.motion.speed=0.02"});
  EXPECT_EQ(sc.material.friction, 0.2);
  EXPECT_EQ(sc.simulation.dt.value(), 1e-6);
  EXPECT_EQ(sc.output.dir, "/base/elsewhere");  // a bare word is a string
  EXPECT_EQ(sc.bodies[0].motion.speed, 0.02);
  EXPECT_NE(error_of(text, {"body.3.motion.speed=1"}).find("not an index"), std::string::npos);
  EXPECT_NE(error_of(text, {"nokey"}).find("section.key=value"), std::string::npos);
}

TEST(TomlReader, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(
      error_of("[material]\ndensty = 700\n"),
      "test.toml:2: material.densty: unknown key (known keys here: density, friction, gamma_n, "
      "gamma_t, poisson_ratio, restitution, youngs_modulus)");
  EXPECT_EQ(error_of("[material]\n\ndensity = \"heavy\"\n"),
            "test.toml:3: material.density: must be a number, got a string");
  EXPECT_EQ(error_of("[material]\ndensity = -1.0\n"),
            "test.toml:2: material.density: must be > 0, got -1");
  EXPECT_EQ(error_of("[material]\npoisson_ratio = 0.5\n"),
            "test.toml:2: material.poisson_ratio: must be in (-1, 0.5), got 0.5");
  EXPECT_EQ(error_of("[simulation]\nintegrator = \"rk4\"\n"),
            "test.toml:2: simulation.integrator: unknown value \"rk4\"; expected one of \"gear6\", "
            "\"verlet\"");
  EXPECT_NE(error_of("[simulation\nduration = 1").find("test.toml:1:"), std::string::npos);
  EXPECT_NE(error_of("[simulation\nduration = 1").find("TOML syntax error"), std::string::npos);
  EXPECT_EQ(error_of(""), "test.toml: the scenario is empty");
  EXPECT_NE(error_of("[material]\nrestitution = 0.5\ngamma_n = 10.0\n").find("not both"),
            std::string::npos);
  EXPECT_NE(error_of("[domain]\nwalls = [\"x-\", \"top\"]\n").find("faces are"), std::string::npos);
  EXPECT_NE(error_of("[[body]]\nname = \"b\"\nmotion = { type = \"triangle\", speed = 0.01 }\n"
                     "rectangles = [ { origin = [0,0,0], u = [1,0,0], v = [0,0,1] } ]\n")
                .find("body[0].motion.travel: missing"),
            std::string::npos);
  EXPECT_NE(error_of("[[body]]\nrectangles = [ { origin = [0,0,0], u = [1,0,0], v = [1,0,1] } ]\n")
                .find("perpendicular"),
            std::string::npos);
  // An override that makes a value wrong is reported as coming from --set.
  EXPECT_EQ(error_of("[material]\nfriction = 0.5\n", {"material.friction=-2"}),
            "--set material.friction=-2: material.friction: must be >= 0, got -2");
}

/// The excerpt (the offending line and a caret) of the InputError.
std::string excerpt_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    read(text, sets);
  } catch (const InputError& e) {
    return e.excerpt();
  }
  return "no error";
}

TEST(TomlReader, ErrorsShowTheLineAndACaret) {
  // A value: the caret under the value; an unknown key: under the key.
  EXPECT_EQ(excerpt_of("[material]\ndensity = -1.0\n"), "    density = -1.0\n              ^\n");
  EXPECT_EQ(excerpt_of("[output]\n  dirr = 1\n"), "      dirr = 1\n      ^\n");
  // A syntax error: where toml++ stopped.
  EXPECT_EQ(excerpt_of("[simulation\nduration = 1"), "    [simulation\n               ^\n");
  // A missing key: its table's line.
  EXPECT_EQ(excerpt_of("[contact]\nmodel = \"hooke\"\ngamma_n = 1.0\n"), "    [contact]\n    ^\n");
  // A value from --set has no line of the file.
  EXPECT_EQ(excerpt_of("[material]\nfriction = 0.5\n", {"material.friction=-2"}), "");
}

TEST(TomlReader, ValuesAreCheckedAgainstTheirBounds) {
  EXPECT_EQ(error_of("[simulation]\nmax_overlap = 0.0\n"),
            "test.toml:2: simulation.max_overlap: must be in (0, 2], got 0");
  EXPECT_EQ(error_of("[analysis]\nhistogram_bins = 0\n"),
            "test.toml:2: analysis.histogram_bins: must be in [1, 100000], got 0");
  EXPECT_EQ(error_of("[simulation]\nseed = -3\n"),
            "test.toml:2: simulation.seed: must be >= 0, got -3");
  EXPECT_EQ(error_of("[particles]\ncount = 100000001\n"),
            "test.toml:2: particles.count: is too large (limit 1e8)");
  EXPECT_EQ(error_of("[[body]]\nname = \"\"\n"), "test.toml:2: body[0].name: must not be empty");
}

TEST(TomlReader, RadiusIsATableOrANumber) {
  const Scenario equal = read("[particles]\nradius = 0.01\n");
  EXPECT_EQ(equal.particles.radius_min, 0.01);
  EXPECT_EQ(equal.particles.radius_max, 0.01);
  const Scenario range = read("[particles]\nradius = { min = 0.002, max = 0.004 }\n");
  EXPECT_EQ(range.particles.radius_min, 0.002);
  EXPECT_EQ(range.particles.radius_max, 0.004);
  EXPECT_EQ(error_of("[particles]\nradius = \"big\"\n"),
            "test.toml:2: particles.radius: must be a table, got a string");
}

}  // namespace
}  // namespace demix
