#include "sim/common/setup_progress.h"

#include <utility>

namespace hapnav::sim {
namespace {

SetupListener& Listener() {
  static SetupListener listener;
  return listener;
}

}  // namespace

void SetSetupListener(SetupListener listener) { Listener() = std::move(listener); }

void ReportSetupStep(const std::string& step, int index, int count) {
  if (Listener()) Listener()(step, index, count);
}

}  // namespace hapnav::sim
