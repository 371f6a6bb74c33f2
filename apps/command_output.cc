#include "apps/command_output.h"

#include <iostream>

#include "apps/plot_runner.h"
#include "apps/usage_error.h"

namespace hapnav::apps {

std::unique_ptr<sim::StagedOutput> OpenOutputDir(const std::string& dir) {
  try {
    return std::make_unique<sim::StagedOutput>(dir);
  } catch (const sim::OutputError& e) {
    throw UsageError(std::string("--out: ") + e.what());
  }
}

int PlotForces(const std::string& command, const std::string& csv, const std::string& png) {
  const int status = RunPythonScript(PlotForcesScript(), {csv, png});
  if (status != 0) {
    std::cerr << "hapnav " << command << ": plotting failed (status " << status << "); the tables are written. "
              << "Run scripts/setup.sh for python3-matplotlib, or pass --no-plot.\n";
    return 1;
  }
  std::cout << "wrote " << png << '\n';
  return 0;
}

}  // namespace hapnav::apps
