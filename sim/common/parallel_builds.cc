#include "sim/common/parallel_builds.h"

#include <cstdlib>
#include <string>
#include <thread>

namespace hapnav::sim {

int SetupBuildThreads() {
  if (const char* text = std::getenv("HAPNAV_BUILD_THREADS")) {
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (end != text && *end == '\0' && value >= 1 && value <= 64) return static_cast<int>(value);
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace hapnav::sim
