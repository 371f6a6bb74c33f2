#include "haptics/master_device.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "haptics/passivity_observer.h"

namespace hapnav::haptics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// A laboratory device: the physics of `mass`, `b`, `fc`, `delta`, limits far away (no saturation,
// no rate limiting, 1 m workspace) and no ramp, so that a test sees the handle dynamics alone.
MasterDeviceConfig LabConfig(double b, double fc = 0.0, double delta = 0.0, double mass = 0.045) {
  MasterDeviceConfig c;
  c.profile.name = "lab";
  c.profile.max_force_N = 1e6;
  c.profile.force_rate_limit_N_per_s = 1e12;
  c.profile.workspace_radius_m = 1.0;
  c.profile.handle_mass_kg = mass;
  c.profile.viscous_friction_N_s_per_m = b;
  c.profile.coulomb_friction_N = fc;
  c.profile.encoder_resolution_m = delta;
  c.enable_ramp_s = 0.0;
  return c;
}

MasterDeviceConfig Touch(double ramp_s = 0.0) {
  MasterDeviceConfig c;
  c.enable_ramp_s = ramp_s;
  return c;
}

void ExpectThrowsNaming(const MasterDeviceConfig& c, const std::string& field) {
  try {
    c.Validate();
    ADD_FAILURE() << "no throw for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Config

TEST(MasterDeviceConfig, DefaultsAreValidAndTheTouchProfile) {
  const MasterDeviceConfig c;
  EXPECT_NO_THROW(c.Validate());
  EXPECT_EQ(c.profile.name, "touch");
  EXPECT_EQ(c.period_s, 1e-3);
}

TEST(MasterDeviceConfig, ValidateNamesTheBadField) {
  MasterDeviceConfig c;
  c.period_s = 0.0;
  ExpectThrowsNaming(c, "period_s");
  c = {};
  c.substeps = 0;
  ExpectThrowsNaming(c, "substeps");
  c = {};
  c.enable_ramp_s = -1.0;
  ExpectThrowsNaming(c, "enable_ramp_s");
  c = {};
  c.command_timeout_s = kNaN;
  ExpectThrowsNaming(c, "command_timeout_s");
  c = {};
  c.stop_stiffness_N_per_m = 1e7;  // k·h² = 1e7·1e-8 = 0.1 > m = 0.045: an unstable explicit stop
  ExpectThrowsNaming(c, "stop_stiffness_N_per_m");
  c = {};
  c.stop_damping_N_s_per_m = 1000.0;  // b·h = 0.1 > m
  ExpectThrowsNaming(c, "stop_damping_N_s_per_m");
  c = {};
  c.max_hand_force_N = 0.0;
  ExpectThrowsNaming(c, "max_hand_force_N");
  c = {};
  c.initial_position_m = Vec3(0.2, 0.0, 0.0);  // beyond touch's 0.075 m
  ExpectThrowsNaming(c, "initial_position_m");
  c = {};
  c.profile.max_force_N = -1.0;
  ExpectThrowsNaming(c, "max_force_N");
  EXPECT_THROW(MasterDevice{c}, std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Force path: state machine, saturation, rate limit, ramp

TEST(MasterDevice, StartsDisabledAndRendersNothing) {
  MasterDevice d(Touch());
  EXPECT_EQ(d.state(), DeviceState::kDisabled);
  for (int i = 0; i < 10; ++i) d.Step(Vec3::Zero(), Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(d.applied_force(), Vec3::Zero());
  EXPECT_EQ(d.fault_count(), 0);  // a disabled device expects no command: no stale fault either
  EXPECT_EQ(d.last_fault(), DeviceFault::kNone);
}

TEST(MasterDevice, RampsFromZeroToFullOverTheRampTime) {
  MasterDevice d(Touch(0.1));
  d.Enable();
  EXPECT_EQ(d.state(), DeviceState::kRamping);
  const Vec3 command(0.6, 0.0, 0.8);  // 1 N, below the 3.3 N saturation
  // Gain k·T/ramp = k/100 after k periods; the change per period (0.01 N) is far below the rate
  // limit's 1 N, so the applied force is exactly the ramped command (to one rounding per product).
  for (int k = 1; k <= 100; ++k) {
    d.Step(Vec3::Zero(), command);
    const double gain = (k - 1) / 100.0;
    EXPECT_NEAR((d.applied_force() - gain * command).norm(), 0.0, 4 * kEps) << "period " << k;
    // The gain reaches 1 at the end of the 100th period (100·T = the ramp time).
    EXPECT_EQ(d.state(), k < 100 ? DeviceState::kRamping : DeviceState::kEnabled) << k;
  }
  d.Step(Vec3::Zero(), command);
  EXPECT_EQ(d.applied_force(), command);
}

TEST(MasterDevice, SaturatesToTheProfileMaxForceKeepingDirection) {
  MasterDevice d(Touch());
  d.Enable();
  const Vec3 command = 10.0 * Vec3(1.0, 2.0, 2.0) / 3.0;
  for (int i = 0; i < 20; ++i) d.Step(Vec3::Zero(), command);  // 3.3 N reached after 4 periods of 1 N
  // Magnitude 3.3 N and direction (1,2,2)/3, each to a few roundings.
  EXPECT_NEAR(d.applied_force().norm(), 3.3, 8 * kEps * 3.3);
  EXPECT_NEAR((d.applied_force().normalized() - command.normalized()).norm(), 0.0, 8 * kEps);
}

TEST(MasterDevice, RateLimitSlewsByRTimesTPerPeriod) {
  MasterDevice d(Touch());
  d.Enable();
  // touch: R = 1000 N/s, T = 1 ms → 1 N per period: 0 → 3 N in exactly three periods.
  for (int k = 1; k <= 3; ++k) {
    d.Step(Vec3::Zero(), Vec3(3.0, 0.0, 0.0));
    EXPECT_NEAR(d.applied_force().x(), 1.0 * k, 4 * kEps * k);
  }
  // Reversal to −3 N: straight through zero at 1 N per period, six periods.
  for (int k = 1; k <= 6; ++k) {
    d.Step(Vec3::Zero(), Vec3(-3.0, 0.0, 0.0));
    EXPECT_NEAR(d.applied_force().x(), 3.0 - k, 16 * kEps);
    EXPECT_NEAR(d.applied_force().y(), 0.0, 0.0);
  }
}

TEST(MasterDevice, NonFiniteCommandFaultsAndRampsToZeroWithItsReason) {
  for (double bad : {kNaN, kInf, -kInf}) {
    MasterDevice d(Touch());
    d.Enable();
    for (int i = 0; i < 5; ++i) d.Step(Vec3::Zero(), Vec3(0.0, 3.0, 0.0));
    ASSERT_NEAR(d.applied_force().y(), 3.0, 1e-12);
    d.Step(Vec3::Zero(), Vec3(0.0, bad, 0.0));
    EXPECT_EQ(d.state(), DeviceState::kFaulted);
    EXPECT_EQ(d.last_fault(), DeviceFault::kNonFiniteCommand);
    EXPECT_EQ(d.fault_count(), 1);
    EXPECT_NE(d.fault_message().find("non-finite commanded force"), std::string_view::npos) << d.fault_message();
    // Down at the rate limit, 1 N per period: 2, 1, 0 — the fault's own period included.
    EXPECT_NEAR(d.applied_force().y(), 2.0, 1e-12);
    d.Step(Vec3::Zero(), Vec3(0.0, 3.0, 0.0));  // finite commands no longer render
    EXPECT_NEAR(d.applied_force().y(), 1.0, 1e-12);
    d.Step(Vec3::Zero(), Vec3(0.0, 3.0, 0.0));
    EXPECT_EQ(d.applied_force(), Vec3::Zero());
    for (int i = 0; i < 10; ++i) d.Step(Vec3::Zero(), Vec3(0.0, 3.0, 0.0));
    EXPECT_EQ(d.applied_force(), Vec3::Zero());
    EXPECT_EQ(d.fault_count(), 1);  // latched, counted once
    // Re-enabling clears the state (not the record) and ramps again.
    d.Enable();
    EXPECT_EQ(d.state(), DeviceState::kEnabled);
    EXPECT_EQ(d.last_fault(), DeviceFault::kNonFiniteCommand);
    d.Step(Vec3::Zero(), Vec3(0.0, 3.0, 0.0));
    EXPECT_NEAR(d.applied_force().y(), 1.0, 1e-12);
  }
}

TEST(MasterDevice, HeldCommandTimesOut) {
  MasterDevice d(Touch());
  d.Enable();
  d.Step(Vec3::Zero(), Vec3(0.5, 0.0, 0.0));
  // After k holds the command is k·T old; the 10 ms timeout is exceeded at the 11th hold.
  for (int k = 1; k <= 10; ++k) {
    d.StepWithoutCommand(Vec3::Zero());
    ASSERT_EQ(d.state(), DeviceState::kEnabled) << k;
    EXPECT_NEAR(d.applied_force().x(), 0.5, 1e-15);  // zero-order hold
  }
  d.StepWithoutCommand(Vec3::Zero());
  EXPECT_EQ(d.state(), DeviceState::kFaulted);
  EXPECT_EQ(d.last_fault(), DeviceFault::kStaleCommand);
  EXPECT_NE(d.fault_message().find("old"), std::string_view::npos) << d.fault_message();
  EXPECT_EQ(d.applied_force(), Vec3::Zero());  // 0.5 N is within one period's slew
}

TEST(MasterDevice, StampedCommandsMustBeRecentAndNotFromTheFuture) {
  {
    MasterDevice d(Touch());
    d.Enable();
    for (int i = 0; i < 30; ++i) d.Step(Vec3::Zero(), Vec3::Zero());
    d.Step(Vec3::Zero(), Vec3(0.1, 0, 0), d.time_s() - 0.005);  // 5 ms of channel delay: fine
    EXPECT_EQ(d.state(), DeviceState::kEnabled);
    d.Step(Vec3::Zero(), Vec3(0.1, 0, 0), d.time_s() - 0.02);  // 20 ms > the 10 ms timeout
    EXPECT_EQ(d.last_fault(), DeviceFault::kStaleCommand);
  }
  {
    MasterDevice d(Touch());
    d.Enable();
    d.Step(Vec3::Zero(), Vec3(0.1, 0, 0), d.time_s() + 0.001);
    EXPECT_EQ(d.last_fault(), DeviceFault::kStaleCommand);
    EXPECT_NE(d.fault_message().find("future"), std::string_view::npos) << d.fault_message();
  }
  {
    MasterDevice d(Touch());
    d.Enable();
    d.Step(Vec3::Zero(), Vec3(0.1, 0, 0), kNaN);
    EXPECT_EQ(d.last_fault(), DeviceFault::kNonFiniteCommand);
  }
}

TEST(MasterDevice, BadHandInputFaultsAndKeepsThePhysicsFinite) {
  MasterDevice d(Touch());
  d.Enable();
  d.Step(Vec3(kNaN, 0.0, 0.0), Vec3::Zero());
  EXPECT_EQ(d.last_fault(), DeviceFault::kBadHandInput);
  EXPECT_TRUE(d.true_position().allFinite());
  EXPECT_EQ(d.true_velocity(), Vec3::Zero());  // the NaN was replaced by zero: the handle stays

  MasterDevice e(Touch());
  e.Enable();
  e.Step(Vec3(0.0, 1e6, 0.0), Vec3::Zero());
  EXPECT_EQ(e.last_fault(), DeviceFault::kBadHandInput);
  EXPECT_NE(e.fault_message().find("max_hand_force_N"), std::string_view::npos) << e.fault_message();
  // The physics saw 100 N (clamped): over one period from rest, v ≤ 100 N·T/m.
  EXPECT_LE(e.true_velocity().norm(), 100.0 * 1e-3 / 0.045 * (1 + 1e-12));

  MasterDevice f(Touch());
  f.SetHandOrientation(Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(f.last_fault(), DeviceFault::kBadHandInput);
  EXPECT_EQ(f.state(), DeviceState::kFaulted);  // non-finite inputs fault in every state
  EXPECT_TRUE(f.orientation().isApprox(Eigen::Quaterniond::Identity()));
}

TEST(MasterDevice, ExplicitFaultRecordsItsText) {
  MasterDevice d(Touch());
  d.Enable();
  d.Fault("operator released the clutch");
  EXPECT_EQ(d.state(), DeviceState::kFaulted);
  EXPECT_EQ(d.last_fault(), DeviceFault::kExternal);
  EXPECT_NE(d.fault_message().find("operator released the clutch"), std::string_view::npos);
  d.Fault("second");
  EXPECT_EQ(d.fault_count(), 1);  // already faulted
  d.Enable();
  d.Fault(std::string(1000, 'x'));  // longer than the buffer: truncated, not overrun
  EXPECT_EQ(d.fault_count(), 2);
  EXPECT_LT(d.fault_message().size(), 192u);
  EXPECT_EQ(ToString(DeviceFault::kExternal), "external");
  EXPECT_EQ(ToString(DeviceState::kFaulted), "faulted");
}

TEST(MasterDevice, DisableSlewsToZero) {
  MasterDevice d(Touch());
  d.Enable();
  for (int i = 0; i < 5; ++i) d.Step(Vec3::Zero(), Vec3(0.0, 0.0, 2.5));
  d.Disable();
  d.Step(Vec3::Zero(), Vec3(0.0, 0.0, 2.5));
  EXPECT_NEAR(d.applied_force().z(), 1.5, 1e-12);
  d.Step(Vec3::Zero(), Vec3(0.0, 0.0, 2.5));
  d.Step(Vec3::Zero(), Vec3(0.0, 0.0, 2.5));
  EXPECT_EQ(d.applied_force(), Vec3::Zero());
  EXPECT_EQ(d.fault_count(), 0);
}

// The guarantee of docs/design.md §10: whatever arrives — random, huge, NaN, ±∞ commands and hand
// forces, stale stamps, enable/disable/fault at random — the applied force is finite, within the
// max force and within the rate limit, and the handle state stays finite.
TEST(MasterDevice, AppliedForceIsAlwaysFiniteBoundedAndRateLimited) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 99);
  const double specials[] = {kNaN, kInf, -kInf, 1e300, -1e300, 1e-300, 0.0};
  auto random_vector = [&](double scale) {
    Vec3 v(scale * unit(rng), scale * unit(rng), scale * unit(rng));
    if (pick(rng) < 8) v[pick(rng) % 3] = specials[pick(rng) % 7];
    return v;
  };
  for (const DeviceProfile& profile : DeviceProfiles()) {
    MasterDeviceConfig c;
    c.profile = profile;
    c.enable_ramp_s = 0.02;
    MasterDevice d(c);
    // Bounds to a few roundings: the clamp's scale factor and the sum each round once (ε each).
    const double f_max = profile.max_force_N * (1.0 + 8 * kEps);
    const double step_max =
        profile.force_rate_limit_N_per_s * c.period_s * (1.0 + 8 * kEps) + 8 * kEps * profile.max_force_N;
    Vec3 previous = d.applied_force();
    for (int i = 0; i < 20000; ++i) {
      const int action = pick(rng);
      if (action < 3) d.Enable();
      if (action == 3) d.Disable();
      if (action == 4) d.Fault("random");
      if (action == 5) d.SetHandOrientation(Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)));
      const Vec3 hand = random_vector(pick(rng) < 5 ? 500.0 : 2.0);
      const Vec3 command = random_vector(pick(rng) < 50 ? 10.0 : 1e5);
      if (action < 60) {
        d.Step(hand, command);
      } else if (action < 80) {
        d.StepWithoutCommand(hand);
      } else {
        d.Step(hand, command, d.time_s() - 0.02 * (unit(rng) + 0.5));
      }
      const Vec3& f = d.applied_force();
      ASSERT_TRUE(f.allFinite()) << profile.name << " period " << i;
      ASSERT_LE(f.norm(), f_max) << profile.name << " period " << i;
      ASSERT_LE((f - previous).norm(), step_max) << profile.name << " period " << i;
      ASSERT_TRUE(d.true_position().allFinite() && d.true_velocity().allFinite() && d.position().allFinite());
      if (d.state() == DeviceState::kFaulted || d.state() == DeviceState::kDisabled) {
        ASSERT_LE(f.norm(), previous.norm() * (1.0 + 8 * kEps)) << "a faulted device's force only shrinks";
      }
      previous = f;
    }
    EXPECT_GT(d.fault_count(), 0);
  }
}

// ---------------------------------------------------------------------------------------------
// Handle physics

TEST(MasterDevice, FreeHandleFollowsTheSymplecticEulerTrajectory) {
  // No friction: after M substeps of h from rest, v = M·h·a and x = h²·a·M(M+1)/2 exactly in real
  // arithmetic; ~M roundings of relative ε each.
  MasterDevice d(LabConfig(0.0));
  const double a = 0.3 / 0.045;
  const double h = 1e-4;
  for (int n = 0; n < 100; ++n) d.Step(Vec3(0.3, 0.0, 0.0), Vec3::Zero());
  const double M = 1000;
  EXPECT_NEAR(d.true_velocity().x(), M * h * a, 2 * M * kEps * M * h * a);
  EXPECT_NEAR(d.true_position().x(), h * h * a * M * (M + 1) / 2, 2 * M * kEps * h * h * a * M * M);
}

TEST(MasterDevice, CoulombFrictionSticksBelowAndSlidesAbove) {
  MasterDevice stuck(LabConfig(0.0, 0.05));
  for (int n = 0; n < 500; ++n) stuck.Step(Vec3(0.03, -0.03, 0.0), Vec3::Zero());  // |F| = 0.042 N < 0.05 N
  EXPECT_EQ(stuck.true_velocity(), Vec3::Zero());
  EXPECT_EQ(stuck.true_position(), Vec3::Zero());

  // Above: the implicit law gives v = M·h·(F − f_c)/m from rest, exactly (to rounding).
  MasterDevice sliding(LabConfig(0.0, 0.05));
  for (int n = 0; n < 10; ++n) sliding.Step(Vec3(0.0, 0.0, 0.2), Vec3::Zero());
  const double expected = 100 * 1e-4 * (0.2 - 0.05) / 0.045;
  EXPECT_NEAR(sliding.true_velocity().z(), expected, 400 * kEps * expected);
}

TEST(MasterDevice, ViscousFrictionGivesTheTerminalVelocity) {
  // Backward Euler keeps the exact fixed point F/b; the error decays by 1/(1 + h·b/m) per substep:
  // (1 + 1e-4/0.045)^−10000 ≈ e^−22 ≈ 2.5e-10 of F/b after 1 s.
  MasterDevice d(LabConfig(1.0));
  for (int n = 0; n < 1000; ++n) d.Step(Vec3(0.1, 0.0, 0.0), Vec3::Zero());
  EXPECT_NEAR(d.true_velocity().x(), 0.1, 1e-9);
}

TEST(MasterDevice, TheSimulatedHandleCreatesNoEnergy) {
  // Each substep: ½m|v⁺|² − ½m|v|² = h·F·v⁺ − h·b|v⁺|² − h·f_c|v⁺| − ½m|v⁺ − v|² ≤ F·Δx (the
  // implicit damping and friction and the symplectic update only remove energy). Over a period the
  // force is held, so KE(n) − KE(0) ≤ Σ_k (F_applied,k + F_hand)·Δx_k. Rounding: ~10 operations per
  // substep, 10⁴ substeps, each relative ε of the energy scale S.
  MasterDevice d(LabConfig(0.01, 0.02));
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  d.Enable();
  const Vec3 hand(0.1, -0.2, 0.05);
  double work = 0.0, scale = 0.0;
  for (int n = 0; n < 1000; ++n) {
    const Vec3 x0 = d.true_position();
    d.Step(hand, Vec3(unit(rng), unit(rng), unit(rng)));
    const double dw = (d.applied_force() + hand).dot(d.true_position() - x0);
    work += dw;
    scale += std::abs(dw);
    const double kinetic = 0.5 * 0.045 * d.true_velocity().squaredNorm();
    ASSERT_LE(kinetic, work + 1e-11 * (scale + kinetic)) << "period " << n;
  }
}

TEST(MasterDevice, ReportsQuantisedPositionAndItsDifferenceVelocity) {
  const double delta = 0.055e-3;
  MasterDevice d(LabConfig(0.0, 0.0, delta));
  Vec3 previous = d.position();
  for (int n = 0; n < 200; ++n) {
    d.Step(Vec3(0.01, -0.004, 0.002), Vec3::Zero());
    const Vec3& p = d.position();
    for (int i = 0; i < 3; ++i) {
      const double counts = p[i] / delta;
      EXPECT_NEAR(counts, std::round(counts), 1e-9) << "whole counts";
      // Rounding to the nearest count: |p − x| ≤ Δ/2 (plus the rounding of the product Δ·k).
      EXPECT_LE(std::abs(p[i] - d.true_position()[i]), delta / 2 * (1 + 1e-12));
    }
    EXPECT_EQ(d.velocity(), Vec3((p - previous) / 1e-3));
    previous = p;
  }
  EXPECT_GT(d.position().norm(), 0.0);
}

TEST(MasterDevice, OrientationFollowsTheHandAndMakesThePose) {
  MasterDevice d(Touch());
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -1.0).normalized()));
  d.SetHandOrientation(Eigen::Quaterniond(2.0 * q.coeffs()));  // normalised
  EXPECT_NEAR(d.orientation().angularDistance(q), 0.0, 1e-12);
  const Pose X = d.pose();
  EXPECT_TRUE(X.linear().isApprox(q.toRotationMatrix(), 1e-12));
  EXPECT_EQ(X.translation(), d.position());
}

