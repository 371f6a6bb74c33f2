#include "sim/common/setup_progress.h"

#include <mutex>
#include <utility>

namespace hapnav::sim {
namespace {

SetupListener& Listener() {
  static SetupListener listener;
  return listener;
}

// Steps of parallel builds are reported from their worker threads: one call at a time.
std::mutex& ListenerMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

void SetSetupListener(SetupListener listener) {
  const std::lock_guard<std::mutex> lock(ListenerMutex());
  Listener() = std::move(listener);
}

void ReportSetupStep(const std::string& step, int index, int count) {
  const std::lock_guard<std::mutex> lock(ListenerMutex());
  if (Listener()) Listener()(step, index, count);
}

}  // namespace hapnav::sim
