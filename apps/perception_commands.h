#pragma once
// The perception commands (docs/design.md §8, paper §3-2): `hapnav snapshot` (a scenario camera's view,
// its regions and the marked objects), `hapnav click` (what a click on that view marks) and
// `hapnav label` (regions of any image a user brings). docs/perception.md walks through them.

#include <CLI/CLI.hpp>

namespace hapnav::apps {

/// Adds `snapshot`, `click` and `label`; their callbacks set `exit_code`.
void AddPerceptionCommands(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
