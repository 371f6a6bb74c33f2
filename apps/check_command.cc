#include "apps/check_command.h"

#include <iostream>
#include <memory>

#include "apps/usage_error.h"
#include "sim/scenario.h"
#include "sim/scenario_check.h"

namespace hapnav::apps {

void AddCheckCommand(CLI::App& app, int* exit_code) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Validate a scenario file: every key, type, unit and range, and every file it refers to (robot URDF, "
               "anatomy meshes, label volume, label table) is loaded, and the arm's inverse kinematics is solved for every "
               "waypoint. Prints what it found; exits 2 on the first problem (an unreachable first waypoint too), "
               "naming the file, line and key; warns on stderr of a later waypoint the arm cannot reach. Keys: "
               "docs/scenarios.md.");
  cmd->add_option("SCENARIO", *file, "scenario YAML file")->required();
  cmd->callback([file, exit_code] {
    try {
      const sim::Scenario scenario = sim::LoadScenario(*file);
      const sim::ScenarioReport report = sim::CheckScenario(scenario);
      for (const std::string& line : report.lines) std::cout << line << '\n';
      for (const std::string& warning : report.warnings) std::cerr << "hapnav check: " << warning << '\n';
      std::cout << *file << ": ok\n";
      *exit_code = 0;
    } catch (const sim::ConfigError& e) {
      throw UsageError(e.what());
    }
  });
}

}  // namespace hapnav::apps
