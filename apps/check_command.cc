#include "apps/check_command.h"

#include <iostream>
#include <memory>

#include "apps/progress_bar.h"
#include "apps/usage_error.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_check.h"

namespace hapnav::apps {

void AddCheckCommand(CLI::App& app, int* exit_code) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate a scenario file: every key, type, unit and range, and every file it refers to (robot URDF, "
      "anatomy meshes, label volume, label table) is loaded, and the arm's inverse kinematics is solved for every "
      "waypoint. Prints what it found; exits 2 on the first problem (an unreachable first waypoint too), "
      "naming the file, line and key; warns on stderr of a later waypoint the arm cannot reach. Also prints "
      "what placing a trajectory needs: the robot's degrees of freedom, links and tool home pose, and the "
      "world bounds (mm) of every mesh, the volume and each label. Keys: docs/scenarios.md.");
  cmd->add_option("SCENARIO", *file, "scenario YAML file")->required();
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json,
                "print the same report as one JSON object (fixed key order; keys: docs/scenarios.md, \"check\")");
  cmd->callback([file, json, exit_code] {
    try {
      const sim::Scenario scenario = sim::LoadScenario(*file);
      sim::ScenarioReport report;
      {
        SetupProgressLine setup("hapnav check " + scenario.file.stem().string());
        report = sim::CheckScenario(scenario);
      }
      for (const std::string& warning : report.warnings) std::cerr << "hapnav check: " << warning << '\n';
      if (*json) {
        std::cout << sim::ScenarioReportJson(scenario, report);
      } else {
        for (const std::string& line : report.lines) std::cout << line << '\n';
        std::cout << *file << ": ok\n";
      }
      *exit_code = 0;
    } catch (const sim::ConfigError& e) {
      throw UsageError(e.what());
    }
  });
}

}  // namespace hapnav::apps
