#pragma once
// `hapnav run --timings` / `compare --timings`: how long the setup's steps and the tick loop took
// on this machine, by the wall clock. Printed after the summary, never written to a file: the
// outputs stay the same bytes whatever the machine (docs/scenarios.md "Timings").
#include <chrono>
#include <ostream>
#include <string>
#include <vector>

namespace hapnav::apps {

class RunTimings {
 public:
  RunTimings() : start_(Clock::now()) {}
  /// A setup step begins (the setup listener's call, sim/common/setup_progress.h): the previous ends.
  void StepBegins(const std::string& step);
  /// The first tick begins: the setup has ended.
  void LoopBegins();
  /// The last tick has ended.
  void LoopEnds();
  /// The setup's total and each step's time, then the loop's per-tick time and its speed against
  /// real time for `ticks` ticks of `simulated_s` seconds.
  void Print(std::ostream& out, long ticks, double simulated_s) const;

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
  std::vector<std::pair<std::string, Clock::time_point>> steps_;
  Clock::time_point loop_begin_{}, loop_end_{};
  bool loop_begun_ = false;
};

}  // namespace hapnav::apps