TEST(MasterDevice, WorkspaceStopHoldsTheHandleAndIsReported) {
  MasterDeviceConfig c = Touch();
  MasterDevice d(c);
  // Disabled device, the hand pushes 1 N outward: the handle crosses 75 mm in < 0.1 s, the stop
  // (ζ = 5/(2√(5000·0.045)) ≈ 0.17, decay time 1/(ζω) ≈ 18 ms) settles long before 1 s. At rest the
  // stop balances the hand within Coulomb friction: |1 N − k_s·d| ≤ f_c.
  for (int n = 0; n < 1000; ++n) d.Step(Vec3(1.0, 0.0, 0.0), Vec3::Zero());
  EXPECT_TRUE(d.beyond_workspace());
  const double k = c.stop_stiffness_N_per_m, fc = c.profile.coulomb_friction_N;
  EXPECT_GE(d.workspace_excess_m(), (1.0 - fc) / k - 1e-12);
  EXPECT_LE(d.workspace_excess_m(), (1.0 + fc) / k + 1e-12);
  EXPECT_LT(d.stop_force().x(), 0.0);
  EXPECT_EQ(d.fault_count(), 0);  // reported only: workspace_fault is off

  // Released, the handle comes back in (the stop pushes inward only).
  for (int n = 0; n < 200; ++n) d.Step(Vec3::Zero(), Vec3::Zero());
  EXPECT_FALSE(d.beyond_workspace());
}

