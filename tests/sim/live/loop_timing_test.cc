#include "sim/live/loop_timing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hapnav::sim {
namespace {

// Bins are 1 µs wide and a quantile is its bin's upper edge: within 1 µs above the true value.
constexpr double kBinTol = 1e-6 + 1e-12;

TEST(DurationHistogram, QuantilesOfAUniformSpread) {
  DurationHistogram h;
  // 1000 durations 1 µs … 1000 µs (each on a bin edge, up to rounding).
  for (int i = 1; i <= 1000; ++i) h.Add(i * 1e-6);
  EXPECT_EQ(h.count(), 1000);
  EXPECT_NEAR(h.Quantile(0.5), 500e-6, kBinTol);
  EXPECT_NEAR(h.Quantile(0.99), 990e-6, kBinTol);
  EXPECT_DOUBLE_EQ(h.Quantile(1.0), 1000e-6);
  EXPECT_DOUBLE_EQ(h.max_s(), 1000e-6);
  EXPECT_NEAR(h.mean_s(), 500.5e-6, 1e-12);
}

TEST(DurationHistogram, BeyondTheRangeTheMaximumStaysExact) {
  DurationHistogram h;
  for (int i = 0; i < 99; ++i) h.Add(1e-3);
  h.Add(0.5);  // a half-second stall: beyond the binned 20 ms
  EXPECT_NEAR(h.Quantile(0.5), 1e-3, kBinTol);
  EXPECT_NEAR(h.Quantile(0.99), 1e-3, kBinTol);
  EXPECT_EQ(h.Quantile(1.0), 0.5);
  EXPECT_EQ(DurationHistogram().Quantile(0.5), 0.0);
}

TEST(LoopTiming, PeriodsWorkAndOverruns) {
  LoopTiming t(1e-3);
  // 100 ticks on time with 0.3 ms of work, then one whose work takes 1.5 ms (it ends after the next
  // deadline: an overrun) and the next starting late by the excess.
  double deadline = 10.0;
  for (int k = 0; k < 100; ++k, deadline += 1e-3) t.Add(deadline, deadline + 10e-6, deadline + 310e-6);
  t.Add(deadline, deadline + 10e-6, deadline + 1.51e-3);
  deadline += 1e-3;
  t.Add(deadline, deadline + 0.51e-3, deadline + 0.81e-3);
  const LoopTimingSummary s = t.Summary();
  EXPECT_EQ(s.ticks, 102);
  EXPECT_EQ(s.overruns, 1);
  EXPECT_NEAR(s.period_p50_s, 1e-3, kBinTol);
  EXPECT_NEAR(s.period_max_s, 1.5e-3, 1e-9);  // the late tick started 0.5 ms after its deadline
  EXPECT_NEAR(s.work_p50_s, 300e-6, kBinTol);
  EXPECT_NEAR(s.work_max_s, 1.5e-3, 1e-9);
  EXPECT_NEAR(s.wall_s, 101e-3 + 0.8e-3, 1e-9);
}

}  // namespace
}  // namespace hapnav::sim
