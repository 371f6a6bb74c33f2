#include "sim/scenario/scenario_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "sim/scenario/run_report.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::ForceModelKind;

const fs::path kBundled = fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / "facial_nerve_head_on.yaml";

// The bundled approach with only the models these tests read (the runner is the same for all).
Scenario Bundled() {
  Scenario s = LoadScenario(kBundled);
  s.models = {ForceModelKind::kMaxNormal, ForceModelKind::kSum};
  return s;
}

const ModelRun& Model(const RunOutput& r, ForceModelKind kind) {
  for (const ModelRun& m : r.models) {
    if (m.kind == kind) return m;
  }
  throw std::logic_error("model not run");
}

std::string TicksCsv(const RunOutput& r) {
  std::ostringstream out;
  WriteTicksCsv(r, out);
  return out.str();
}

// The full bundled run, shared by the tests that only read it.
class BundledRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(Bundled());
    run_ = new RunOutput(RunScenario(*scenario_));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete scenario_;
  }
  static const Scenario* scenario_;
  static const RunOutput* run_;
};
const Scenario* BundledRun::scenario_ = nullptr;
const RunOutput* BundledRun::run_ = nullptr;

TEST(TrajectoryTest, ApproachMovesAtConstantSpeedThenHolds) {
  TrajectorySpec t;
  t.points_W = {Vec3(0, 0, 0.01), Vec3(0, 0, 0)};
  t.speed_m_per_s = 5e-3;
  EXPECT_DOUBLE_EQ(TrajectoryEnd(t), 2.0);
  EXPECT_NEAR(TrajectoryTarget(t, 1.0).z(), 0.005, 1e-15);
  EXPECT_EQ(TrajectoryTarget(t, 3.0), Vec3(0, 0, 0));
  EXPECT_EQ(TrajectoryTarget(t, -1.0), Vec3(0, 0, 0.01));
}

TEST(TrajectoryTest, WaypointsInterpolateLinearlyInTime) {
  TrajectorySpec t;
  t.kind = TrajectoryKind::kWaypoints;
  t.points_W = {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0.01, 0.02, 0)};
  t.times_s = {0.5, 1.0, 2.0};
  EXPECT_DOUBLE_EQ(TrajectoryEnd(t), 2.0);
  EXPECT_EQ(TrajectoryTarget(t, 0.0), Vec3(0, 0, 0));
  EXPECT_NEAR(TrajectoryTarget(t, 0.75).x(), 0.005, 1e-15);
  EXPECT_NEAR(TrajectoryTarget(t, 1.5).y(), 0.01, 1e-15);
  EXPECT_EQ(TrajectoryTarget(t, 9.0), Vec3(0.01, 0.02, 0));
}

TEST_F(BundledRun, HoldsAfterTheTrajectoryUntilTheArmHasSettled) {
  // Duration 0: the approach (length / speed), then the hold at its end until the tip has stayed
  // within run.settle_tolerance of it for kSettleWindowS, at most run.max_hold; one record per
  // 1 ms tick.
  const HoldStats& h = run_->hold;
  const long end_ticks = std::lround(TrajectoryEnd(scenario_->trajectory) / SlaveWorld::kStepS);
  const long window = std::lround(kSettleWindowS / SlaveWorld::kStepS);
  EXPECT_TRUE(h.until_settled);
  ASSERT_TRUE(h.settled);
  EXPECT_EQ(static_cast<long>(run_->ticks.size()), end_ticks + std::lround(h.hold_s / SlaveWorld::kStepS));
  EXPECT_GE(h.hold_s, kSettleWindowS - 1e-12);
  EXPECT_LE(h.hold_s, scenario_->max_hold_s + 1e-12);
  // The arm ends within the settle tolerance of the last waypoint and stayed there over the
  // window; the tick before the window was outside it (else the hold would have ended a tick sooner).
  const Vec3 last = scenario_->trajectory.points_W.back();
  const std::size_t n = run_->ticks.size();
  for (std::size_t i = n - static_cast<std::size_t>(window); i < n; ++i) {
    EXPECT_LE((run_->ticks[i].tip_W - last).norm(), scenario_->settle_tolerance_m) << "t = " << run_->ticks[i].t_s;
  }
  EXPECT_GT((run_->ticks[n - static_cast<std::size_t>(window) - 1].tip_W - last).norm(), scenario_->settle_tolerance_m);
  EXPECT_DOUBLE_EQ(h.final_distance_m, (run_->ticks.back().tip_W - last).norm());
  EXPECT_NEAR(h.settled_after_s, h.hold_s - kSettleWindowS, 1e-9);
  EXPECT_NEAR(run_->duration_s, static_cast<double>(n) * SlaveWorld::kStepS, 1e-9);
  ASSERT_EQ(run_->models.size(), 2u);
  for (const ModelRun& m : run_->models) EXPECT_EQ(m.results.size(), run_->ticks.size());
  EXPECT_TRUE(run_->tracking.followed);
  EXPECT_EQ(run_->tracking.ticks_beyond, 0);
  EXPECT_TRUE(TrackingWarning(*run_).empty());
  EXPECT_TRUE(SettleWarning(*run_).empty());
}

