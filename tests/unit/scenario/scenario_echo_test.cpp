// The resolved scenario's echo (summary.json, demix validate) is the run's
// exact input: written as TOML and read back, it gives the same echo and the
// same derived values, for every contact law; and it holds only what the run
// uses.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <stdexcept>
#include <string>

#include "demix/core/error.hpp"
#include "demix/scenario/scenario_json.hpp"
#include "demix/scenario/setup.hpp"
#include "demix/scenario/toml_reader.hpp"

namespace demix {
namespace {

/// JSON as Json::dump writes it, turned into TOML: the top object's members
/// become `key = value` lines, other objects inline tables; strings (the same
/// escapes), numbers, booleans and arrays are written alike. No null: the
/// echo leaves absent keys out.
class JsonToToml {
 public:
  explicit JsonToToml(const std::string& json) : s_(json) {}

  std::string document() {
    std::string out;
    expect('{');
    while (peek() != '}') {
      out += key() + " = ";  // (two statements: the key is read first)
      out += value() + "\n";
      if (peek() == ',') ++i_;
    }
    return out;
  }

 private:
  char peek() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])))
      ++i_;
    if (i_ == s_.size()) throw std::runtime_error("JSON ends early");
    return s_[i_];
  }
  void expect(char c) {
    if (peek() != c) throw std::runtime_error(std::string("expected ") + c);
    ++i_;
  }
  std::string string_token() {
    expect('"');
    std::string out = "\"";
    while (s_[i_] != '"') {
      if (s_[i_] == '\\') out += s_[i_++];
      out += s_[i_++];
    }
    ++i_;
    return out + "\"";
  }
  std::string key() {
    const std::string k = string_token();
    expect(':');
    return k;  // a quoted key is TOML too
  }
  std::string value() {
    const char c = peek();
    if (c == '"') return string_token();
    if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++i_;
      std::string out(1, c);
      while (peek() != close) {
        if (out.size() > 1) out += ", ";
        if (c == '{') out += key() + " = ";
        out += value();
        if (peek() == ',') ++i_;
      }
      ++i_;
      return out + close;
    }
    const std::size_t start = i_;
    while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '}' && s_[i_] != ']' &&
           !std::isspace(static_cast<unsigned char>(s_[i_])))
      ++i_;
    const std::string token = s_.substr(start, i_ - start);
    if (token == "null") throw std::runtime_error("the echo holds a null");
    return token;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

Scenario read(const std::string& text) {
  return read_scenario_string(text, "echo.toml", "/base");
}

Particles two_sizes(double density) {
  Particles p;
  p.add(1, 0.005, density, {0.05, 0.1, 0.1});
  p.add(2, 0.015, density, {0.15, 0.1, 0.1});
  return p;
}

/// The echo of `text`, after checking that it reads back as the same
/// scenario: the same echo, the same derived values.
std::string round_trip(const std::string& text) {
  const Scenario first = read(text);
  const std::string echo = scenario_json(first).dump();
  const std::string toml = JsonToToml(echo).document();
  Scenario again;
  try {
    again = read(toml);
  } catch (const InputError& e) {
    ADD_FAILURE() << "the echo does not read back: " << e.what() << "\n" << toml;
    return echo;
  }
  EXPECT_EQ(scenario_json(again).dump(), echo) << toml;
  const Particles p = two_sizes(first.material.density);
  EXPECT_EQ(derived_json(derive(again, p)).dump(), derived_json(derive(first, p)).dump());
  return echo;
}

bool has(const std::string& echo, const std::string& key) {
  return echo.find("\"" + key + "\"") != std::string::npos;
}

TEST(ScenarioEcho, PaperLawReadsBack) {
  const std::string echo = round_trip("[simulation]\nduration = 1.0\n");
  EXPECT_TRUE(has(echo, "youngs_modulus") && has(echo, "restitution"));
  EXPECT_FALSE(has(echo, "gamma_n") || has(echo, "gamma_t"));  // not given: gamma_n from e
  EXPECT_FALSE(has(echo, "k_n") || has(echo, "impact_velocity"));
  EXPECT_FALSE(has(echo, "force_dt"));  // dt = "auto"
  const std::string damped = round_trip("[material]\ngamma_n = 900.0\ngamma_t = 100.0\n");
  EXPECT_TRUE(has(damped, "gamma_n") && has(damped, "gamma_t"));
  EXPECT_FALSE(has(damped, "restitution"));
}

