// hapnav: a simulator of haptic navigation for master–slave robotic surgery.

#include <CLI/CLI.hpp>

#include <exception>
#include <stdexcept>

#include <fmt/format.h>
#include <iostream>

#include "apps/check_command.h"
#include "apps/curve_command.h"
#include "apps/live_command.h"
#include "apps/make_anatomy_command.h"
#include "apps/perception_commands.h"
#include "apps/run_command.h"
#include "apps/serve_command.h"
#include "apps/study_command.h"
#include "apps/usage_error.h"
#include "sim/common/input_error.h"
#include "sim/common/memory_budget.h"

int main(int argc, char** argv) {
  CLI::App app{"hapnav — haptic navigation for master-slave robotic surgery (Nakao, Kuroda, Oyama)"};
  app.set_version_flag("--version", HAPNAV_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  // Before the subcommand or after it (fallthrough), for every command alike (sim/common/memory_budget.h).
  app.fallthrough();
  app.add_option_function<double>(
         "--memory-budget",
         [](double gib) {
           try {
             hapnav::sim::SetMemoryBudgetGiB(gib);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError("--memory-budget", e.what());
           }
         },
         "GiB hapnav may allocate for what its inputs ask (volumes, fields, satellites, curve samples, images); "
         "an input whose estimate is larger is refused (exit 2) before it is allocated. Default " +
             fmt::format("{:g}", hapnav::sim::kDefaultMemoryBudgetGiB))
      ->trigger_on_parse();
  hapnav::apps::AddCurveCommand(app, &exit_code);
  hapnav::apps::AddMakeAnatomyCommand(app, &exit_code);
  hapnav::apps::AddCheckCommand(app, &exit_code);
  hapnav::apps::AddRunCommand(app, &exit_code);
  hapnav::apps::AddCompareCommand(app, &exit_code);
  hapnav::apps::AddStudyCommand(app, &exit_code);
  hapnav::apps::AddServeCommand(app, &exit_code);
  hapnav::apps::AddLiveCommand(app, &exit_code);
  hapnav::apps::AddPerceptionCommands(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hapnav: " << e.what() << "\nRun with --help for usage.\n";
    return hapnav::apps::kExitUsage;
  } catch (const hapnav::apps::UsageError& e) {
    std::cerr << "hapnav: " << e.what() << '\n';
    return hapnav::apps::kExitUsage;
  } catch (const hapnav::sim::InputError& e) {
    // Bad input traced to a file the user gave (docs/design.md §10): one line naming it, status 2.
    std::cerr << "hapnav: " << e.what() << '\n';
    return hapnav::apps::kExitUsage;
  } catch (const std::exception& e) {
    // hapnav's own fault.
    std::cerr << "hapnav: error: " << e.what() << '\n';
    return 1;
  }
  return exit_code;
}
