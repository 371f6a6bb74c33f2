#include "sim/live/loop_timing.h"

#include <algorithm>
#include <cmath>

namespace hapnav::sim {
namespace {
constexpr double kBinS = 1e-6;
const std::size_t kBins = static_cast<std::size_t>(std::llround(kLoopTimingRangeS / kBinS)) + 1;
}  // namespace

DurationHistogram::DurationHistogram() : bins_(kBins, 0) {}

void DurationHistogram::Add(double seconds) noexcept {
  if (!(seconds >= 0)) seconds = 0;
  const double bin = std::ceil(seconds / kBinS);
  bins_[bin >= static_cast<double>(kBins - 1) ? kBins - 1 : static_cast<std::size_t>(bin)] += 1;
  ++count_;
  max_s_ = std::max(max_s_, seconds);
  sum_s_ += seconds;
}

double DurationHistogram::Quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  if (q >= 1.0) return max_s_;
  // The smallest bin edge with at least ceil(q·n) samples at or below it.
  const std::int64_t rank =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count_))));
  std::int64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank) return std::min(max_s_, static_cast<double>(i) * kBinS);
  }
  return max_s_;
}

void LoopTiming::Add(double deadline_s, double start_s, double end_s) noexcept {
  if (ticks_ == 0) {
    first_start_s_ = start_s;
  } else {
    periods_.Add(start_s - previous_start_s_);
  }
  previous_start_s_ = start_s;
  last_end_s_ = end_s;
  work_.Add(end_s - start_s);
  if (end_s > deadline_s + period_s_) ++overruns_;
  ++ticks_;
}

LoopTimingSummary LoopTiming::Summary() const noexcept {
  LoopTimingSummary s;
  s.period_s = period_s_;
  s.ticks = ticks_;
  s.period_p50_s = periods_.Quantile(0.5);
  s.period_p99_s = periods_.Quantile(0.99);
  s.period_max_s = periods_.max_s();
  s.period_mean_s = periods_.mean_s();
  s.work_p50_s = work_.Quantile(0.5);
  s.work_p99_s = work_.Quantile(0.99);
  s.work_max_s = work_.max_s();
  s.overruns = overruns_;
  s.skipped_periods = skipped_;
  s.wall_s = ticks_ > 0 ? last_end_s_ - first_start_s_ : 0.0;
  return s;
}

}  // namespace hapnav::sim
