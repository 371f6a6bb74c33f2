#pragma once
// `hapnav live SCENARIO`: the live workstation (docs/live.md) — a window with the microscope view
// to click, the tool and its force over it, a live force plot and panels — on the scenario's
// slave and force models at 1 kHz (sim/live/live_session.h), moved by the mouse master
// (apps/live/mouse_master.h) or a network device (docs/device.md). Scriptable and headless:
// --script EVENTS.yaml, --screenshot FILE.png, --exit-after S.

#include <CLI/CLI.hpp>

namespace hapnav::apps {

/// Adds `live`. Its callback sets `exit_code`.
void AddLiveCommand(CLI::App& app, int* exit_code);

}  // namespace hapnav::apps
