#pragma once
// What every writing command shares: opening its output directory and drawing forces.png.

#include <memory>
#include <string>

#include "sim/staged_output.h"

namespace hapnav::apps {

/// Opens (creating if needed) the output directory named by --out; an unusable directory is a
/// UsageError naming --out (exit 2).
std::unique_ptr<sim::StagedOutput> OpenOutputDir(const std::string& dir);

/// Draws `png` from the forces table `csv` with scripts/plot_forces.py and says where it went.
/// Returns 0, or 1 after a message telling `command`'s user how to get plots (the tables are
/// already written).
int PlotForces(const std::string& command, const std::string& csv, const std::string& png);

}  // namespace hapnav::apps
