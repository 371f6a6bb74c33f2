#include "apps/command_output.h"

#include <filesystem>
#include <iostream>
#include <system_error>

#include "apps/plot_runner.h"
#include "apps/usage_error.h"

namespace hapnav::apps {

std::unique_ptr<sim::StagedOutput> OpenOutputDir(const std::string& dir, std::vector<std::string> files) {
  try {
    return std::make_unique<sim::StagedOutput>(dir, std::move(files));
  } catch (const sim::OutputError& e) {
    throw UsageError(std::string("--out: ") + e.what());
  }
}

PlotOutcome DrawPlots(const std::string& command, sim::StagedOutput& output, const PlotScript& found,
                      const std::vector<std::string>& args, const std::vector<std::string>& pngs) {
  std::string names;
  for (const std::string& png : pngs) names += (names.empty() ? "" : ", ") + png;
  if (found.path.empty()) {
    // An installed hapnav without its scripts (or a moved build): --no-plot, said once.
    std::string places;
    for (const std::string& place : found.looked_in) places += (places.empty() ? "" : ", ") + place;
    std::cerr << "hapnav " << command << ": note: " << names << " not drawn: no plot script at " << places
              << "; the tables are written (as with --no-plot).\n";
    return PlotOutcome::kNoScript;
  }
  const std::string& script = found.path;
  for (const std::string& png : pngs) output.Reserve(png);
  const int status = RunPythonScript(script, args);
  bool drawn = status == 0;
  for (const std::string& png : pngs) {
    std::error_code ec;
    drawn = drawn && std::filesystem::file_size(output.staging_dir() / png, ec) > 0 && !ec;
  }
  if (drawn) return PlotOutcome::kDrawn;
  for (const std::string& png : pngs) output.Discard(png);
  const std::string run = PythonPath() + " " + script;
  const std::string why = status == 0     ? run + " exited with status 0 but drew nothing"
                          : status == 127 ? PythonPath() + " could not be started"
                          : status > 128  ? run + " was ended by signal " + std::to_string(status - 128)
                                          : run + " exited with status " + std::to_string(status);
  std::cerr << "hapnav " << command << ": warning: plot " << names << " failed (" << why
            << "); the tables are written, without " << names
            << ". Run scripts/setup.sh for python3-matplotlib, or pass --no-plot.\n";
  return PlotOutcome::kFailed;
}

PlotOutcome PlotForces(const std::string& command, sim::StagedOutput& output, const std::string& csv) {
  const std::string png = "forces.png";
  return DrawPlots(command, output, PlotForcesScript(),
                   {output.Close(csv).string(), (output.staging_dir() / png).string()}, {png});
}

void PrintWritten(const sim::StagedOutput& output, const std::vector<std::string>& names) {
  for (const std::string& name : names) std::cout << "wrote " << output.FinalPath(name).string() << '\n';
}

}  // namespace hapnav::apps
