#include "haptics/passivity_observer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "haptics/master_device.h"

namespace hapnav::haptics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double T = 1e-3;

PassivityObserverConfig WithController(double max_damping = std::numeric_limits<double>::infinity()) {
  PassivityObserverConfig c;
  c.controller_enabled = true;
  c.max_damping_N_s_per_m = max_damping;
  return c;
}

TEST(PassivityObserver, EnergyPushedIntoTheEnvironmentIsPositive) {
  // The environment pushes the handle back (F = −1 N along x) while the handle moves in
  // (v = +0.1 m/s): the hand does work on the environment, −T·F·v = +1e-4 J per period.
  PassivityObserver po;
  for (int n = 0; n < 100; ++n) po.Observe(Vec3(-1.0, 0.0, 0.0), Vec3(0.1, 0.0, 0.0));
  EXPECT_NEAR(po.energy_J(), 0.01, 100 * kEps * 0.01);
  EXPECT_EQ(po.min_energy_J(), 0.0);
  // An environment pushing along the motion delivers energy: E falls.
  PassivityObserver active;
  active.Observe(Vec3(0.0, 2.0, 0.0), Vec3(0.0, 0.5, 0.0));
  EXPECT_NEAR(active.energy_J(), -1e-3, 1e-18);
  EXPECT_EQ(active.min_energy_J(), active.energy_J());
}

TEST(PassivityObserver, ASpringPressedAndReleasedReturnsToZero) {
  // With F_k = −K·(x_k + x_{k+1})/2 held over the period (the trapezoidal spring), −F_k·Δx_k =
  // K(x_{k+1}² − x_k²)/2: E telescopes to U(x_n) − U(x_0), ≥ 0 throughout and 0 back at the start.
  const double K = 500.0;
  PassivityObserver po;
  double x = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const double next = 2e-3 * std::sin(2.0 * 3.141592653589793 * (n + 1) / 1000.0);
    const double v = (next - x) / T;
    po.Observe(Vec3(-K * (x + next) / 2, 0, 0), Vec3(v, 0, 0));
    x = next;
    EXPECT_NEAR(po.energy_J(), 0.5 * K * x * x, 1e-15) << n;  // 2000 sums of ≤ 1e-6 J terms: ≪ 1e-15
  }
  EXPECT_NEAR(po.energy_J(), 0.0, 1e-15);
}

TEST(PassivityObserver, ControllerOffPassesTheForceThrough) {
  PassivityObserver po;
  po.Observe(Vec3(1.0, 0, 0), Vec3(1.0, 0, 0));  // E = −1e-3 J: active, but no controller
  EXPECT_EQ(po.Control(Vec3(0.3, 0.2, 0.1), Vec3(1.0, 0, 0)), Vec3(0.3, 0.2, 0.1));
  EXPECT_EQ(po.alpha_N_s_per_m(), 0.0);
}

TEST(PassivityObserver, ControllerDampsExactlyTheEnergyDeficit) {
  PassivityObserver po(WithController());
  const Vec3 v(0.2, 0.0, 0.0);
  const Vec3 F(1.0, 0.0, 0.0);  // pushes along the motion: an active environment
  po.Observe(F, v);             // E = −2e-4 J
  // Predicted with the coming period: E* = E − T·F·v = −4e-4 J → α = −E*/(T|v|²) = 10 N·s/m.
  const Vec3 out = po.Control(F, v);
  EXPECT_NEAR(po.alpha_N_s_per_m(), 10.0, 1e-12);
  EXPECT_NEAR((out - (F - 10.0 * v)).norm(), 0.0, 1e-12);
  // If the velocity holds, the observed energy lands on zero.
  po.Observe(out, v);
  EXPECT_NEAR(po.energy_J(), 0.0, 1e-18);
  EXPECT_NEAR(po.controller_energy_J(), T * 10.0 * v.squaredNorm(), 1e-18);
  // A passive environment (F against v, E ≥ 0) is left alone.
  EXPECT_EQ(po.Control(-F, v), -F);
  EXPECT_EQ(po.alpha_N_s_per_m(), 0.0);
}

TEST(PassivityObserver, DampingIsClampedAndSlowMotionIsLeftAlone) {
  PassivityObserver clamped(WithController(2.0));
  clamped.Observe(Vec3(1.0, 0, 0), Vec3(0.2, 0, 0));
  clamped.Control(Vec3(1.0, 0, 0), Vec3(0.2, 0, 0));
  EXPECT_EQ(clamped.alpha_N_s_per_m(), 2.0);

  PassivityObserver slow(WithController());
  slow.Observe(Vec3(1.0, 0, 0), Vec3(0.2, 0, 0));
  EXPECT_EQ(slow.Control(Vec3(1.0, 0, 0), Vec3(1e-10, 0, 0)), Vec3(1.0, 0, 0));  // below 1 nm/s
  EXPECT_EQ(slow.alpha_N_s_per_m(), 0.0);
}

