#pragma once
// Deep validation of a scenario: everything it refers to is loaded and cross-checked (the robot
// and its tool link, every anatomy mesh, the label volume and its table, the untouchable names).

#include <string>
#include <vector>

#include "sim/scenario.h"

namespace hapnav::sim {

struct ScenarioReport {
  std::vector<std::string> lines;  ///< what was loaded, one line each, for the user
};

/// Loads what `scenario` refers to. Throws ConfigError naming the scenario file and the key whose
/// file or name is bad (with the loader's own reason: file, element, line).
ScenarioReport CheckScenario(const Scenario& scenario);

}  // namespace hapnav::sim