TEST(ScenarioEcho, HertzMindlinReadsBack) {
  const std::string echo = round_trip(
      "[contact]\nmodel = \"hertz_mindlin\"\nimpact_velocity = 2.0\n"
      "[material]\nrestitution = 0.7\nyoungs_modulus = 1e9\n");
  EXPECT_TRUE(has(echo, "impact_velocity") && has(echo, "tangential_damping"));
  EXPECT_FALSE(has(echo, "gamma_n") || has(echo, "k_n"));
  EXPECT_FALSE(has(round_trip("[contact]\nmodel = \"hertz_mindlin\"\n"), "impact_velocity"));
}

TEST(ScenarioEcho, HookeEchoesNoElasticKeys) {
  const std::string echo =
      round_trip("[contact]\nmodel = \"hooke\"\nk_n = 5000.0\ngamma_n = 795.776\n");
  // Issue 9: the defaults of keys this law refuses are not echoed.
  for (const char* key : {"youngs_modulus", "poisson_ratio", "restitution", "tangential_damping"})
    EXPECT_FALSE(has(echo, key)) << key;
  EXPECT_TRUE(has(echo, "k_t") && has(echo, "gamma_t"));  // resolved: 2/7 k_n, gamma_n / 2
  EXPECT_TRUE(has(echo, "density") && has(echo, "friction"));
}

TEST(ScenarioEcho, EveryLawOfTheRegistryReadsBack) {
  // hooke needs its two required keys; the others read back from defaults.
  contact::for_each_law([&]<class Law, std::size_t>() {
    std::string text = std::string("[contact]\nmodel = \"") + Law::kName + "\"\n";
    if (std::string_view(Law::kName) == "hooke") text += "k_n = 5000.0\ngamma_n = 795.776\n";
    SCOPED_TRACE(Law::kName);
    round_trip(text);
  });
}

TEST(ScenarioEcho, PlacementRegionsReadBack) {
  const std::string head = "[domain]\nsize = [0.2, 0.2, 0.2]\n[particles]\ncount = 5\n";
  const std::string box =
      round_trip(head + "region = { box = [[0.02, 0.1, 0.03], [0.12, 0.19, 0.17]] }\n");
  EXPECT_TRUE(has(box, "box")) << box;
  EXPECT_FALSE(has(box, "cylinder")) << box;
  const std::string cyl =
      round_trip(head +
                 "region = { cylinder = { center = [0.1, 0.1, 0.1], axis = [0.0, 2.0, 0.0], "
                 "radius = 0.04, length = 0.1 } }\n");
  EXPECT_TRUE(has(cyl, "cylinder")) << cyl;
  EXPECT_FALSE(has(cyl, "box")) << cyl;
  EXPECT_FALSE(has(round_trip(head), "region"));
}

TEST(ScenarioEcho, ThePapersScenarioReadsBack) {
  std::ifstream in(std::string(DEMIX_SOURCE_DIR) + "/scenarios/paper.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  const std::string echo = round_trip(text);
  EXPECT_TRUE(has(echo, "body") && has(echo, "travel") && has(echo, "min_time"));
  EXPECT_FALSE(has(echo, "amplitude") || has(echo, "phase"));  // a triangle motion's
}

TEST(ScenarioEcho, OnlyWhatTheSetUpUses) {
  const std::string echo = round_trip(R"(
[simulation]
dt = 1e-5
force_dt = true
[particles]
count = 20
radius = 0.01
[[body]]
name = "plate"
rectangles = [ { origin = [0, 0, 0], u = [0.1, 0, 0], v = [0, 0, 0.1] } ]
motion = { type = "sine", direction = [0, 2, 0], amplitude = 0.01, frequency = 2.0, speed = 5.0 }
[[body]]
rectangles = [ { origin = [0, 0.3, 0], u = [0.1, 0, 0], v = [0, 0, 0.1] } ]
[preparation]
settle = false
min_time = 2.0
[analysis]
enabled = false
averaging_radius = 0.05
)");
  EXPECT_TRUE(has(echo, "force_dt") && has(echo, "amplitude") && has(echo, "phase"));
  EXPECT_FALSE(has(echo, "speed") || has(echo, "travel"));  // not a triangle
  EXPECT_FALSE(has(echo, "min_time") || has(echo, "averaging_radius"));
  EXPECT_TRUE(has(echo, "settle") && has(echo, "enabled"));
  EXPECT_NE(echo.find("\"body1\""), std::string::npos);  // the default name, resolved
  const std::string from_file = round_trip("[particles]\nfile = \"bed.csv\"\n");
  EXPECT_NE(from_file.find("\"/base/bed.csv\""), std::string::npos);
  EXPECT_FALSE(has(from_file, "count") || has(from_file, "radius"));
}

}  // namespace
}  // namespace demix
