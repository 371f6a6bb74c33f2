#include "sim/common/staging_signals.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sim/common/staged_output.h"

namespace hapnav::sim::staging_signals {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
constexpr int kSignalCount = sizeof(kSignals) / sizeof(kSignals[0]);
constexpr int kMaxFiles = 128;   // make-anatomy, the command writing the most, writes 9
constexpr int kMaxCreated = 16;  // output directories created for one staging directory
constexpr std::size_t kMaxPath = 4096;

enum State : int { kIdle, kWatching, kSwapping, kCleaning };

// Everything the handler reads is written before it is published by an atomic store.
std::atomic<int> g_state{kIdle};
std::atomic<int> g_held_signal{0};
std::atomic<pid_t> g_child{0};
std::atomic<int> g_file_count{0};
std::atomic<int> g_created_count{0};
char g_staging[kMaxPath];
char g_files[kMaxFiles][kMaxPath];
char g_created[kMaxCreated][kMaxPath];
struct sigaction g_previous[kSignalCount];
bool g_installed[kSignalCount];

void Store(char* slot, const std::filesystem::path& path) {
  const std::string s = path.string();
  if (s.size() >= kMaxPath) throw OutputError("output path too long (" + std::to_string(s.size()) + " bytes): " + s);
  std::memcpy(slot, s.c_str(), s.size() + 1);
}

// Terminates hapnav by `sig` as if no handler had been installed.
void Reraise(int sig) {
  signal(sig, SIG_DFL);
  raise(sig);  // pending until the handler returns (the signal is blocked inside it)
}

extern "C" void OnSignal(int sig) {
  const int saved_errno = errno;
  int expected = kWatching;
  if (!g_state.compare_exchange_strong(expected, kCleaning)) {
    if (expected == kSwapping) {
      g_held_signal.store(sig);  // EndSwap raises it once the output is whole
    } else if (expected == kIdle) {
      Reraise(sig);
    }  // kCleaning: another thread removes the staging files and terminates hapnav
    errno = saved_errno;
    return;
  }
  const pid_t child = g_child.exchange(0);
  if (child > 0) {
    kill(child, SIGKILL);
    while (waitpid(child, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  const int files = g_file_count.load();
  for (int i = 0; i < files; ++i) unlink(g_files[i]);
  rmdir(g_staging);
  const int created = g_created_count.load();
  for (int i = 0; i < created; ++i) rmdir(g_created[i]);  // only empty ones go
  Reraise(sig);
}

void RestoreHandlers() {
  for (int i = 0; i < kSignalCount; ++i) {
    if (g_installed[i]) sigaction(kSignals[i], &g_previous[i], nullptr);
    g_installed[i] = false;
  }
}

}  // namespace

void Watch(const std::filesystem::path& staging_dir, const std::vector<std::filesystem::path>& created_dirs) {
  if (g_state.load() != kIdle) throw std::logic_error("staging_signals::Watch: a staging directory is already watched");
  if (created_dirs.size() > static_cast<std::size_t>(kMaxCreated)) {
    throw OutputError("too many output directories to create for " + staging_dir.string());
  }
  g_file_count.store(0);
  g_created_count.store(0);
  g_held_signal.store(0);
  g_child.store(0);
  Store(g_staging, staging_dir);
  for (std::size_t i = 0; i < created_dirs.size(); ++i) Store(g_created[i], created_dirs[i]);
  g_created_count.store(static_cast<int>(created_dirs.size()));
  g_state.store(kWatching);
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  for (int s : kSignals) sigaddset(&action.sa_mask, s);  // one handler at a time
  action.sa_flags = SA_RESTART;
  for (int i = 0; i < kSignalCount; ++i) {
    struct sigaction current {};
    sigaction(kSignals[i], nullptr, &current);
    // A signal hapnav was started with ignored (nohup, a background job) stays ignored.
    if (current.sa_handler == SIG_IGN) continue;
    g_installed[i] = sigaction(kSignals[i], &action, &g_previous[i]) == 0;
  }
}

void AddFile(const std::filesystem::path& file) {
  const int n = g_file_count.load();
  if (n >= kMaxFiles) throw OutputError("more than " + std::to_string(kMaxFiles) + " output files");
  Store(g_files[n], file);
  g_file_count.store(n + 1);
}

void SetChild(pid_t pid) { g_child.store(pid); }

bool ClearChild() { return g_child.exchange(0) != 0; }

bool BeginSwap() {
  int expected = kWatching;
  return g_state.compare_exchange_strong(expected, kSwapping);
}

void EndSwap() {
  RestoreHandlers();
  g_state.store(kIdle);
  const int held = g_held_signal.exchange(0);
  if (held != 0) raise(held);
}

void Unwatch() {
  RestoreHandlers();
  int expected = kWatching;
  g_state.compare_exchange_strong(expected, kIdle);
}

}  // namespace hapnav::sim::staging_signals
