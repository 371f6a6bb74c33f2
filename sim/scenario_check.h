#pragma once
// Deep validation of a scenario: everything it refers to is loaded and cross-checked (the robot
// and its tool link, every anatomy mesh, the label volume and its table, the untouchable names).

#include <string>
#include <vector>

#include "sim/scenario.h"

namespace hapnav::sim {

struct ScenarioReport {
  std::vector<std::string> lines;     ///< what was loaded, one line each, for the user
  /// "warning: FILE:LINE:COL: KEY: reason", one line each: what `run` would warn of (a later
  /// waypoint the arm cannot reach, which `run` would not follow).
  std::vector<std::string> warnings;
};

/// Loads what `scenario` refers to. Throws ConfigError naming the scenario file and the key whose
/// file or name is bad (with the loader's own reason: file, element, line), and at the first
/// waypoint when the arm cannot reach it, with the message `run` gives (sim/arm_reach.h). Every
/// later waypoint is solved for too, from the previous one's posture and then from the home
/// postures; one the arm cannot reach is a warning.
ScenarioReport CheckScenario(const Scenario& scenario);

}  // namespace hapnav::sim
