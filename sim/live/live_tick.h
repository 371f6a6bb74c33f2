#pragma once
// One tick of a live run as the real-time thread hands it to the recording thread
// (sim/live/live_session.h): the run format's record and force results (sim/scenario/scenario_runner.h)
// and what the device did.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "haptics/force_model.h"
#include "sim/device/device_messages.h"
#include "sim/scenario/scenario_runner.h"

namespace hapnav::sim {

/// The device's side of one tick, in D, SI.
struct LiveDeviceTick {
  double wall_s = 0.0;                                       ///< the tick's start on the loop's clock, s from the first
  haptics::Vec3 p_DH_m = haptics::Vec3::Zero();              ///< the handle position the loop used
  Eigen::Quaterniond q_DH = Eigen::Quaterniond::Identity();  ///< its orientation
  haptics::Vec3 v_DH_m_per_s = haptics::Vec3::Zero();        ///< measured_cv
  bool clutch = false, coag = false;                         ///< the buttons
  haptics::Vec3 sent_force_N = haptics::Vec3::Zero();        ///< servo_cf.force sent this tick
  double gain = 0.0;                                         ///< the watchdog's gain
  BridgeState state = BridgeState::kDisabled;                ///< the operating state sent
  std::uint64_t answers = 0;                                 ///< the newest accepted state's seq
  double state_age_s = 0.0;                                  ///< its age at the Step, s (+∞ before any)
  std::int64_t refused = 0;                                  ///< datagrams refused so far
  double late_s = 0.0;                                       ///< the tick's start after its deadline, s
};

struct LiveTick {
  TickRecord record;                          ///< as `hapnav run` records a tick (target: the teleop target)
  std::vector<haptics::ForceResult> results;  ///< one per model, RunOutput::models order
  LiveDeviceTick device;
};

}  // namespace hapnav::sim