TEST(MasterDevice, WorkspaceViolationCanBeAFault) {
  MasterDeviceConfig c = Touch();
  c.workspace_fault = true;
  MasterDevice d(c);
  d.Enable();
  int n = 0;
  while (d.state() != DeviceState::kFaulted && n < 1000) {
    d.Step(Vec3(0.0, 1.0, 0.0), Vec3(0.0, 0.5, 0.0));
    ++n;
  }
  EXPECT_EQ(d.last_fault(), DeviceFault::kWorkspace);
  EXPECT_NE(d.fault_message().find("workspace radius"), std::string_view::npos) << d.fault_message();
  d.Step(Vec3::Zero(), Vec3(0.0, 0.5, 0.0));
  EXPECT_EQ(d.applied_force(), Vec3::Zero());  // 0.5 N is within one period's slew
}

// ---------------------------------------------------------------------------------------------
// The virtual wall: F = −K·max(0, x̂) along x, computed from the reading of the period before and
// held over the next (sample-and-hold), the hand pushing the handle into it with a constant force.
//
// Energy bookkeeping (derived from the substep inequality of TheSimulatedHandleCreatesNoEnergy):
// with W = ½m v² − F_h·x and E_port(n) = Σ_k [−F_k·Δx_k + b·Δx_k²/T + f_c·|Δx_k|] (the wall, the
// device damper and its friction as one port, each lower-bounded from Δx_k only: ∫b v² ≥ bΔx²/T by
// Cauchy–Schwarz, ∫f_c|v| ≥ f_c|Δx|),
//     W(n) ≤ W(0) − E_port(n),  and with W ≥ −F_h·x:  x_n ≥ x_0 + E_port(n)/F_h.
// A passive port (E_port ≥ 0) can therefore never let the handle bounce out beyond its start.
// With U(x) = ½K·max(0,x)², convex with U'' ≤ K, and |x̂ − x| ≤ Δ/2:
//     E_port(n) ≥ U(x_n) − U(x_0) + Σ_k [(b/T − K/2)·Δx_k² + (f_c − K·Δ/2)·|Δx_k|],
// so b > K·T/2 and f_c > K·Δ/2 give E_port ≥ −U(x_0) = 0 (the start is outside the wall).

