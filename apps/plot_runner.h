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
/// sim/common/staging_signals.h kills on SIGINT or SIGTERM. The script's stdout is discarded (it names
/// staging paths), its stderr is hapnav's.
int RunPythonScript(const std::string& script, const std::vector<std::string>& args);

/// Where a plot script is looked for, in order: the environment variable that overrides it; the
/// installed copy beside this executable (PREFIX/bin/hapnav → PREFIX/share/hapnav/scripts/NAME,
/// put there by `cmake --install`); for the executable in the build tree, the source tree.
struct PlotScript {
  std::string path;                    ///< the first that exists; empty when none does
  std::vector<std::string> looked_in;  ///< every place tried, for the message when none exists
};

/// scripts/plot_forces.py (HAPNAV_PLOT_SCRIPT overrides it).
PlotScript PlotForcesScript();

/// scripts/plot_study.py (HAPNAV_STUDY_PLOT_SCRIPT overrides it).
PlotScript StudyPlotScript();

}  // namespace hapnav::apps
