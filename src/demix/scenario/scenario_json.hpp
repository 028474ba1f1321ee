// The resolved scenario and its derived values as JSON (summary.json and
// `demix validate`): every number the run used, defaults included.
#pragma once

#include "demix/io/json.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

Json scenario_json(const Scenario& sc);
Json derived_json(const Derived& d);

}  // namespace demix