TEST(ScenarioRunnerTest, MaxHoldBoundsTheHold) {
  // A hold shorter than the settle window can never count as settled: the run ends max_hold
  // after the trajectory, says it did not settle, and warns.
  Scenario s = Bundled();
  s.models = {ForceModelKind::kMaxNormal};
  s.max_hold_s = 0.02;
  const RunOutput r = RunScenario(s);
  const long end_ticks = std::lround(TrajectoryEnd(s.trajectory) / SlaveWorld::kStepS);
  EXPECT_EQ(static_cast<long>(r.ticks.size()), end_ticks + 20);
  EXPECT_FALSE(r.hold.settled);
  EXPECT_NEAR(r.hold.hold_s, 0.02, 1e-9);
  EXPECT_NE(SettleWarning(r).find("run.max_hold"), std::string::npos) << SettleWarning(r);
}

TEST(ScenarioRunnerTest, AFixedDurationIsRunAsGiven) {
  // run.duration cuts the run before the trajectory ends: no hold, not settled, and no warning
  // (the run was cut short on purpose).
  Scenario s = Bundled();
  s.models = {ForceModelKind::kMaxNormal};
  s.duration_s = 0.2;
  const RunOutput r = RunScenario(s);
  EXPECT_EQ(r.ticks.size(), 200u);
  EXPECT_FALSE(r.hold.until_settled);
  EXPECT_FALSE(r.hold.settled);
  EXPECT_EQ(r.hold.hold_s, 0.0);
  EXPECT_TRUE(SettleWarning(r).empty());
}

TEST(ScenarioRunnerTest, AnUnreachableLaterWaypointIsNotFollowedAndSaysWhy) {
  // From the bundled start the tip is sent 0.5 m up within 1 s (0.5 m/s, under the 1 m/s limit).
  // The arm's chain from its shoulder (0.067 m above the world origin) is 0.415 m long (links of
  // 0.16, 0.14, 0.04 and 0.03 m and the 45 mm tool link); the end point lies 0.51 m from it. So the
  // IK misses, the tip falls behind by far more than the 1 mm tolerance, and the cause says the
  // target is out of reach.
  Scenario s = Bundled();
  s.models = {ForceModelKind::kMaxNormal};
  s.trajectory.kind = TrajectoryKind::kWaypoints;
  const Vec3 start = s.trajectory.points_W.front();
  s.trajectory.points_W = {start, start + Vec3(0, 0, 0.5)};
  s.trajectory.times_s = {0.0, 1.0};
  s.trajectory.point_at.clear();
  s.max_hold_s = 0.0;
  const RunOutput r = RunScenario(s);
  EXPECT_FALSE(r.tracking.followed);
  EXPECT_GT(r.tracking.max_m, s.tracking_tolerance_m);
  EXPECT_GT(r.tracking.ticks_beyond, 0);
  EXPECT_TRUE(r.tracking.ik_missed);
  EXPECT_NE(r.tracking.cause.find("cannot reach the target"), std::string::npos) << r.tracking.cause;
  const std::string warning = TrackingWarning(r);
  EXPECT_NE(warning.find("did not follow its trajectory"), std::string::npos) << warning;
  EXPECT_NE(warning.find("run.tracking_tolerance (1 mm)"), std::string::npos) << warning;
  std::ostringstream json;
  WriteSummaryJson(r, json);
  EXPECT_NE(json.str().find("\"trajectory_followed\": false"), std::string::npos);
}