struct WallRun {
  double min_x = 0.0;         // farthest out the handle got (m)
  double min_port_J = 0.0;    // min over n of E_port(n)
  double port_scale_J = 0.0;  // Σ|terms| of E_port: the rounding scale
  bool unsaturated = true;    // the device applied exactly the wall force every period
  double final_speed = 0.0;
  double path_m = 0.0;  // Σ|Δx_k|
};

constexpr double kWallK = 1000.0;     // N/m: K·T/2 = 0.5 N·s/m at T = 1 ms
constexpr double kPush_N = 0.5;       // the hand's push into the wall
constexpr double kStart_m = -0.5e-3;  // at rest, 0.5 mm outside the wall

WallRun RunWall(double b, double fc, double delta, int periods, double push_N = kPush_N) {
  MasterDeviceConfig c = LabConfig(b, fc, delta);
  c.initial_position_m = Vec3(kStart_m, 0.0, 0.0);
  MasterDevice d(c);
  d.Enable();
  PassivityObserver port;  // E = −T·Σ F_port·v̄ with F_port = F − b·v̄ − f_c·v̂
  WallRun run;
  run.min_x = kStart_m;
  const Vec3 hand(push_N, 0.0, 0.0);
  for (int n = 0; n < periods; ++n) {
    const Vec3 wall(-kWallK * std::max(0.0, d.position().x()), 0.0, 0.0);
    const Vec3 x0 = d.true_position();
    d.Step(hand, wall);
    run.unsaturated = run.unsaturated && d.applied_force() == wall;
    const Vec3 dx = d.true_position() - x0;
    const Vec3 v = dx / c.period_s;
    const Vec3 friction = dx.norm() > 0.0 ? Vec3(fc * dx.normalized()) : Vec3::Zero();
    const Vec3 port_force = d.applied_force() - b * v - friction;
    port.Observe(port_force, v);
    run.port_scale_J += c.period_s * (std::abs(d.applied_force().dot(v)) + b * v.squaredNorm() + fc * v.norm());
    run.min_port_J = std::min(run.min_port_J, port.energy_J());
    run.min_x = std::min(run.min_x, d.true_position().x());
    run.path_m += dx.norm();
  }
  run.final_speed = d.true_velocity().norm();
  return run;
}