TEST(PassivityObserver, SwitchedOnTheControllerGuardsOnlyTheEnergyFromThen) {
  PassivityObserver po;  // off: the observer logs, the controller does not act
  const Vec3 F(1.0, 0.0, 0.0), v(0.2, 0.0, 0.0);
  for (int i = 0; i < 10; ++i) po.Observe(F, v);  // an active environment: E = −10·T·F·v = −2e-3 J
  EXPECT_NEAR(po.energy_J(), -2e-3, 1e-15);
  po.SetController(true, 1);  // at once
  EXPECT_TRUE(po.config().controller_enabled);
  EXPECT_EQ(po.reference_J(), po.energy_J());
  // A passive period (F against v) is left alone, though E < 0: the deficit before the switch is
  // not dissipated in one period.
  EXPECT_EQ(po.Control(-F, v), -F);
  EXPECT_EQ(po.alpha_N_s_per_m(), 0.0);
  // An active one: α damps what E* falls below the reference, (E_ref − E*)/(T|v|²) with
  // E* = E − T·F·v: 2·T·F·v below it after one more observed period → α = 2·|F|/|v| = 10 N·s/m.
  po.Observe(F, v);
  po.Control(F, v);
  EXPECT_NEAR(po.alpha_N_s_per_m(), 2.0 * F.norm() / v.norm(), 1e-9);
  // Off again: the reference stays for the next switch; E is the observer's, never changed.
  po.SetController(false, 1);
  EXPECT_EQ(po.Control(F, v), F);
  po.Reset();
  EXPECT_EQ(po.reference_J(), 0.0);
}

TEST(PassivityObserver, ASwitchRampsTheDampingInAndOutAStepAPeriod) {
  constexpr double kMax = 2.0;  // α_max: every active period below is clamped to it at full weight
  constexpr int kRamp = 10;
  PassivityObserverConfig off = WithController(kMax);
  off.controller_enabled = false;
  PassivityObserver po(off);
  const Vec3 F(1.0, 0.0, 0.0), v(0.2, 0.0, 0.0);
  po.SetController(true, kRamp);
  // The weight steps 1/kRamp a period: α_k = min(k, kRamp)/kRamp · α_max, so a switch changes the
  // force by at most α_max·|v|/kRamp a period.
  double before = 0.0;
  for (int k = 1; k <= kRamp + 3; ++k) {
    po.Observe(F, v);
    const Vec3 out = po.Control(F, v);
    EXPECT_NEAR(po.alpha_N_s_per_m(), std::min(k, kRamp) * kMax / kRamp, 1e-12) << k;
    EXPECT_NEAR(po.controller_weight(), std::min(k, kRamp) / static_cast<double>(kRamp), 1e-12) << k;
    EXPECT_LE(std::abs(po.alpha_N_s_per_m() - before) * v.norm(), kMax * v.norm() / kRamp + 1e-12) << k;
    EXPECT_NEAR((out - (F - po.alpha_N_s_per_m() * v)).norm(), 0.0, 1e-12);
    before = po.alpha_N_s_per_m();
  }
  po.SetController(false, kRamp);
  EXPECT_FALSE(po.config().controller_enabled);
  for (int k = 1; k <= kRamp; ++k) {
    po.Observe(F, v);
    po.Control(F, v);
    EXPECT_NEAR(po.alpha_N_s_per_m(), (kRamp - k) * kMax / kRamp, 1e-12) << k;
  }
  EXPECT_EQ(po.Control(F, v), F);
  // The bound may change while running; a bad one is ignored.
  po.SetMaxDamping(5.0);
  EXPECT_EQ(po.config().max_damping_N_s_per_m, 5.0);
  po.SetMaxDamping(-1.0);
  po.SetMaxDamping(kNaN);
  EXPECT_EQ(po.config().max_damping_N_s_per_m, 5.0);
}

TEST(PassivityObserver, NonFiniteInputsAreFaults) {
  PassivityObserver po(WithController());
  po.Observe(Vec3(-1.0, 0, 0), Vec3(0.1, 0, 0));
  const double e = po.energy_J();
  po.Observe(Vec3(kNaN, 0, 0), Vec3(0.1, 0, 0));
  EXPECT_TRUE(po.fault());
  EXPECT_EQ(po.energy_J(), e);
  EXPECT_EQ(po.Control(Vec3(1.0, 0, 0), Vec3(kNaN, 0, 0)), Vec3::Zero());
  EXPECT_EQ(po.fault_count(), 2);
  po.Reset();
  EXPECT_EQ(po.energy_J(), 0.0);
  EXPECT_EQ(po.fault_count(), 2);
}