TEST_F(BundledRun, ToolTracksTheTrajectory) {
  // Each joint is a critically damped PD loop at ω = 30 rad/s with velocity feed-forward, so a
  // ramp is followed without lag; the start (speed 0 → v) and the stop (v → 0) leave a transient
  // of at most v·t·e^(−ωt) ≤ v/(eω) = 5 mm/s / (e · 30/s) ≈ 0.06 mm per decoupled joint. The
  // joints are coupled through the arm's inertia and the gains are fixed at the initial posture;
  // allowing 3× for that gives 0.18 mm, still well under the 0.5 mm the nerve contact depends on.
  const double v = scenario_->trajectory.speed_m_per_s;
  const double bound = 3.0 * v / (std::exp(1.0) * kControlOmega);
  EXPECT_LT(run_->tracking.max_m, bound);
  EXPECT_LE(run_->tracking.rms_m, run_->tracking.max_m);
  EXPECT_LT(run_->ticks.back().tracking_error_m, bound);
}

TEST_F(BundledRun, MaxNormalIsZeroFarFromTheNerveAndPositiveAtTheEnd) {
  // The facial nerve's top is at z = 3.5 + 0.75 = 4.25 mm under the trajectory (centreline and
  // radius of sim/scenario/cpa_anatomy.cc). The lowest satellites stand δ below the tip, so while
  // tip_z − δ − margin is more than a slack above 4.25 mm no satellite reads x_i > 0 from it.
  // Slack 0.5 mm: the 0.18 mm tracking bound, up to half a voxel of field error and the smoothing
  // of the centreline. The other untouchable nerves are farther from every satellite: the
  // trigeminal nerve grazes the 45 mm shaft 2.5–4.5 mm above the tip (tool_distance < 0 there),
  // where cube26 has no satellite (its points are at the two ends and the middle of the shaft).
  const double top = 4.25e-3;
  const double slack = 0.5e-3;
  const double far = top + scenario_->haptics.layout.aura_m + scenario_->haptics.margin_m + slack;
  const ModelRun& mn = Model(*run_, ForceModelKind::kMaxNormal);
  ASSERT_GT(run_->ticks.front().tip_W.z(), far);  // the approach starts far away
  int far_ticks = 0;
  for (std::size_t i = 0; i < run_->ticks.size(); ++i) {
    if (run_->ticks[i].tip_W.z() > far) {
      ++far_ticks;
      EXPECT_EQ(mn.results[i].force_W.norm(), 0.0) << "t = " << run_->ticks[i].t_s;
    }
  }
  // (10.5 − 7.25) mm at 5 mm/s = 0.65 s of the approach is far.
  EXPECT_GT(far_ticks, 600);
  // At the end the tip is 0.5 mm into the nerve (within the tracking bound): the lowest
  // satellites are δ + 0.5 mm deep, so |F| ≈ k·(δ + 0.5 mm) = 0.875 N; the tip's own 0.5 mm
  // (less the 0.18 mm tracking bound) must be felt at the very least.
  const double k = 350.0;
  EXPECT_GT(mn.results.back().force_W.norm(), k * (0.5e-3 - 0.18e-3));
  EXPECT_GT(mn.results.back().force_W.z(), 0.0);       // pushes the tool back up, out of the nerve
  EXPECT_LT(run_->ticks.back().tool_distance_m, 0.0);  // the tool is inside U
  EXPECT_TRUE(mn.metrics.onset_mm.has_value());
}

