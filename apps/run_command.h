#pragma once
// `hapnav run SCENARIO` and `hapnav compare SCENARIO`: a scenario in the Bullet world
// (sim/scenario/scenario_runner.h), written out by sim/scenario/run_report.h.

#include <CLI/CLI.hpp>

namespace hapnav::apps {

/// Adds `run`: writes OUT/ticks.csv, OUT/summary.json and (output.plots, no --no-plot)
/// OUT/forces.png; OUT defaults to the scenario's output.dir. Its callback sets `exit_code`.
void AddRunCommand(CLI::App& app, int* exit_code);

/// Adds `compare`: the same run with all eight force models whatever the scenario lists, writing
/// OUT/metrics.csv (one row per model), OUT/summary.json, OUT/ticks.csv and the Fig. 6 figure
/// OUT/forces.png; OUT defaults to the scenario's output.dir + "/compare".
void AddCompareCommand(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
