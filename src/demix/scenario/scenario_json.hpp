// The resolved scenario and its derived values as JSON (summary.json and
// `demix validate`).
#pragma once

#include "demix/io/json.hpp"
#include "demix/scenario/scenario.hpp"

namespace demix {

/// The resolved scenario, written from its description (scenario.hpp): the
/// keys the run uses, with their values (defaults included), under the names
/// a scenario file gives them, so that the echo read back as a scenario is
/// the run's exact input. Keys the set-up does not use are left out: another
/// law's, a motion type's other keys, [analysis] when disabled, [preparation]
/// without settling, optional keys not given. sc.file is not part of it.
Json scenario_json(const Scenario& sc);

/// What the scenario resolves to (Derived): the time step, the law's
/// parameters (`law`, with their units in `law_units`), ...
Json derived_json(const Derived& d);

}  // namespace demix