TEST_F(BundledRun, ContactMonitorReportsTheFacialNerveNearTheEnd) {
  // The tool surface reaches the nerve's top (z = 4.25 mm) when the tip has travelled
  // 10.5 − 4.25 = 6.25 mm: t = 1.25 s at 5 mm/s, and ends 0.5 mm in. The monitor reads the
  // nerve's field voxelised from its mesh at 0.25 mm: its zero level lies within half a voxel
  // diagonal (√3/2 · 0.25 = 0.22 mm) of the mesh, and the tip within the 0.18 mm tracking bound
  // of the target. So one event on the facial nerve, opening within (0.22 + 0.18) mm / 5 mm/s =
  // 0.08 s of 1.25 s and reaching 0.5 mm within 0.4 mm; no other tissue is touched.
  constexpr double kTol = 0.22e-3 + 0.18e-3;
  ASSERT_EQ(run_->contacts.size(), 1u);
  const ContactEvent& e = run_->contacts.front();
  EXPECT_EQ(e.tissue, "facial_nerve");
  EXPECT_NEAR(e.start_s, 1.25, kTol / 5e-3 + SlaveWorld::kStepS);
  EXPECT_DOUBLE_EQ(e.end_s, run_->duration_s);  // still in at the end: closed by Finish()
  EXPECT_NEAR(e.deepest_m, 0.5e-3, kTol);
}

// A streamed run (`hapnav run`) writes the bytes of the same run held, keeps no tick, and says the
// same of it: summary and metrics from running statistics equal those computed from the full
// table. The run misses a waypoint out of reach (so the cause reads the joint positions of the IK
// miss's tick) and holds the pulsating tissue of nothing: every field of summary.json is exercised.
TEST(ScenarioRunnerTest, AStreamedRunWritesTheHeldRunsBytesAndHoldsNoTick) {
  Scenario s = Bundled();
  s.models = {ForceModelKind::kMaxNormal, ForceModelKind::kSum, ForceModelKind::kMean};
  s.trajectory.kind = TrajectoryKind::kWaypoints;
  const Vec3 start = s.trajectory.points_W.front();
  s.trajectory.points_W = {start, start + Vec3(0, 0, -0.007), start + Vec3(0, 0, 0.5)};
  s.trajectory.times_s = {0.0, 1.4, 2.4};
  s.trajectory.point_at.clear();
  s.max_hold_s = 0.1;
  const RunOutput held = RunScenario(s);
  std::ostringstream streamed_csv;
  TicksCsvWriter writer(streamed_csv);
  const RunOutput streamed = RunScenario(s, writer);
  EXPECT_TRUE(streamed.ticks.empty());
  for (const ModelRun& m : streamed.models) EXPECT_TRUE(m.results.empty());
  ASSERT_EQ(streamed.tick_count, static_cast<long>(held.ticks.size()));
  EXPECT_EQ(streamed_csv.str(), TicksCsv(held));
  std::ostringstream a, b;
  WriteSummaryJson(held, a);
  WriteSummaryJson(streamed, b);
  EXPECT_EQ(a.str(), b.str());
  EXPECT_NE(b.str().find("cannot reach the target"), std::string::npos) << b.str();
  // The held run's largest contact count, from its table, is what the stream counted.
  for (std::size_t i = 0; i < held.models.size(); ++i) {
    int most = 0;
    for (const haptics::ForceResult& f : held.models[i].results) most = std::max(most, f.contacts);
    EXPECT_EQ(streamed.models[i].max_contacts, most);
    EXPECT_GT(most, 0) << "the run reaches the nerve";
  }
}

TEST(ScenarioRunnerTest, SameScenarioGivesSameBytes) {
  Scenario s = Bundled();
  s.duration_s = 0.2;
  const std::string a = TicksCsv(RunScenario(s));
  const std::string b = TicksCsv(RunScenario(s));
  EXPECT_EQ(a, b);
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 200);
}

TEST(ScenarioRunnerTest, ProgressIsReportedInOrderUpToOne) {
  Scenario s = Bundled();
  s.duration_s = 0.05;
  std::vector<double> seen;
  RunScenario(s, [&](double f) { seen.push_back(f); });
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_GE(seen.size(), 50u);  // every ~1 % of 50 ticks: every tick
}

