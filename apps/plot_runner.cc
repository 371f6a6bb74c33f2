#include "apps/plot_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>

#include "sim/common/staging_signals.h"

extern char** environ;

namespace hapnav::apps {
namespace {

// Blocks SIGINT, SIGTERM and SIGHUP in this thread while alive, so that the child is registered
// with sim::staging_signals before a signal can look for it.
class BlockedSignals {
 public:
  BlockedSignals() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~BlockedSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  const sigset_t& previous() const { return previous_; }

 private:
  sigset_t previous_;
};

}  // namespace

std::string PythonPath() {
  const char* override_python = std::getenv("HAPNAV_PYTHON");
  return override_python && *override_python ? override_python : HAPNAV_PYTHON;
}

int RunPythonScript(const std::string& script, const std::vector<std::string>& args) {
  const std::string python = PythonPath();
  std::vector<std::string> argv_s{python, script};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  {
    BlockedSignals blocked;
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setsigmask(&attr, &blocked.previous());  // the child starts with hapnav's usual mask
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    // The script's stdout says where it drew in the staging directory; hapnav says where the
    // files went once they are in place. Its stderr (why it failed) goes through.
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    const int spawned = posix_spawnp(&pid, python.c_str(), &files, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    if (spawned != 0) return 127;
    sim::staging_signals::SetChild(pid);
  }
  // Wait without reaping, so that the id stays the child's while a signal handler may kill it.
  siginfo_t info{};
  while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
  }
  if (!sim::staging_signals::ClearChild()) {
    for (;;) pause();  // a signal handler took the child: hapnav is terminating
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

namespace {

// An override names the script the user wants, existing or not (a missing one then fails as a
// plot does, with its status). Otherwise the script installed beside this executable; the
// executable in the build tree (HAPNAV_BUILD_DIR) uses the source tree's instead, so that a copy of
// it moved elsewhere says it has no script rather than reaching back into a clone.
PlotScript FindPlotScript(const char* override_variable, const std::string& name, const std::string& in_source) {
  const char* override_script = std::getenv(override_variable);
  if (override_script && *override_script) return {override_script, {override_script}};
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> places;
  if (!ec) places.push_back(self.parent_path().parent_path() / "share" / "hapnav" / "scripts" / name);
  std::error_code ec_build;
  if (!ec && fs::equivalent(self.parent_path(), HAPNAV_BUILD_DIR, ec_build)) places.push_back(in_source);
  PlotScript found;
  for (const fs::path& place : places) {
    found.looked_in.push_back(place.string());
    if (found.path.empty() && fs::is_regular_file(place, ec)) found.path = place.string();
  }
  return found;
}

}  // namespace

PlotScript PlotForcesScript() { return FindPlotScript("HAPNAV_PLOT_SCRIPT", "plot_forces.py", HAPNAV_PLOT_SCRIPT); }

PlotScript StudyPlotScript() {
  return FindPlotScript("HAPNAV_STUDY_PLOT_SCRIPT", "plot_study.py", HAPNAV_STUDY_PLOT_SCRIPT);
}

}  // namespace hapnav::apps