TEST(VirtualWall, BelowTheColgateBoundTheWallPumpsEnergy) {
  // b = 0.1 N·s/m < K·T/2 = 0.5. The simulated handle (substeps of h = T/10) sees the held force
  // lag by (T − h)/2 on average, an effective damping b − K(T − h)/2 = −0.35 N·s/m. Estimate per
  // bounce: the contact is about half a period of ω = √(K/m) = 149 rad/s and returns the entry
  // energy W times 1 + 0.35·(π/ω)/m ≈ 1.16. Doubling W — bouncing out to 2·|x_0| — takes ~5 bounces
  // of ≤ 48 ms (flight at 2W plus contact), ≤ 0.25 s; 1 s leaves a margin of 4× in time (or a
  // per-bounce gain four times smaller than estimated).
  const WallRun run = RunWall(0.1, 0.0, 0.0, 1000);
  std::printf("wall K = 1000 N/m, b = 0.1 N·s/m (< KT/2): min port energy %.4g J, min x %.4g mm\n", run.min_port_J,
              run.min_x * 1e3);
  ASSERT_TRUE(run.unsaturated);
  EXPECT_LT(run.min_x, 2.0 * kStart_m) << "a passive wall keeps x ≥ x_0";
  // The energy came from the port: x_n ≥ x_0 + E_port(n)/F_h forces E_port below −F_h·|x_0|.
  EXPECT_LT(run.min_port_J, -kPush_N * std::abs(kStart_m));
}

