// The device path allocates nothing: many servo periods of the master device (every fault path
// included), the stabiliser with all its stages, the passivity observer and controller, and the
// scripted device, with the global allocator instrumented.
// The allocation counter replaces the global operator new/delete, so this builds into its own
// executable.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "haptics/force_stabiliser.h"
#include "haptics/master_device.h"
#include "haptics/passivity_observer.h"
#include "haptics/scripted_device.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::haptics {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using test::CountAllocations;

TEST(DevicePathAllocations, TheCounterSeesAnAllocation) {
  // Guards the test itself: without this the zero below could come from a broken counter.
  long seen = 0;
  {
    CountAllocations counter;
    auto* p = new int(7);
    seen = counter.count();
    delete p;
  }
  EXPECT_EQ(seen, 1);
}

TEST(DevicePathAllocations, DeviceStabiliserAndObserverAllocateNothing) {
  for (const DeviceProfile& profile : DeviceProfiles()) {
    MasterDeviceConfig device_config;
    device_config.profile = profile;
    device_config.enable_ramp_s = 0.05;
    device_config.workspace_fault = true;
    MasterDevice device(device_config);
    ForceStabiliserConfig stabiliser_config;
    stabiliser_config.coupling.enabled = true;
    stabiliser_config.low_pass.enabled = true;
    stabiliser_config.rate_limit.enabled = true;
    ForceStabiliser stabiliser(stabiliser_config);
    PassivityObserverConfig observer_config;
    observer_config.controller_enabled = true;
    PassivityObserver observer(observer_config);

    long allocations = 0;
    {
      CountAllocations counter;
      device.Enable();
      for (int n = 0; n < 20000; ++n) {
        const double t = n * 1e-3;
        // A wall 2 cm out along x, a hand pushing into it, its orientation turning.
        const Vec3 wall(-400.0 * std::max(0.0, device.position().x() - 0.02), 0.0, 0.0);
        const Vec3& stabilised = stabiliser.Update(wall, device.position(), device.velocity());
        const Vec3& command = observer.Control(stabilised, device.velocity());
        device.SetHandOrientation(Eigen::Quaterniond(Eigen::AngleAxisd(t, Vec3::UnitZ())));
        const Vec3 hand(0.5 * std::sin(3.0 * t) + 0.3, 0.2 * std::cos(2.0 * t), 0.0);
        switch (n % 1000) {
          case 100:
            device.Step(hand, Vec3(kNaN, 0, 0));
            break;  // fault: non-finite
          case 300:
            device.Step(hand, command, device.time_s() - 1.0);
            break;  // fault: stale stamp
          case 500:
            device.Fault("scripted fault with a long reason text");
            break;  // fault: explicit
          case 600:
            device.Step(Vec3(kNaN, 0, 0), command);
            break;  // fault: hand input
          case 700:
            stabiliser.Update(Vec3(kNaN, 0, 0), device.position(), device.velocity());
            break;
          case 800:
            device.Disable();
            break;
          default:
            if (n % 7 == 0) {
              device.StepWithoutCommand(hand);
            } else {
              device.Step(hand, command);
            }
        }
        if (n % 1000 > 100 && n % 1000 < 110) device.Enable();
        if (n % 1000 == 900) device.Enable();
        observer.Observe(device.applied_force(), device.velocity());
        if (!device.applied_force().allFinite()) ADD_FAILURE() << "non-finite force";
      }
      // Push the handle through the workspace wall: the workspace fault.
      device.Enable();
      for (int n = 0; n < 2000; ++n) device.Step(Vec3(5.0, 0.0, 0.0), Vec3::Zero());
      (void)device.fault_message();
      (void)ToString(device.last_fault());
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << profile.name;
    EXPECT_GE(device.fault_count(), 4) << profile.name;
  }
}

TEST(DevicePathAllocations, ScriptedDeviceAllocatesNothing) {
  std::vector<ScriptKey> keys(3);
  keys[1].t_s = 0.5;
  keys[1].p_DH = Vec3(0.01, 0.0, 0.0);
  keys[1].q_DH = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Vec3::UnitY()));
  keys[2].t_s = 1.0;
  ScriptedDevice device(keys);
  long allocations = 0;
  {
    CountAllocations counter;
    for (int n = 0; n < 3000; ++n) device.Step(Vec3::Zero(), n % 100 == 0 ? Vec3(kNaN, 0, 0) : Vec3(0.1, 0, 0));
    device.Reset();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace hapnav::haptics
