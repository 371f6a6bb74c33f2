#pragma once
// The timing of a fixed-rate loop (docs/device.md "hapnav serve"): each tick's period (start to
// start) and its work time, in histograms of 1 µs bins up to kLoopTimingRangeS (beyond it: the
// last bin, the exact maximum kept apart), and its overruns — ticks whose work ended after the
// next tick's deadline. Add allocates nothing (the bins are allocated once).

#include <cstdint>
#include <vector>

namespace hapnav::sim {

/// Times up to this are binned at 1 µs; longer ones count in the last bin (their maximum is exact).
inline constexpr double kLoopTimingRangeS = 0.02;

/// A histogram of durations, 1 µs bins over [0, kLoopTimingRangeS].
class DurationHistogram {
 public:
  DurationHistogram();
  void Add(double seconds) noexcept;
  /// The q-quantile (0 ≤ q ≤ 1) as the upper edge of its bin, s (within 1 µs above the true
  /// value; the exact maximum for q = 1). 0 when empty.
  double Quantile(double q) const noexcept;
  double max_s() const noexcept { return max_s_; }
  double mean_s() const noexcept { return count_ > 0 ? sum_s_ / static_cast<double>(count_) : 0.0; }
  std::int64_t count() const noexcept { return count_; }

 private:
  std::vector<std::int64_t> bins_;
  std::int64_t count_ = 0;
  double max_s_ = 0.0;
  double sum_s_ = 0.0;
};

/// What the loop measured.
struct LoopTimingSummary {
  double period_s = 0.0;  ///< the nominal period T
  std::int64_t ticks = 0;
  double period_p50_s = 0.0, period_p99_s = 0.0, period_max_s = 0.0, period_mean_s = 0.0;
  double work_p50_s = 0.0, work_p99_s = 0.0, work_max_s = 0.0;
  std::int64_t overruns = 0;         ///< ticks whose work ended after the next deadline
  std::int64_t skipped_periods = 0;  ///< deadlines given up after falling behind by more than kResyncPeriods
  double wall_s = 0.0;               ///< from the first tick's start to the last one's end, s
};

class LoopTiming {
 public:
  /// The schedule is given up and restarted from now when a tick starts this many periods late.
  static constexpr int kResyncPeriods = 5;

  explicit LoopTiming(double period_s) : period_s_(period_s) {}
  /// One tick: it started at `start_s` (its deadline was `deadline_s`) and its work ended at `end_s`.
  void Add(double deadline_s, double start_s, double end_s) noexcept;
  void AddSkipped(std::int64_t periods) noexcept { skipped_ += periods; }
  LoopTimingSummary Summary() const noexcept;

 private:
  double period_s_;
  DurationHistogram periods_, work_;
  double first_start_s_ = 0.0, previous_start_s_ = 0.0, last_end_s_ = 0.0;
  std::int64_t ticks_ = 0, overruns_ = 0, skipped_ = 0;
};

}  // namespace hapnav::sim
