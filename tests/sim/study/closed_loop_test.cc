// The whole closed loop (sim/study/closed_loop.h) on the bundled study's world: the device never sends
// more than it may, no support means no force, pressing into a nerve and holding settles, delay
// with the passivity controller stays passive, and the same inputs give the same trace.

#include "sim/study/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "sim/scenario/scenario.h"
#include "sim/teleop/operator_population.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::Vec3;
constexpr double mm = 1e-3;

const fs::path kWorld = fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / "studies" / "cpa_tumour_world.yaml";

// Start above the tumour; the first target on its upper surface 1.2 mm (tool side) from the
// vestibulocochlear nerve, then back.
TrialTask Task() {
  TrialTask t;
  t.start_W = Vec3(24, -3.0, 12) * mm;
  t.targets_W = {Vec3(22.5, -2.7, 3.88) * mm, t.start_W};
  t.dwell_s = 0.3;
  return t;
}

ClosedLoopConfig Config(bool support) {
  ClosedLoopConfig c;
  c.link.mapping.motion_scale = 0.2;
  if (support) c.support = haptics::ForceModelKind::kMaxNormal;
  c.record_ticks = true;
  return c;
}

class ClosedLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scenario_ = new Scenario(LoadScenario(kWorld)); }
  static void TearDownTestSuite() { delete scenario_; }
  static const Scenario& scenario() { return *scenario_; }
  static Scenario* scenario_;
};
Scenario* ClosedLoopTest::scenario_ = nullptr;

TEST_F(ClosedLoopTest, TargetsMapToTheDeviceThroughTheInverseMotionScale) {
  TeleopMappingConfig m;
  m.motion_scale = 0.2;
  m.X_DH_anchor.translation() = Vec3(0.01, 0, 0);
  const TrialTask task = Task();
  const std::vector<Vec3> p_D = TaskTargetsInDevice(task, m);
  ASSERT_EQ(p_D.size(), task.targets_W.size());
  for (std::size_t i = 0; i < p_D.size(); ++i) {
    // Forward mapping at the anchor: p_W = p_start + s·R_WD·(p_D − p_anchor); exact up to rounding.
    const Vec3 back = task.start_W + m.motion_scale * m.R_WD * (p_D[i] - m.X_DH_anchor.translation());
    EXPECT_LT((back - task.targets_W[i]).norm(), 1e-15);
  }
}

TEST_F(ClosedLoopTest, WithoutSupportTheDeviceSendsNoForceAndTheToolFollowsTheHand) {
  const TrialResult r = RunClosedLoopTrial(scenario(), Config(false), OperatorTraits{}, Task());
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.max_applied_force_N, 0.0);
  EXPECT_EQ(r.device_faults, 0);
  // Both targets reached within 1 mm: the slave follows the scaled handle (tremor of 30 µm RMS at
  // the hand is 6 µm at the tool; the PD lag at the dwell's end is far below 1 mm).
  EXPECT_EQ(r.reached_targets, 2);
  // The tool's tip ends where the operator meant it to: the start, to within the arm's tracking
  // and the hand's settling (1 mm, the reach tolerance).
  ASSERT_FALSE(r.ticks.empty());
  EXPECT_LT((r.ticks.back().tip_W - Task().start_W).norm(), 1e-3);
}

TEST_F(ClosedLoopTest, WithSupportEveryForceIsFiniteAndWithinTheDeviceLimits) {
  ClosedLoopConfig c = Config(true);
  c.link.mapping.force_scale = 20.0;  // far more than the device may give: saturation must hold it
  const TrialResult r = RunClosedLoopTrial(scenario(), c, OperatorTraits{}, Task());
  const double f_max = c.device.profile.max_force_N;
  const double rate_step = c.device.profile.force_rate_limit_N_per_s * c.device.period_s;
  double largest_step = 0.0;
  for (std::size_t i = 0; i < r.ticks.size(); ++i) {
    ASSERT_TRUE(r.ticks[i].applied_D.allFinite()) << "tick " << i;
    // The device saturates the command to max_force_N (its direction kept); 1e-12 N of rounding.
    ASSERT_LE(r.ticks[i].applied_D.norm(), f_max + 1e-12) << "tick " << i;
    if (i > 0) largest_step = std::max(largest_step, (r.ticks[i].applied_D - r.ticks[i - 1].applied_D).norm());
  }
  EXPECT_GT(r.max_applied_force_N, 0.5 * f_max);  // the saturation was exercised
  EXPECT_LE(largest_step, rate_step * (1 + 1e-12));
  EXPECT_EQ(r.device_faults, 0);
}