TEST(PassivityObserver, ValidateNamesTheBadField) {
  auto expect_field = [](const PassivityObserverConfig& c, const std::string& field) {
    try {
      PassivityObserver po(c);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  PassivityObserverConfig c;
  c.period_s = -1.0;
  expect_field(c, "period_s");
  c = {};
  c.max_damping_N_s_per_m = 0.0;
  expect_field(c, "max_damping_N_s_per_m");
  c = {};
  c.min_speed_m_per_s = kNaN;
  expect_field(c, "min_speed_m_per_s");
}

// The closed loop: a sampled virtual wall (K = 1000 N/m) on a device with b = 0.1 N·s/m, below
// Colgate's K·T/2 = 0.5 — active, as VirtualWall.BelowTheColgateBoundTheWallPumpsEnergy shows —
// the hand pushing 0.5 N into it from 0.5 mm outside. The passivity controller sits between the
// wall and the device; the observer reads the applied force and the reported (exact, Δ = 0)
// mean velocity. Claims, per period n:
//  (a) the controller leaves no predicted deficit: P(n) = E(n) − T·F'(n)·v(n) ≥ 0 (to rounding);
//  (b) so E(n+1) = P(n) − T·F'(n)·(v(n+1) − v(n)) ≥ −T·|F'(n)|·|v(n+1) − v(n)|: the observed energy
//      dips below zero by at most one period's velocity change, and is corrected in the next;
//  (c) energy balance (master_device_test: W(n) ≤ W(0) − E(n)): x_n ≥ x_0 + E(n)/F_h, so the handle
//      never bounces out further than E's worst dip allows — where without the controller it
//      bounces out beyond 2·|x_0|.
struct LoopResult {
  double min_x = 0.0;
  double min_energy = 0.0;
  double worst_dip_bound = 0.0;  // max_n T·|F'(n)|·|v(n+1) − v(n)|
  double scale = 0.0;            // Σ T·|F'·v|: the rounding scale
  bool controller_ok = true;     // (a) held every period
  bool dips_bounded = true;      // (b) held every period
  bool unsaturated = true;
};

LoopResult RunWallLoop(bool controller) {
  MasterDeviceConfig c;
  c.profile.name = "lab";
  c.profile.max_force_N = 1e6;
  c.profile.force_rate_limit_N_per_s = 1e12;
  c.profile.workspace_radius_m = 1.0;
  c.profile.viscous_friction_N_s_per_m = 0.1;
  c.profile.coulomb_friction_N = 0.0;
  c.profile.encoder_resolution_m = 0.0;
  c.enable_ramp_s = 0.0;
  const double x0 = -0.5e-3, push = 0.5, K = 1000.0;
  c.initial_position_m = Vec3(x0, 0, 0);
  MasterDevice d(c);
  d.Enable();
  PassivityObserverConfig pc;
  pc.controller_enabled = controller;
  PassivityObserver po(pc);
  LoopResult r;
  r.min_x = x0;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 v = d.velocity();
    const Vec3 wall(-K * std::max(0.0, d.position().x()), 0, 0);
    const Vec3 out = po.Control(wall, v);
    const double predicted = po.energy_J() - T * out.dot(v);
    r.scale += T * std::abs(out.dot(v)) + T * std::abs(wall.dot(v));
    const double tol = 1e-12 * r.scale;
    if (controller && v.norm() >= pc.min_speed_m_per_s && predicted < -tol) r.controller_ok = false;
    d.Step(Vec3(push, 0, 0), out);
    r.unsaturated = r.unsaturated && d.applied_force() == out;
    po.Observe(d.applied_force(), d.velocity());
    const double dip = T * out.norm() * (d.velocity() - v).norm();
    r.worst_dip_bound = std::max(r.worst_dip_bound, dip);
    if (controller && po.energy_J() < std::min(0.0, predicted) - dip - tol) r.dips_bounded = false;
    r.min_energy = std::min(r.min_energy, po.energy_J());
    r.min_x = std::min(r.min_x, d.true_position().x());
    if (d.true_position().x() < x0 + po.energy_J() / push - 1e-12 * r.scale / push) r.dips_bounded = false;
  }
  return r;
}

TEST(PassivityController, KeepsTheObservedEnergyFromGoingNegative) {
  const LoopResult with = RunWallLoop(true);
  ASSERT_TRUE(with.unsaturated);
  EXPECT_TRUE(with.controller_ok);
  EXPECT_TRUE(with.dips_bounded);
  EXPECT_GE(with.min_energy, -with.worst_dip_bound - 1e-12 * with.scale);
  EXPECT_GE(with.min_x, -0.5e-3 + with.min_energy / 0.5 - 1e-12 * with.scale);

  // Against the 0.25 mJ the hand put in (F_h·|x_0|): one period's dip is ~T·|F'|·T·|F'|/m ≈ 2e-5 J
  // for |F'| ≈ 1 N, so by (c) the handle stays well inside 2·|x_0|; without the controller the wall
  // delivers more than the hand's 0.25 mJ and the handle bounces out beyond 2·|x_0|.
  EXPECT_GT(with.min_energy, -0.5 * 0.5e-3);
  EXPECT_GT(with.min_x, 2.0 * -0.5e-3);
  const LoopResult without = RunWallLoop(false);
  EXPECT_LT(without.min_energy, -0.5 * 0.5e-3);
  EXPECT_LT(without.min_x, 2.0 * -0.5e-3);
}

}  // namespace
}  // namespace hapnav::haptics
