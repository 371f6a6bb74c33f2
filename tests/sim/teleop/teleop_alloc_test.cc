// The closed loop's sim-side 1 kHz path allocates nothing (docs/design.md §10): 60 s of the teleoperation
// channel carrying force and pose messages (latency, jitter, loss), and 60 s of the whole loop —
// virtual operator, master device, teleoperation link with the passivity controller, a slave-side
// wall — with the global allocator instrumented.
//
// The allocation counter replaces the global operator new/delete, so this builds into its own
// executable.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "haptics/master_device.h"
#include "sim/teleop/teleop_channel.h"
#include "sim/teleop/teleop_link.h"
#include "sim/teleop/virtual_operator.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSixtySeconds = 60000;  // ticks at 1 kHz

using test::CountAllocations;

TEST(TeleopAllocations, TheCounterSeesAnAllocation) {
  // Guards the test itself: without this the zeros below could come from a broken counter.
  long seen = 0;
  {
    CountAllocations counter;
    auto* p = new int(7);
    seen = counter.count();
    delete p;
  }
  EXPECT_EQ(seen, 1);
}

TEST(TeleopAllocations, ChannelCarriesSixtySecondsOfMessagesWithoutAllocating) {
  TeleopChannelConfig c;
  c.latency_ticks = 20;
  c.jitter_ticks = 5;
  c.loss_probability = 0.05;
  c.seed = 9;
  ForceChannel forces(c);
  PoseChannel poses(c);
  double checksum = 0.0;
  long allocations = 0;
  {
    CountAllocations counter;
    for (std::int64_t n = 0; n < kSixtySeconds; ++n) {
      const double t = static_cast<double>(n) * 1e-3;
      forces.Send(n, ForceMessage{Vec3(std::sin(t), std::cos(t), 0.1)});
      PoseMessage pose;
      pose.p_DH = Vec3(0.01 * std::sin(t), 0.0, 0.0);
      pose.clutch_engaged = (n / 3000) % 2 == 0;
      poses.Send(n, pose);
      if (n % 1000 == 17) forces.Send(n, ForceMessage{});  // refused: a second send in the tick
      if (n % 7 != 3) checksum += forces.Receive(n).force_W.x() + poses.Receive(n).p_DH.x();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_GT(forces.stats().delivered, 0);
  EXPECT_GT(forces.stats().lost, 0);
  EXPECT_GT(forces.stats().dropped, 0);
  EXPECT_EQ(forces.stats().rejected, kSixtySeconds / 1000);
}

TEST(TeleopAllocations, ClosedLoopStepsAllocateNothing) {
  // The operator reaches back and forth toward a wall 10 mm out along x on the slave side (1:2
  // scale), behind a delayed, jittery, lossy link with the passivity controller; the clutch cycles;
  // some inputs are non-finite (the fault paths).
  VirtualOperatorConfig oc;
  oc.targets = {PathTarget{Vec3(0.03, 0, 0), 0.0, 0.2}, PathTarget{Vec3(0.0, 0.01, 0), 0.0, 0.2},
                PathTarget{Vec3(0.03, 0, 0), 0.0, 0.2}, PathTarget{Vec3::Zero(), 0.0, 0.0}};
  VirtualOperator op(oc);
  haptics::MasterDeviceConfig dc = WithHandMass(haptics::MasterDeviceConfig{}, oc.params.hand);
  haptics::MasterDevice device(dc);
  TeleopLinkConfig lc;
  lc.master_to_slave.latency_ticks = 10;
  lc.master_to_slave.jitter_ticks = 3;
  lc.master_to_slave.loss_probability = 0.02;
  lc.slave_to_master.latency_ticks = 10;
  lc.slave_to_master.loss_probability = 0.02;
  lc.mapping.motion_scale = 0.5;
  lc.passivity.controller_enabled = true;
  lc.passivity.max_damping_N_s_per_m = dc.profile.handle_mass_kg / 1e-3;
  TeleopLink link(lc, haptics::Pose::Identity());

  Vec3 slave_force = Vec3::Zero(), slave_velocity = Vec3::Zero(), slave_position = Vec3::Zero();
  long allocations = 0;
  {
    CountAllocations counter;
    device.Enable();
    for (int n = 0; n < kSixtySeconds; ++n) {
      const bool clutch = (n / 5000) % 4 != 3;
      const Vec3 felt = n % 9000 == 500 ? Vec3(kNaN, 0, 0) : device.applied_force();
      const Vec3& hand = op.Step(device.true_position(), device.true_velocity(), felt);
      SlaveSample slave{slave_force, slave_velocity};
      if (n % 10000 == 1234) slave.force_W.x() = kNaN;
      const TeleopLinkOutput& out = link.Step(MasterSample::FromDevice(device, clutch), slave);
      device.Step(hand, out.force_command_D);
      const Vec3 p = out.X_WT_target.translation();
      slave_velocity = (p - slave_position) / 1e-3;
      slave_position = p;
      slave_force = Vec3(-350.0 * std::max(0.0, p.x() - 0.01), 0, 0);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(op.bad_inputs(), 0);
  EXPECT_GT(link.bad_slave_samples(), 0);
  EXPECT_GT(link.mapping().reanchor_count(), 0);
  EXPECT_TRUE(device.true_position().allFinite());
}

}  // namespace
}  // namespace hapnav::sim
