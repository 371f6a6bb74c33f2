#pragma once
// Runs one of the repo's plotting scripts (Debian's python3 with matplotlib) without a shell.

#include <string>
#include <vector>

namespace hapnav::apps {

/// The python3 RunPythonScript runs: HAPNAV_PYTHON when set, else the one found at configure time.
std::string PythonPath();

/// Runs `python3 SCRIPT ARGS...`; python3 is the one found at configure time unless the
/// environment variable HAPNAV_PYTHON names another. Returns the exit status (127 when it could
/// not be started, 128 + N when signal N ended it). While it runs, the child is the one that
/// sim/staging_signals.h kills on SIGINT or SIGTERM. The script's stdout is discarded (it names
/// staging paths), its stderr is hapnav's.
int RunPythonScript(const std::string& script, const std::vector<std::string>& args);

/// Path of scripts/plot_forces.py in the source tree (HAPNAV_PLOT_SCRIPT overrides it).
std::string PlotForcesScript();

/// Path of scripts/plot_study.py in the source tree (HAPNAV_STUDY_PLOT_SCRIPT overrides it).
std::string StudyPlotScript();

}  // namespace hapnav::apps