TEST(ScenarioRunnerTest, PulsationMovesTheFieldWithTheTissue) {
  // The tool holds still with its tip 1 mm above the facial nerve (the approach ends 0.5 mm
  // inside it; 1.5 mm higher), so the lowest satellite (normal straight down, head-on) reads the
  // nerve directly, 1 mm deep. The nerve pulses up and down by A = 0.2 mm at 5 Hz. At t = 50 ms
  // (a quarter period) it is A higher, so that satellite is A deeper and max_normal's |F| grows by
  // k·A = 0.07 N; half of that allows for a normal up to 60° off the motion and field error.
  Scenario s = Bundled();
  s.models = {ForceModelKind::kMaxNormal};
  const Vec3 hold = s.trajectory.points_W.back() + Vec3(0, 0, 1.5e-3);
  s.trajectory.points_W = {hold, hold};
  s.duration_s = 0.1;
  const RunOutput still = RunScenario(s);
  s.tissue_motion.kind = TissueMotionKind::kPulsation;
  s.tissue_motion.labels = {"facial_nerve"};
  s.tissue_motion.direction = Vec3::UnitZ();
  s.tissue_motion.amplitude_m = 0.2e-3;
  s.tissue_motion.frequency_hz = 5.0;
  const RunOutput pulsing = RunScenario(s);
  ASSERT_EQ(still.ticks.size(), pulsing.ticks.size());
  // Tissue never pushes the position-controlled arm: the tool moves exactly as without motion.
  for (std::size_t i = 0; i < still.ticks.size(); ++i) EXPECT_EQ(still.ticks[i].tip_W, pulsing.ticks[i].tip_W);
  const std::size_t quarter = 49;  // t = 50 ms
  ASSERT_NEAR(still.ticks[quarter].t_s, 0.05, 1e-12);
  const double f_still = still.models[0].results[quarter].force_W.norm();
  const double f_pulse = pulsing.models[0].results[quarter].force_W.norm();
  EXPECT_GT(f_still, 0.0);
  EXPECT_GT(f_pulse - f_still, 0.5 * 350.0 * 0.2e-3);
}

// The tool held at the end of the approach, 0.5 mm into the facial nerve, for 50 ms (the initial
// posture is solved exactly, so the arm starts there at rest).
Scenario HeldAtTheEnd() {
  Scenario s = Bundled();
  s.models = {ForceModelKind::kMaxNormal};
  s.trajectory.points_W = {s.trajectory.points_W.back(), s.trajectory.points_W.back()};
  s.duration_s = 0.05;
  return s;
}

// Lowest satellites δ + 0.5 mm deep: |F| ≈ k·(δ + 0.5 mm) = 0.875 N whichever way the field was
// built. A voxel field's zero level lies within a voxel (0.25 mm) of the true curved surface (the
// staircase of the mask), so |F| is within k·0.25 mm ≈ 0.09 N of it.
constexpr double kVoxelForceToleranceN = 350.0 * 0.25e-3;
constexpr double kDeepForceN = 350.0 * (2e-3 + 0.5e-3);

TEST(ScenarioRunnerTest, WithoutMeshesTheVolumeGivesCollidersAndField) {
  Scenario s = HeldAtTheEnd();
  s.meshes.clear();
  const RunOutput r = RunScenario(s);
  EXPECT_NE(std::find(r.tissue_names.begin(), r.tissue_names.end(), "facial_nerve"), r.tissue_names.end());
  EXPECT_NEAR(r.models[0].results.back().force_W.norm(), kDeepForceN, kVoxelForceToleranceN);
}

TEST(ScenarioRunnerTest, WithoutAVolumeTheMeshesAreVoxelised) {
  Scenario s = HeldAtTheEnd();
  s.volume = AnatomyVolumeSpec{};
  const RunOutput r = RunScenario(s);
  EXPECT_EQ(r.tissue_names.size(), s.meshes.size());
  EXPECT_NEAR(r.models[0].results.back().force_W.norm(), kDeepForceN, kVoxelForceToleranceN);
}

TEST(ScenarioRunnerTest, NoModelListedRunsAllSeven) {
  Scenario s = HeldAtTheEnd();
  s.models.clear();
  s.duration_s = 0.002;
  const RunOutput r = RunScenario(s);
  ASSERT_EQ(r.models.size(), haptics::AllForceModels().size());
  for (std::size_t i = 0; i < r.models.size(); ++i) EXPECT_EQ(r.models[i].kind, haptics::AllForceModels()[i]);
}

}  // namespace
}  // namespace hapnav::sim
