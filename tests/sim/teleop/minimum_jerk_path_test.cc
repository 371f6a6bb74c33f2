#include "sim/teleop/minimum_jerk_path.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hapnav::sim {
namespace {

using haptics::Vec3;

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(MinimumJerkPath, BoundaryConditionsAndPeakVelocity) {
  const Vec3 start(0.01, -0.02, 0.0);
  const Vec3 goal(0.04, 0.02, 0.01);
  const double T = 0.8;
  const MinimumJerkPath path(start, {PathTarget{goal, T, 0.0}}, 0.05, 0.0);
  const double D = (goal - start).norm();

  // τ = 0 and τ = 1: the polynomial's factors τ² and (1 − τ)² make v and a vanish exactly.
  const PathState s0 = path.Evaluate(0.0);
  EXPECT_EQ(s0.p, start);
  EXPECT_EQ(s0.v, Vec3::Zero());
  EXPECT_EQ(s0.a, Vec3::Zero());
  const PathState s1 = path.Evaluate(T);  // the end: resting at the target
  EXPECT_EQ(s1.p, goal);
  EXPECT_EQ(s1.v, Vec3::Zero());
  EXPECT_EQ(s1.a, Vec3::Zero());
  // Just inside the ends, v = O(τ²) and a = O(τ): at τ = 1e-6, |v| ≤ 30e-12·D/T, |a| ≤ 60e-6·D/T².
  const PathState e0 = path.Evaluate(1e-6 * T);
  EXPECT_LE(e0.v.norm(), 30e-12 * D / T * (1 + 1e-9));
  EXPECT_LE(e0.a.norm(), 60e-6 * D / (T * T) * (1 + 1e-9));
  const PathState e1 = path.Evaluate((1 - 1e-6) * T);
  EXPECT_LE(e1.v.norm(), 30e-12 * D / T * (1 + 1e-6));
  EXPECT_LE(e1.a.norm(), 60e-6 * D / (T * T) * (1 + 1e-6));

  // Peak speed 1.875·D/T at τ = ½ (30·¼·¼ = 1.875), where the acceleration changes sign; nowhere
  // faster. The sampled maximum sits within the grid step of τ = ½: 1.875·(1 − O(Δτ²)).
  const PathState mid = path.Evaluate(0.5 * T);
  EXPECT_NEAR(mid.v.norm(), 1.875 * D / T, 10 * kEps * D / T);
  EXPECT_NEAR(mid.a.norm(), 0.0, 10 * kEps * D / (T * T));
  EXPECT_NEAR((mid.p - 0.5 * (start + goal)).norm(), 0.0, 10 * kEps);
  double fastest = 0.0;
  for (int i = 0; i <= 10000; ++i) fastest = std::max(fastest, path.Evaluate(T * i / 10000.0).v.norm());
  EXPECT_LE(fastest, 1.875 * D / T * (1 + 1e-12));
  // Between grid points: 1.875·(1 − 4·(Δτ/2)²·…): at Δτ = 1e-4 the loss is ≪ 1e-7.
  EXPECT_GE(fastest, 1.875 * D / T * (1 - 1e-7));
}

TEST(MinimumJerkPath, VelocityAndAccelerationAreTheDerivatives) {
  // Central differences of step h: the error is ≤ h²/6·max|third derivative|. For p the jerk is
  // D/T³·60·|1 − 6τ + 6τ²| ≤ 60·D/T³; for v (whose third derivative is the snap, D/T⁴·360·|2τ − 1| ≤
  // 360·D/T⁴) likewise. Plus rounding of the difference: ~ε·|p|/h.
  const Vec3 start(0, 0, 0), goal(0.03, 0, -0.04);
  const double T = 0.5, D = 0.05, h = 1e-4;
  const MinimumJerkPath path(start, {PathTarget{goal, T, 0.0}}, 0.05, 0.0);
  for (int i = 1; i < 50; ++i) {
    const double t = T * i / 50.0;
    const PathState s = path.Evaluate(t), before = path.Evaluate(t - h), after = path.Evaluate(t + h);
    const Vec3 dp = (after.p - before.p) / (2 * h);
    const Vec3 dv = (after.v - before.v) / (2 * h);
    EXPECT_NEAR((dp - s.v).norm(), 0.0, h * h / 6 * 60 * D / (T * T * T) + 10 * kEps * 0.05 / h) << t;
    EXPECT_NEAR((dv - s.a).norm(), 0.0, h * h / 6 * 360 * D / (T * T * T * T) + 10 * kEps * 1.0 / h) << t;
  }
}

TEST(MinimumJerkPath, DurationsFromDistanceAndSpeedOrGivenWithDwells) {
  const Vec3 a(0, 0, 0), b(0.02, 0, 0), c(0.02, 0.001, 0), d(0.02, 0.001, 0);
  const MinimumJerkPath path(a,
                             {PathTarget{b, 0.0, 0.5},   // 20 mm at 0.05 m/s: 0.4 s, then 0.5 s of rest
                              PathTarget{c, 0.0, 0.0},   // 1 mm: 0.02 s, raised to the 0.1 s minimum
                              PathTarget{d, 0.0, 0.0},   // no distance: 0.1 s at rest
                              PathTarget{a, 2.0, 0.0}},  // given: 2 s
                             0.05, 0.1);
  ASSERT_EQ(path.size(), 4u);
  EXPECT_NEAR(path.segment_duration_s(0), 0.4, 1e-15);
  EXPECT_EQ(path.segment_duration_s(1), 0.1);
  EXPECT_EQ(path.segment_duration_s(2), 0.1);
  EXPECT_EQ(path.segment_duration_s(3), 2.0);
  EXPECT_NEAR(path.segment_start_s(1), 0.9, 1e-15);
  EXPECT_NEAR(path.duration_s(), 0.4 + 0.5 + 0.1 + 0.1 + 2.0, 1e-14);
  // At rest during the dwell, at the target.
  const PathState dwell = path.Evaluate(0.6);
  EXPECT_EQ(dwell.p, b);
  EXPECT_EQ(dwell.v, Vec3::Zero());
  // The mean speed of a distance-timed movement is the nominal speed: D/T.
  EXPECT_NEAR((b - a).norm() / path.segment_duration_s(0), 0.05, 1e-15);
  // Before the start and after the end.
  EXPECT_EQ(path.Evaluate(-1.0).p, a);
  EXPECT_EQ(path.Evaluate(100.0).p, a);
  EXPECT_EQ(path.Evaluate(100.0).v, Vec3::Zero());
  // No targets: the start, forever.
  const MinimumJerkPath still(b, {}, 0.05, 0.1);
  EXPECT_EQ(still.duration_s(), 0.0);
  EXPECT_EQ(still.Evaluate(3.0).p, b);
}

TEST(MinimumJerkPath, BadInputsNameTheValue) {
  auto expect_message = [](auto make, const std::string& part) {
    try {
      make();
      ADD_FAILURE() << "no throw for " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_message([&] { MinimumJerkPath(Vec3(nan, 0, 0), {}, 0.05, 0.1); }, "start_D");
  expect_message([&] { MinimumJerkPath(Vec3::Zero(), {}, 0.0, 0.1); }, "nominal_speed_m_per_s");
  expect_message([&] { MinimumJerkPath(Vec3::Zero(), {}, 0.05, -1.0); }, "min_duration_s");
  expect_message(
      [&] {
        MinimumJerkPath(Vec3::Zero(), {PathTarget{}, PathTarget{Vec3(nan, 0, 0)}}, 0.05, 0.1);
      },
      "targets[1].p_D");
  expect_message(
      [&] {
        MinimumJerkPath(Vec3::Zero(), {PathTarget{Vec3::Zero(), -1.0}}, 0.05, 0.1);
      },
      "targets[0].duration_s");
  expect_message(
      [&] {
        MinimumJerkPath(Vec3::Zero(), {PathTarget{Vec3::Zero(), 0.0, nan}}, 0.05, 0.1);
      },
      "targets[0].dwell_s");
}

}  // namespace
}  // namespace hapnav::sim
