// The run's length: one rule for the reader (timed clicks), the memory estimate and the runner.
#include "sim/scenario/run_timing.h"

#include <gtest/gtest.h>

#include "sim/scenario/scenario_limits.h"

namespace hapnav::sim {
namespace {

// An approach of `length_m` at `speed_m_per_s`: it ends at length / speed.
Scenario Approach(double length_m, double speed_m_per_s) {
  Scenario s;
  s.trajectory.kind = TrajectoryKind::kApproach;
  s.trajectory.points_W = {haptics::Vec3(0, 0, length_m), haptics::Vec3::Zero()};
  s.trajectory.speed_m_per_s = speed_m_per_s;
  return s;
}

TEST(RunLength, ADurationFixesTheLengthExactly) {
  Scenario s = Approach(10e-3, 5e-3);  // 2 s of trajectory
  s.duration_s = 0.7;
  const RunLength r = RunLengthOf(s);
  EXPECT_FALSE(r.until_settled);
  EXPECT_EQ(r.longest, 700);
  EXPECT_EQ(r.shortest, 700);
}

TEST(RunLength, WithoutADurationTheHoldEndsBetweenTheTrajectorysEndAndMaxHold) {
  Scenario s = Approach(10e-3, 5e-3);
  s.max_hold_s = 0.4;
  const RunLength r = RunLengthOf(s);
  EXPECT_TRUE(r.until_settled);
  EXPECT_EQ(r.end_tick, 2000);
  EXPECT_EQ(r.settle_window_ticks, 50);  // kSettleWindowS = 0.05 s
  EXPECT_EQ(r.longest, 2000 + 400);
  // The tip may already have stayed in the band for the window when the trajectory ends.
  EXPECT_EQ(r.shortest, 2000);
}

TEST(RunLength, AShortTrajectoryRunsAtLeastTheSettleWindowUnlessTheHoldIsShorter) {
  Scenario s = Approach(0.05e-3, 5e-3);  // 10 ms
  s.max_hold_s = 1.0;
  EXPECT_EQ(RunLengthOf(s).shortest, 50);  // the band is counted from tick 1: 50 ticks at least
  s.max_hold_s = 0.02;                     // the whole run is 10 + 20 ticks, shorter than the window
  EXPECT_EQ(RunLengthOf(s).longest, 30);
  EXPECT_EQ(RunLengthOf(s).shortest, 30);
}

TEST(RunLength, WaypointsEndAtTheirLastTimeAndEveryRunHasATick) {
  Scenario s;
  s.trajectory.kind = TrajectoryKind::kWaypoints;
  s.trajectory.points_W = {haptics::Vec3::Zero(), haptics::Vec3(0, 0, 1e-3)};
  s.trajectory.times_s = {0.0, 0.25};
  s.max_hold_s = 0.0;
  const RunLength r = RunLengthOf(s);
  EXPECT_EQ(r.end_tick, 250);
  EXPECT_EQ(r.longest, 250);
  EXPECT_EQ(r.shortest, 250);
  s.trajectory.times_s = {0.0, 1e-4};  // rounds to tick 0: the run still has its first tick
  EXPECT_EQ(RunLengthOf(s).longest, 1);
  EXPECT_EQ(RunLengthOf(s).shortest, 1);
}

}  // namespace
}  // namespace hapnav::sim
