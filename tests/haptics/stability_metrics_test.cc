#include "haptics/stability_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

// A tool moving 0.01 mm per sample along x.
std::vector<RunSample> Line(int n) {
  std::vector<RunSample> s(n);
  for (int i = 0; i < n; ++i) {
    s[i].t_s = i * 1e-3;
    s[i].p_WTo = Vec3(i * 0.01 * mm, 0, 0);
    s[i].tool_distance_m = (1.0 - i * 0.01) * mm;
  }
  return s;
}

TEST(StabilityMetrics, ConstantForceHasNoJumpOrJitter) {
  auto s = Line(100);
  for (auto& x : s) x.force_W = Vec3(0, 0, 0.5);
  const RunMetrics m = ComputeRunMetrics(s);
  EXPECT_EQ(m.jump_N_per_mm, 0.0);
  EXPECT_EQ(m.jitter_deg_per_mm, 0.0);
  ASSERT_TRUE(m.onset_mm.has_value());
  EXPECT_DOUBLE_EQ(*m.onset_mm, 1.0);  // force present from the first sample, 1 mm away
  EXPECT_DOUBLE_EQ(m.peak_N, 0.5);
}

TEST(StabilityMetrics, StepAndRotationAreMeasuredPerMillimetre) {
  auto s = Line(100);
  for (int i = 0; i < 100; ++i) {
    // A 0.2 N step at sample 60 and a 1° turn at sample 80; each step travels 0.01 mm.
    const double mag = i < 60 ? 0.0 : 0.2;
    const double ang = (i < 80 ? 0.0 : 1.0) * std::numbers::pi / 180.0;
    s[i].force_W = mag * Vec3(std::sin(ang), 0, std::cos(ang));
  }
  const RunMetrics m = ComputeRunMetrics(s);
  EXPECT_NEAR(m.jump_N_per_mm, 0.2 / 0.01, 1e-9);
  EXPECT_NEAR(m.jitter_deg_per_mm, 1.0 / 0.01, 1e-6);
  ASSERT_TRUE(m.onset_mm.has_value());
  EXPECT_NEAR(*m.onset_mm, (1.0 - 60 * 0.01), 1e-12);
}

TEST(StabilityMetrics, NoForceMeansNoOnset) {
  const RunMetrics m = ComputeRunMetrics(Line(10));
  EXPECT_FALSE(m.onset_mm.has_value());
  EXPECT_EQ(m.peak_N, 0.0);
  EXPECT_FALSE(ComputeRunMetrics({}).onset_mm.has_value());
}

TEST(StabilityMetrics, StationarySamplesAreSkipped) {
  auto s = Line(3);
  s[1].p_WTo = s[0].p_WTo;  // no motion between samples 0 and 1
  s[1].force_W = Vec3(0, 0, 1);
  s[2].force_W = Vec3(0, 0, 1);
  // Only the moving step 1 → 2 counts, and its force does not change.
  EXPECT_EQ(ComputeRunMetrics(s).jump_N_per_mm, 0.0);
}

}  // namespace
}  // namespace hapnav::haptics
