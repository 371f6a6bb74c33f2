#include "sim/teleop/teleop_link.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "haptics/master_device.h"
#include "haptics/passivity_observer.h"
#include "sim/teleop/virtual_operator.h"

namespace hapnav::sim {
namespace {

using haptics::Pose;
using haptics::Vec3;

constexpr double T = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MasterSample AtPosition(const Vec3& p, bool clutch = true) {
  MasterSample m;
  m.p_DH = p;
  m.clutch_engaged = clutch;
  return m;
}

// A master position that encodes its tick, so that the slave target tells which pose it came from.
Vec3 MasterAt(std::int64_t n) { return Vec3(1e-5 * static_cast<double>(n), 0.0, 0.0); }
SlaveSample ForceAt(std::int64_t n) { return SlaveSample{Vec3(0.0, 1e-3 * static_cast<double>(n), 0.0), Vec3::Zero()}; }

TEST(TeleopLink, IdealLinkMapsThePoseAndReturnsTheForceTheSameTick) {
  TeleopLinkConfig c;
  c.mapping.motion_scale = 0.5;
  TeleopLink link(c, Pose::Identity());
  for (std::int64_t n = 0; n < 100; ++n) {
    const TeleopLinkOutput& out = link.Step(AtPosition(MasterAt(n)), ForceAt(n));
    // 0.5·1e-5·n, two roundings: ≤ 1e-18 m here.
    ASSERT_NEAR((out.X_WT_target.translation() - 0.5 * MasterAt(n)).norm(), 0.0, 1e-18) << n;
    ASSERT_EQ(out.force_D, ForceAt(n).force_W) << n;
    ASSERT_EQ(out.force_command_D, out.force_D) << n;  // no controller by default
    ASSERT_EQ(out.pose_age_ticks, 0);
    ASSERT_EQ(out.force_age_ticks, 0);
  }
  EXPECT_EQ(link.tick(), 100);
}

TEST(TeleopLink, LatencyDelaysEachDirectionByItsOwnTicks) {
  TeleopLinkConfig c;
  c.master_to_slave.latency_ticks = 4;
  c.slave_to_master.latency_s = 0.009;  // 9 ticks
  const Pose start = Pose(Eigen::Translation3d(0.1, 0.2, 0.3));
  TeleopLink link(c, start);
  for (std::int64_t n = 0; n < 200; ++n) {
    const TeleopLinkOutput& out = link.Step(AtPosition(MasterAt(n)), ForceAt(n));
    if (n < 4) {
      ASSERT_EQ(out.X_WT_target.matrix(), start.matrix()) << n;  // nothing arrived yet: the start
      ASSERT_EQ(out.pose_age_ticks, n + 1);
    } else {
      ASSERT_NEAR((out.X_WT_target.translation() - start.translation() - MasterAt(n - 4)).norm(), 0.0, 1e-16) << n;
      ASSERT_EQ(out.pose_age_ticks, 4);
    }
    if (n < 9) {
      ASSERT_EQ(out.force_D, Vec3::Zero()) << n;
    } else {
      ASSERT_EQ(out.force_D, ForceAt(n - 9).force_W) << n;
      ASSERT_EQ(out.force_age_ticks, 9);
    }
  }
}

TEST(TeleopLink, ClutchThroughALossyDelayedLinkNeverJumpsTheSlave) {
  // The clutch state travels with the pose: the slave re-anchors on the first engaged pose it
  // receives, whatever was lost or delayed, so the target at a re-anchoring tick equals the target
  // before it bit for bit, and while clutched out it does not move.
  TeleopLinkConfig c;
  c.master_to_slave.latency_ticks = 20;
  c.master_to_slave.jitter_ticks = 5;
  c.master_to_slave.loss_probability = 0.3;
  c.mapping.motion_scale = 0.2;
  TeleopLink link(c, Pose::Identity());
  Pose previous = Pose::Identity();
  std::int64_t reanchors = 0;
  for (std::int64_t n = 0; n < 6000; ++n) {
    // The master sweeps back and forth 40 mm, clutching out on the way back (a ratchet).
    const double phase = std::fmod(static_cast<double>(n), 1000.0) / 1000.0;
    const bool engaged = phase < 0.5;
    const double x = engaged ? 0.04 * phase / 0.5 : 0.04 * (1.0 - phase) / 0.5;
    const TeleopLinkOutput& out = link.Step(AtPosition(Vec3(x, 0, 0), engaged), SlaveSample{});
    if (link.mapping().reanchor_count() > reanchors || !link.mapping().engaged()) {
      ASSERT_EQ(out.X_WT_target.matrix(), previous.matrix()) << n;
    }
    reanchors = link.mapping().reanchor_count();
    previous = out.X_WT_target;
  }
  EXPECT_EQ(reanchors, 5);  // six strokes, five re-engagements after the first clutch-out
  // The ratchet adds up to at most 6 strokes × 40 mm × 0.2 = 48 mm: each stroke moves the slave
  // from its first to its last engaged pose delivered (in order, so x only grows within a stroke).
  // At each of its 12 ends a stroke can miss the poses of a loss run and those overtaken by
  // jitter: a run of ≥ 20 losses somewhere in 6000 sends has probability ≤ 6000·0.3²⁰ ≈ 2e-7 (and
  // the run is seeded), so ≤ 12 × (20 + 5) ticks of 80 µm/tick master motion, × 0.2: ≤ 4.8 mm.
  EXPECT_LE(previous.translation().x(), 6 * 0.04 * 0.2 + 1e-12);
  EXPECT_GE(previous.translation().x(), 6 * 0.04 * 0.2 - 12 * 25 * 8e-5 * 0.2);
}

TEST(TeleopLink, SlavePortEnergyPairsTheHeldForceWithTheNextPeriodsVelocity) {
  TeleopLink link({}, Pose::Identity());
  double expected = 0.0;
  Vec3 held = Vec3::Zero();
  for (int n = 0; n < 500; ++n) {
    const Vec3 force(std::sin(0.01 * n), 0.5, -std::cos(0.02 * n));
    const Vec3 velocity(0.01 * std::cos(0.03 * n), -0.02, 0.005 * n * 1e-2);
    expected += -T * held.dot(velocity);
    link.Step(MasterSample{}, SlaveSample{force, velocity});
    held = force;
  }
  EXPECT_NEAR(link.slave_energy_J(), expected, 1e-15);  // the same sums in the same order
  EXPECT_NE(expected, 0.0);
  link.Step(MasterSample{}, SlaveSample{Vec3(kNaN, 0, 0), Vec3::Zero()});
  EXPECT_EQ(link.bad_slave_samples(), 1);
  EXPECT_EQ(link.output().force_D, Vec3::Zero());  // sent as zero
}

// The closed loop of docs/device.md with a delayed channel in it: a lab device (touch's 45 g and
// b = 5 mN·s/m, no Coulomb friction, an ideal encoder, limits out of the way) with the operator's
// hand mass on it (0.1 kg, WithHandMass: m = 0.145 kg), the hand pushing 0.5 N from 0.5 mm outside
// a stiff wall (K = 1000 N/m) that lives on the slave side behind 5 ticks of latency each way; the
// slave tool sits at its target. The observer reads the device's applied force and mean velocity
// (exact: Δ = 0), so E_m is the energy the channel + slave have absorbed.
//
// Without the controller: a delayed spring's force lags the motion, so it returns more energy on
// release than it took on compression and E_m goes negative — far beyond F_h·|x_0| = 0.25 mJ, the
// energy the hand put in on the approach.
//
// With the controller, its damping bounded by α_max = m/T (the deadbeat damping: an explicit
// sampled damper α on a mass m maps v → (1 − αT/m)·v, unstable beyond 2m/T; Hannaford & Ryu's
// unbounded α = −E*/(T|v|²) grows without limit as v → 0 and then diverges), per period n:
//  (a) when α(n) < α_max and |v(n)| ≥ 1 nm/s, the predicted energy P(n) = E(n) − T·F'(n)·v(n) ≥ 0;
//      when clamped, P(n) < 0 is the deficit the clamp left, made up in later periods;
//  (b) the device applies F'(n) exactly (unsaturated), so E(n+1) = P(n) − T·F'(n)·(v(n+1) − v(n))
//      ≥ min(0, P(n)) − T·|F'(n)|·|v(n+1) − v(n)|;
// hence min E ≥ min(0, min P) − max dip: the observed energy stays non-negative but for one
// period's velocity change and the clamp's deficit, each corrected in the periods after. Both are
// measured in the run. Their size: the mean velocity changes by at most 2T·(|F'| + F_h)/m between
// periods, so a dip is ≤ 2T²·|F'|·(|F'| + F_h)/m ≈ 1.4e-4 J for a wall force of ~3 N (3 mm of
// penetration) — below F_h·|x_0| = 2.5e-4 J, the line the uncontrolled loop crosses; so the claim
// "min E > −F_h·|x_0| with the controller, < −F_h·|x_0| without" separates the two (as the
// undelayed loop of haptics/passivity_observer_test.cc does).
// Rounding: the sums are of terms T·|F·v|, so 1e-12 of their total bounds it.
struct DelayedWallRun {
  double min_energy = 0.0;
  double worst_dip_bound = 0.0;      // max_n T·|F'(n)|·|v(n+1) − v(n)|
  double worst_clamp_deficit = 0.0;  // max_n −min(0, P(n)) over clamped periods
  double scale = 0.0;                // Σ T·|F'·v|
  int clamped_periods = 0;
  bool predicted_ok = true;  // (a) every unclamped period
  bool dips_bounded = true;  // (b) every period
  bool unsaturated = true;   // the device applied exactly what it was sent
};

DelayedWallRun RunDelayedWall(bool controller) {
  haptics::MasterDeviceConfig d;
  d.profile.name = "lab";
  d.profile.max_force_N = 1e6;
  d.profile.force_rate_limit_N_per_s = 1e12;
  d.profile.workspace_radius_m = 1.0;
  d.profile.coulomb_friction_N = 0.0;
  d.profile.encoder_resolution_m = 0.0;
  d.enable_ramp_s = 0.0;
  const double x0 = -0.5e-3, push = 0.5, K = 1000.0;
  d.initial_position_m = Vec3(x0, 0, 0);
  d = WithHandMass(d, HandImpedance{});  // + 0.1 kg
  haptics::MasterDevice device(d);
  device.Enable();

  TeleopLinkConfig c;
  c.master_to_slave.latency_ticks = 5;
  c.slave_to_master.latency_ticks = 5;
  c.passivity.controller_enabled = controller;
  c.passivity.max_damping_N_s_per_m = d.profile.handle_mass_kg / T;
  TeleopLink link(c, Pose::Identity());  // the device centre maps to the world origin: the wall at x = 0

  DelayedWallRun r;
  Vec3 slave_force = Vec3::Zero();
  Vec3 slave_velocity = Vec3::Zero();
  Vec3 slave_position = Vec3::Zero();
  for (int n = 0; n < 3000; ++n) {
    const Vec3 v = device.velocity();
    const TeleopLinkOutput& out = link.Step(MasterSample::FromDevice(device), SlaveSample{slave_force, slave_velocity});
    r.min_energy = std::min(r.min_energy, link.master_energy_J());  // E(n), the period just ended included
    const Vec3 F = out.force_command_D;
    const double predicted = link.master_energy_J() - T * F.dot(v);
    r.scale += T * std::abs(F.dot(v)) + T * std::abs(out.force_D.dot(v));
    const double tol = 1e-12 * r.scale;
    const bool clamped = link.observer().alpha_N_s_per_m() == c.passivity.max_damping_N_s_per_m;
    if (controller && clamped) {
      ++r.clamped_periods;
      r.worst_clamp_deficit = std::max(r.worst_clamp_deficit, -predicted);
    }
    if (controller && !clamped && v.norm() >= c.passivity.min_speed_m_per_s && predicted < -tol) r.predicted_ok = false;

    device.Step(Vec3(push, 0, 0), F);
    r.unsaturated = r.unsaturated && device.applied_force() == F;
    const double dip = T * F.norm() * (device.velocity() - v).norm();
    r.worst_dip_bound = std::max(r.worst_dip_bound, dip);
    const double next_energy = link.master_energy_J() - T * device.applied_force().dot(device.velocity());
    if (next_energy < std::min(0.0, predicted) - dip - tol) r.dips_bounded = false;

    // The slave: the tool at the target; the wall's force on it from there, held over the next period.
    const Vec3 p = out.X_WT_target.translation();
    slave_velocity = (p - slave_position) / T;
    slave_position = p;
    slave_force = Vec3(-K * std::max(0.0, p.x()), 0, 0);
  }
  return r;
}

TEST(TeleopLink, PassivityControllerKeepsTheDelayedWallPassive) {
  const double hand_input = 0.5 * 0.5e-3;  // F_h·|x_0|
  const DelayedWallRun with = RunDelayedWall(true);
  ASSERT_TRUE(with.unsaturated);
  EXPECT_TRUE(with.predicted_ok);
  EXPECT_TRUE(with.dips_bounded);
  EXPECT_GE(with.min_energy, -with.worst_clamp_deficit - with.worst_dip_bound - 1e-12 * with.scale);
  EXPECT_GT(with.min_energy, -hand_input);

  const DelayedWallRun without = RunDelayedWall(false);
  std::printf(
      "delayed wall (5 + 5 ticks): min master energy with the controller %.4g J, without %.4g J "
      "(hand input %.4g J)\n",
      with.min_energy, without.min_energy, hand_input);
  ASSERT_TRUE(without.unsaturated);
  EXPECT_TRUE(without.dips_bounded);  // (b) holds without the controller too (P(n) unconstrained)
  EXPECT_LT(without.min_energy, -hand_input);
}

TEST(TeleopLink, ValidateNamesTheBadField) {
  auto expect_field = [](const TeleopLinkConfig& c, const std::string& field) {
    try {
      TeleopLink link(c, Pose::Identity());
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TeleopLinkConfig c;
  c.period_s = 2e-3;
  expect_field(c, "master_to_slave.period_s");
  c = {};
  c.slave_to_master.period_s = 2e-3;
  expect_field(c, "slave_to_master.period_s");
  c = {};
  c.passivity.period_s = 2e-3;
  expect_field(c, "passivity.period_s");
  c = {};
  c.master_to_slave.loss_probability = 2.0;
  expect_field(c, "loss_probability");
  c = {};
  c.mapping.motion_scale = -1.0;
  expect_field(c, "motion_scale");
  c = {};
  c.period_s = kNaN;
  expect_field(c, "period_s");
}

}  // namespace
}  // namespace hapnav::sim