TEST(VirtualWall, AboveTheColgateBoundThereIsNoEnergyGain) {
  // b = 1.0 N·s/m > K·T/2 = 0.5: E_port ≥ 0 exactly (see the comment above the runs); in floating
  // point, to the rounding of ~10³ sums of ~10 operations each: 1e-12 of the port's Σ|terms|.
  const WallRun run = RunWall(1.0, 0.0, 0.0, 2000);
  std::printf("wall K = 1000 N/m, b = 1.0 N·s/m (> KT/2): min port energy %.4g J, min x %.4g mm\n", run.min_port_J,
              run.min_x * 1e3);
  ASSERT_TRUE(run.unsaturated);
  EXPECT_GE(run.min_port_J, -1e-12 * run.port_scale_J);
  EXPECT_GE(run.min_x, kStart_m - 1e-12 * run.port_scale_J / kPush_N);
}

TEST(VirtualWall, QuantisedWallIsPassiveWithEnoughCoulombFriction) {
  // Abbott–Okamura: Δ = 0.1 mm, K = 1000 N/m → K·Δ/2 = 0.05 N; f_c = 0.1 N and b = 1 N·s/m meet
  // both bounds, so E_port ≥ 0 (tolerance as above). The push 0.47 N lies between two force
  // levels (0.4 and 0.5 N): there is no equilibrium without friction.
  const WallRun run = RunWall(1.0, 0.1, 0.1e-3, 3000, 0.47);
  ASSERT_TRUE(run.unsaturated);
  EXPECT_GE(run.min_port_J, -1e-12 * run.port_scale_J);
  EXPECT_GE(run.min_x, kStart_m - 1e-12 * run.port_scale_J / 0.47);
  // The friction bracket bounds the total travel: (f_c − KΔ/2)·Σ|Δx| ≤ W(0) − W(n) − U(x_n)
  //   ≤ F_h·|x_0| + max_x (F_h·x − ½K x²) = F_h·|x_0| + F_h²/(2K).
  const double bound = (0.47 * std::abs(kStart_m) + 0.47 * 0.47 / (2 * kWallK)) / (0.1 - kWallK * 0.1e-3 / 2);
  EXPECT_LE(run.path_m, bound * (1 + 1e-9));
  // Finite travel and stiction (|F_h − K·x̂| ≤ f_c at either level): the handle ends at rest.
  EXPECT_EQ(run.final_speed, 0.0);

  // Without friction (f_c = 0 < K·Δ/2) the net force is never zero (0.47 N is no level), so the
  // handle cannot come to rest: the quantisation mode keeps it moving.
  const WallRun buzz = RunWall(1.0, 0.0, 0.1e-3, 3000, 0.47);
  EXPECT_GT(buzz.final_speed, 0.0);
}