TEST_F(ClosedLoopTest, TheSameTrialGivesTheSameTrace) {
  const TrialResult a = RunClosedLoopTrial(scenario(), Config(true), OperatorTraits{}, Task());
  const TrialResult b = RunClosedLoopTrial(scenario(), Config(true), OperatorTraits{}, Task());
  ASSERT_EQ(a.ticks.size(), b.ticks.size());
  for (std::size_t i = 0; i < a.ticks.size(); ++i) {
    ASSERT_EQ(a.ticks[i].tip_W, b.ticks[i].tip_W) << "tick " << i;
    ASSERT_EQ(a.ticks[i].applied_D, b.ticks[i].applied_D) << "tick " << i;
  }
  EXPECT_EQ(a.errors, b.errors);
  EXPECT_EQ(a.elapsed_s, b.elapsed_s);
}

TEST_F(ClosedLoopTest, RejectsABadConfigurationOrTask) {
  ClosedLoopConfig c = Config(false);
  c.max_duration_s = 0.0;
  EXPECT_THROW(RunClosedLoopTrial(scenario(), c, OperatorTraits{}, Task()), std::invalid_argument);
  c = Config(false);
  c.device.period_s = 2e-3;
  c.device.substeps = 10;
  EXPECT_THROW(RunClosedLoopTrial(scenario(), c, OperatorTraits{}, Task()), std::invalid_argument);
  TrialTask t = Task();
  t.targets_W.clear();
  EXPECT_THROW(RunClosedLoopTrial(scenario(), Config(false), OperatorTraits{}, t), std::invalid_argument);
  t = Task();
  t.targets_W[0].x() = std::nan("");
  EXPECT_THROW(RunClosedLoopTrial(scenario(), Config(false), OperatorTraits{}, t), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::sim

namespace hapnav::sim {
namespace {

// Aim the tip 0.5 mm into the vestibulocochlear nerve's upper surface (its axis near
// (24, −0.45, 2.07) mm, radius 1.25 mm) and hold there for 3 s.
TrialTask PressIntoNerve() {
  TrialTask t;
  t.start_W = Vec3(24, -0.45, 9.0) * mm;
  t.targets_W = {Vec3(24, -0.45, 2.82) * mm};
  t.dwell_s = 3.0;
  return t;
}

// RMS of the handle's velocity (backward differences of the true position) over the last `window_s`.
double HandleVelocityRms(const TrialResult& r, double window_s) {
  const std::size_t n = static_cast<std::size_t>(window_s / 1e-3);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = r.ticks.size() - n; i < r.ticks.size(); ++i) {
    sum += ((r.ticks[i].handle_D - r.ticks[i - 1].handle_D) / 1e-3).squaredNorm();
    ++count;
  }
  return std::sqrt(sum / static_cast<double>(count));
}

OperatorTraits SteadyOperator() {
  OperatorTraits op;
  op.tremor.rms_m = 0.0;  // no tremor: what is left after settling is the loop's own motion
  return op;
}

ClosedLoopConfig PressConfig(double force_scale, double latency_s, bool passivity_controller) {
  ClosedLoopConfig c = Config(true);
  c.link.mapping.force_scale = force_scale;
  c.link.master_to_slave.latency_s = latency_s;
  c.link.slave_to_master.latency_s = latency_s;
  c.link.passivity.controller_enabled = passivity_controller;
  // The damping bound of docs/teleop.md: m/T with the hand's mass on the handle.
  c.link.passivity.max_damping_N_s_per_m = (c.device.profile.handle_mass_kg + SteadyOperator().hand.mass_kg) / 1e-3;
  return c;
}

// A limit cycle against the aura moves the handle by the aura's depth scale at the master (0.1 mm
// at the tool = 0.5 mm at 1:5) at a few hertz: about 2π·5 Hz·0.5 mm ≈ 16 mm/s RMS. A settled hold
// is at rest (the handle's Coulomb friction holds it once the forces balance). 1 mm/s splits the
// two by 16×.
constexpr double kSettledRms = 1e-3;

TEST_F(ClosedLoopTest, PressingIntoANerveAndHoldingSettles) {
  for (double latency : {0.0, 0.05}) {
    const TrialResult r =
        RunClosedLoopTrial(scenario(), PressConfig(1.0, latency, false), SteadyOperator(), PressIntoNerve());
    ASSERT_TRUE(r.completed);
    const double rms = HandleVelocityRms(r, 1.0);
    std::printf(
        "press and hold, latency %.0f ms: handle velocity RMS (last 1 s) %.3g m/s, max force %.3f N, "
        "E_min %.3g J\n",
        latency * 1e3, rms, r.max_applied_force_N, r.min_master_energy_J);
    EXPECT_GT(r.max_applied_force_N, 0.1) << latency;  // the support pushed back
    EXPECT_LT(rms, kSettledRms) << latency;
    EXPECT_EQ(r.device_faults, 0);
  }
}

TEST_F(ClosedLoopTest, AStiffLoopLimitCyclesAndThePassivityControllerDampsIt) {
  // Force scale 3 behind a 50 ms channel: the slave's lag and the delay make the loop active. The
  // observer sees the energy it generates (E < 0) and the handle keeps moving: the settling
  // metric above must see it, or it could not fail.
  const TrialResult active =
      RunClosedLoopTrial(scenario(), PressConfig(3.0, 0.05, false), SteadyOperator(), PressIntoNerve());
  const TrialResult damped =
      RunClosedLoopTrial(scenario(), PressConfig(3.0, 0.05, true), SteadyOperator(), PressIntoNerve());
  const double rms_active = HandleVelocityRms(active, 1.0), rms_damped = HandleVelocityRms(damped, 1.0);
  std::printf("force scale 3, 50 ms: without controller RMS %.3g m/s E_min %.3g J; with it RMS %.3g m/s E_min %.3g J\n",
              rms_active, active.min_master_energy_J, rms_damped, damped.min_master_energy_J);
  EXPECT_GT(rms_active, 10 * kSettledRms);
  EXPECT_LT(active.min_master_energy_J, 0.0);
  // The controller (Hannaford & Ryu) dissipates what the observer sees generated, within its
  // damping bound m/T and the device's saturation, which leave part of the deficit: it must cut
  // both the deficit and the motion at least fivefold, not remove them.
  EXPECT_GT(damped.min_master_energy_J, active.min_master_energy_J / 5);
  EXPECT_LT(rms_damped, rms_active / 5);
  for (const ClosedLoopTick& t : damped.ticks) {
    ASSERT_LE(t.applied_D.norm(), PressConfig(3.0, 0.05, true).device.profile.max_force_N + 1e-12);
  }
}

}  // namespace
}  // namespace hapnav::sim

namespace hapnav::sim {
namespace {

// Unfelt contacts in the closed loop (haptics/unfelt_contact.h): the world of
// scenarios/shaft_on_trigeminal.yaml, the tool held horizontal along +y, and an operator who
// lowers it onto the trigeminal nerve — the target puts the shaft 1.5 mm below the nerve's top,
// 17 mm up the shaft from the tip (tests/integration/unfelt_contacts_test.cc) — and holds 1 s.
const fs::path kShaftWorld = fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / "shaft_on_trigeminal.yaml";

TrialTask LowerShaftOntoNerve() {
  TrialTask t;
  t.start_W = Vec3(16, -10, 20.5) * mm;
  t.targets_W = {Vec3(16, -10, 14) * mm};
  t.dwell_s = 1.0;
  t.tool_axis_W = Vec3::UnitY();
  return t;
}

TrialResult ShaftTrial(std::optional<haptics::ForceModelKind> support, haptics::LayoutKind layout, int count) {
  Scenario s = LoadScenario(kShaftWorld);
  s.haptics.layout.kind = layout;
  s.haptics.layout.count = count;
  ClosedLoopConfig c = Config(false);
  c.support = support;
  c.record_ticks = true;
  const TrialResult r = RunClosedLoopTrial(s, c, SteadyOperator(), LowerShaftOntoNerve());
  std::printf(
      "shaft onto the nerve, %s, %d satellites: %lld of %lld ticks in contact unfelt, deepest %.3f mm, "
      "max force %.3f N\n",
      support ? std::string(haptics::ToString(*support)).c_str() : "no support", count,
      static_cast<long long>(r.unfelt.unfelt_ticks), static_cast<long long>(r.unfelt.contact_ticks),
      r.unfelt.deepest_unfelt_m * 1e3, r.max_applied_force_N);
  return r;
}

// A hold of 1 s at the target is 1 000 ticks; the tool reaches the nerve on the way down, so
// hundreds of them are in contact when nothing pushes back. 100 is a floor well below that.
constexpr std::int64_t kFewestContactTicks = 100;

// Where the shaft meets the nerve cube26 has no satellite (its side satellites stand at the
// shaft's middle and its ends, ≥ 2.8 mm outside the nerve there): max_normal sends nothing, the
// operator never feels the nerve and keeps the tool in it, and every tick in contact is unfelt.
TEST(ClosedLoopUnfeltContacts, Cube26SupportLeavesTheShaftInTheNerveUnfelt) {
  const TrialResult r = ShaftTrial(haptics::ForceModelKind::kMaxNormal, haptics::LayoutKind::kCube26, 26);
  EXPECT_GE(r.unfelt.contact_ticks, kFewestContactTicks);
  EXPECT_EQ(r.unfelt.unfelt_ticks, r.unfelt.contact_ticks);
  EXPECT_GT(r.unfelt.deepest_unfelt_m, 0.0);
  EXPECT_TRUE(r.unfelt.first_unfelt_s.has_value());
  EXPECT_EQ(r.max_applied_force_N, 0.0);  // nothing reached the hand
}

// 128 Fibonacci satellites cover the shaft (about 2.6 mm apart, the nerve 3 mm thick): while the
// tool presses on the nerve from above, every tick with the tool in the nerve has max_normal's
// force at or above half of k·(δ + d). (Pushed on past the nerve's axis, the satellites on both
// sides oppose and the net-limited force drops below half: the study's operators who do that get
// unfelt ticks, and a warning, even with 128 satellites.)
TEST(ClosedLoopUnfeltContacts, DenseFibonacciSupportFeelsEveryTickInContact) {
  const TrialResult r = ShaftTrial(haptics::ForceModelKind::kMaxNormal, haptics::LayoutKind::kFibonacci, 128);
  // From above: the horizontal tool's axis (the tip's height) stays above the nerve's axis, 13 mm
  // high where the shaft crosses it (x = 16 mm), so the contact is one-sided.
  for (const ClosedLoopTick& t : r.ticks) ASSERT_GT(t.tip_W.z(), 13 * mm) << "t = " << t.t_s;
  // The operator's hand does not yield to the support's ≈ 0.8 N (k·δ = 0.7 N at first contact)
  // at once: the tool still goes into the nerve, so the zero below counts real contact ticks.
  EXPECT_GE(r.unfelt.contact_ticks, kFewestContactTicks);
  EXPECT_EQ(r.unfelt.unfelt_ticks, 0);
  EXPECT_FALSE(r.unfelt.first_unfelt_s.has_value());
}

// Without support the ticks in contact are counted, and nothing is owed: no unfelt ticks.
TEST(ClosedLoopUnfeltContacts, WithoutSupportContactTicksAreCountedAndNothingIsOwed) {
  const TrialResult r = ShaftTrial(std::nullopt, haptics::LayoutKind::kCube26, 26);
  EXPECT_GE(r.unfelt.contact_ticks, kFewestContactTicks);
  EXPECT_EQ(r.unfelt.unfelt_ticks, 0);
  EXPECT_FALSE(r.unfelt.first_unfelt_s.has_value());
}

}  // namespace
}  // namespace hapnav::sim
