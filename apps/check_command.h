#pragma once
// `hapnav check SCENARIO`: validates a scenario file and everything it refers to.

#include <CLI/CLI.hpp>

namespace hapnav::apps {

void AddCheckCommand(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