TEST(VirtualWall, SingleSubstepHidesTheSamplingLeak) {
  // Why the device sub-steps: with one symplectic substep per period the closed loop
  // (m/T² + b/T)z² + (K − 2m/T² − b/T)z + m/T² = 0 has |z|² = m/(m + bT) ≤ 1 for any b ≥ 0, so
  // even b = 0 cannot pump energy; the leak the device exists to show would vanish.
  MasterDeviceConfig c = LabConfig(0.0);
  c.substeps = 1;
  c.initial_position_m = Vec3(kStart_m, 0.0, 0.0);
  MasterDevice d(c);
  d.Enable();
  double min_x = kStart_m;
  for (int n = 0; n < 2000; ++n) {
    d.Step(Vec3(kPush_N, 0.0, 0.0), Vec3(-kWallK * std::max(0.0, d.position().x()), 0.0, 0.0));
    min_x = std::min(min_x, d.true_position().x());
  }
  // Marginal (|z| = 1): the bounce height neither grows nor decays beyond the discrete contact's
  // phase error; well short of the 2× growth the sub-stepped device shows in half the time.
  EXPECT_GT(min_x, 1.5 * kStart_m);
}

// ---------------------------------------------------------------------------------------------

TEST(MasterDevice, ChecksAWallAgainstItsOwnBounds) {
  const MasterDevice touch(Touch());
  // The paper's 350 N/m on touch's own damping (0.005 N·s/m: 2b/T = 10 N/m) is not passive...
  const PassivityReport own = touch.CheckWall(350.0);
  EXPECT_FALSE(own.passive);
  EXPECT_EQ(own.limiting, PassivityBound::kSampling);
  EXPECT_NE(own.message.find("touch"), std::string::npos) << own.message;
  EXPECT_NE(own.message.find("350"), std::string::npos) << own.message;
  // ...with 0.2 N·s/m of hand damping in parallel it is: 2(0.205)/T = 410 N/m > 350 and
  // 2f_c/Δ = 2·0.05/0.055e-3 ≈ 1818 N/m > 350.
  const PassivityReport held = touch.CheckWall(350.0, 0.0, 0.2);
  EXPECT_TRUE(held.passive) << held.message;
  // Above the profile's recommended stiffness the message says so.
  EXPECT_NE(touch.CheckWall(500.0).message.find("recommended max 400"), std::string::npos);
  EXPECT_THROW(touch.CheckWall(350.0, 0.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::haptics
