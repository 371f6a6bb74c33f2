#include "apps/run_timings.h"

#include <algorithm>

#include <fmt/format.h>

namespace hapnav::apps {

void RunTimings::StepBegins(const std::string& step) { steps_.emplace_back(step, Clock::now()); }

void RunTimings::LoopBegins() {
  if (loop_begun_) return;
  loop_begun_ = true;
  loop_begin_ = Clock::now();
}

void RunTimings::LoopEnds() { loop_end_ = Clock::now(); }

void RunTimings::Print(std::ostream& out, long ticks, double simulated_s) const {
  auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const Clock::time_point setup_end = loop_begun_ ? loop_begin_ : loop_end_;
  out << fmt::format("timings (wall clock on this machine):\n  setup {:.3f} s\n", seconds(start_, setup_end));
  std::size_t width = 13;  // "scenario file"
  for (const auto& step : steps_) width = std::max(width, step.first.size());
  // Before the first step: reading the scenario file itself.
  if (!steps_.empty()) {
    out << fmt::format("    {:<{}} {:8.3f} s\n", "scenario file", width, seconds(start_, steps_[0].second));
  }
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Clock::time_point end = i + 1 < steps_.size() ? steps_[i + 1].second : setup_end;
    out << fmt::format("    {:<{}} {:8.3f} s\n", steps_[i].first, width, seconds(steps_[i].second, end));
  }
  const double loop_s = seconds(setup_end, loop_end_);
  out << fmt::format("  tick loop {:.3f} s for {} ticks: {:.1f} µs per tick, {:.1f}× real time\n", loop_s, ticks,
                     ticks > 0 ? loop_s / static_cast<double>(ticks) * 1e6 : 0.0,
                     loop_s > 0 ? simulated_s / loop_s : 0.0);
}

}  // namespace hapnav::apps
