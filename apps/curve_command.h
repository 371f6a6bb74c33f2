#pragma once
// `hapnav curve`: the force comparison of the paper's Fig. 6 on one region.

#include <CLI/CLI.hpp>

namespace hapnav::apps {

/// Adds the `curve` subcommand to `app`; its callback runs the comparison and sets `exit_code`.
void AddCurveCommand(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
