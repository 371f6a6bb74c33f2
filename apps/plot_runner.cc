#include "apps/plot_runner.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>

extern char** environ;

namespace hapnav::apps {

int RunPythonScript(const std::string& script, const std::vector<std::string>& args) {
  const char* override_python = std::getenv("HAPNAV_PYTHON");
  const std::string python = override_python && *override_python ? override_python : HAPNAV_PYTHON;
  std::vector<std::string> argv_s{python, script};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string PlotForcesScript() {
  const char* override_script = std::getenv("HAPNAV_PLOT_SCRIPT");
  return override_script && *override_script ? override_script : HAPNAV_PLOT_SCRIPT;
}

std::string StudyPlotScript() {
  const char* override_script = std::getenv("HAPNAV_STUDY_PLOT_SCRIPT");
  return override_script && *override_script ? override_script : HAPNAV_STUDY_PLOT_SCRIPT;
}

}  // namespace hapnav::apps
