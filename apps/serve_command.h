#pragma once
// `hapnav serve SCENARIO`: the scenario's slave and force models on a 1 kHz real-time thread with a
// real master device on the network (sim/live/live_session.h, sim/device/network_master_device.h;
// docs/device.md "hapnav serve"), optionally recorded in the run format.

#include <CLI/CLI.hpp>

namespace hapnav::apps {

/// Adds `serve`. With --record DIR it writes DIR/ticks.csv, DIR/summary.json, DIR/metrics.csv,
/// DIR/device.csv and (unless --no-plot) DIR/forces.png, whole or not at all. Its callback sets `exit_code`.
void AddServeCommand(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
