#pragma once
// What every writing command shares: opening its staged output directory and drawing its plots
// into it (docs/scenarios.md, "Outputs are replaced whole").

#include <memory>
#include <string>
#include <vector>

#include "apps/plot_runner.h"
#include "sim/common/staged_output.h"

namespace hapnav::apps {

/// Opens (creating if needed) the output directory named by --out for a command that may write
/// `files` there; an unusable directory is a UsageError naming --out (exit 2).
std::unique_ptr<sim::StagedOutput> OpenOutputDir(const std::string& dir, std::vector<std::string> files);

/// What became of a command's plots. A failed plot makes the command exit 1 after its tables are
/// written (docs/scenarios.md, "Exit statuses"); a missing script is as --no-plot, with a note.
enum class PlotOutcome { kNotAsked, kDrawn, kNoScript, kFailed };

/// Runs the plot script `script` with `args` (paths in `output`'s staging directory), which must
/// draw `pngs` there: kDrawn when it did. Otherwise discards them (Commit() then removes the
/// previous ones: no old plot stays beside new tables), prints one warning on stderr naming each
/// plot, the script and its status, and returns kFailed. When no script was found, prints one note
/// naming the places tried and returns kNoScript.
PlotOutcome DrawPlots(const std::string& command, sim::StagedOutput& output, const PlotScript& script,
                      const std::vector<std::string>& args, const std::vector<std::string>& pngs);

/// DrawPlots of forces.png from the table `csv` of `output` with scripts/plot_forces.py.
PlotOutcome PlotForces(const std::string& command, sim::StagedOutput& output, const std::string& csv);

/// Prints "wrote DIR/NAME" for each of `names`.
void PrintWritten(const sim::StagedOutput& output, const std::vector<std::string>& names);

}  // namespace hapnav::apps
