// Reading scenarios from TOML. Every error is an InputError whose message
// names the file, the line and the key ("paper.toml:12: material.density:
// must be > 0, got -1"): unknown keys, wrong types and out-of-range values
// alike. Checks that need derived quantities (dt against t_c) are made when
// the scenario is resolved (resolve.hpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "demix/scenario/scenario.hpp"

namespace demix {

/// Reads a scenario file. `overrides` are "section.key=value" strings (the
/// value in TOML syntax; a bare word is taken as a string) applied before
/// reading, e.g. "material.friction=0.2" or "body.0.motion.speed=0.02".
Scenario read_scenario_file(const std::string& path,
                            const std::vector<std::string>& overrides = {});

/// How a scenario was given: enough to read it again, exactly (a run keeps
/// it in its checkpoints, so that `demix resume` reads the same scenario
/// even if the file has changed since).
struct ScenarioSource {
  std::string name;                    ///< the file as given on the command line (messages)
  std::string base_dir;                ///< folder that relative paths resolve against
  std::string text;                    ///< the TOML text as read
  std::vector<std::string> overrides;  ///< --set section.key=value, in order

  /// Reads the scenario from this source, as read_scenario_file does.
  Scenario read() const;
};

/// Reads a scenario file's text (InputError if it is missing, a folder or
/// unreadable); read_scenario_file(path, o) is load_scenario_source(path, o).read().
ScenarioSource load_scenario_source(const std::string& path,
                                    const std::vector<std::string>& overrides = {});

/// Reads a scenario from text; `name` stands for the file in messages and
/// `base_dir` anchors relative paths.
Scenario read_scenario_string(std::string_view text, const std::string& name,
                              const std::string& base_dir,
                              const std::vector<std::string>& overrides = {});

}  // namespace demix
