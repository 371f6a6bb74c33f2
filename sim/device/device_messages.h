#pragma once
// The network device bridge's message contract (docs/device.md "The network device bridge"): one
// UDP datagram is one small JSON object, CRTK names (Collaborative Robotics Toolkit,
// crtk.readthedocs.io). All SI; poses and velocities in the device frame D (origin at the centre
// of the workspace sphere), forces on the handle in D.
//
// From the device (DeviceStateMessage), at the device's servo rate (1 kHz):
//   {"seq":N,"t":S,"measured_cp":{"position":[x,y,z],"orientation":[qx,qy,qz,qw]},
//    "measured_cv":[vx,vy,vz],"buttons":{"clutch":B,"coag":B}}
// To the device (DeviceCommandMessage), once per bridge period while it knows the device:
//   {"seq":N,"t":S,"answers":K,"answers_t":S,"servo_cf":{"force":[fx,fy,fz],"torque":[0,0,0]},
//    "operating_state":"ENABLED","gain":G}
// The quaternion is in ROS order (x, y, z, w, as geometry_msgs/Pose). Field order is free,
// whitespace allowed, every field required, nothing else accepted (message_parser.h).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Geometry>

#include "haptics/geometry_types.h"

namespace hapnav::sim {

/// The longest datagram either side sends or accepts, bytes. A state message is about 200 bytes.
inline constexpr std::size_t kMaxDatagramBytes = 1024;

/// The largest sequence number: JSON readers that hold numbers as doubles (Python's, JavaScript's)
/// keep integers exact up to 2^53.
inline constexpr std::uint64_t kMaxSequence = std::uint64_t{1} << 53;

/// The bridge's operating state, sent with every command (CRTK operating_state, with the
/// watchdog's ramp as a state of its own).
enum class BridgeState {
  kDisabled,  ///< no valid state from the device yet: no force
  kEnabled,   ///< valid states arrive: the force is rendered (its gain rising to 1 after enabling)
  kRamping,   ///< no valid state for the watchdog's timeout: the force ramps linearly to zero
  kFault,     ///< the ramp is done: zero force until valid states arrive again
};

/// "DISABLED", "ENABLED", "RAMPING", "FAULT".
std::string_view ToString(BridgeState state) noexcept;

/// One sample of the master device: measured_cp, measured_cv and the buttons.
struct DeviceStateMessage {
  std::uint64_t seq = 0;  ///< increases by ≥ 1 per datagram; ≤ kMaxSequence
  double t_s = 0.0;       ///< the device's send time on its own clock, s (echoed back as answers_t)
  haptics::Vec3 p_DH_m = haptics::Vec3::Zero();              ///< measured_cp.position (m, D)
  Eigen::Quaterniond q_DH = Eigen::Quaterniond::Identity();  ///< measured_cp.orientation R_DH (unit)
  haptics::Vec3 v_DH_m_per_s = haptics::Vec3::Zero();        ///< measured_cv, linear (m/s, D)
  bool clutch = false;  ///< buttons.clutch: pressed = the master is disengaged from the slave
  bool coag = false;    ///< buttons.coag: the coagulation pedal (recorded, no effect on the slave)
};

/// One command to the master device: servo_cf and operating_state.
struct DeviceCommandMessage {
  std::uint64_t seq = 0;                          ///< the bridge's own counter, +1 per datagram
  double t_s = 0.0;                               ///< the bridge's send time since it started, s
  std::uint64_t answers = 0;                      ///< seq of the newest valid state the bridge had taken
  double answers_t_s = 0.0;                       ///< that state's t, echoed (round trip = now − answers_t)
  haptics::Vec3 force_N = haptics::Vec3::Zero();  ///< servo_cf.force (N, D); the torque is sent as zero
  BridgeState operating_state = BridgeState::kDisabled;
  double gain = 0.0;  ///< the watchdog's gain in [0, 1] the force was multiplied by
};

/// Writes `message` as its JSON object (numbers in the shortest form that reads back to the same
/// double) into `buffer`. Returns the bytes written, or 0 when it does not fit. No allocation.
std::size_t EncodeDeviceState(const DeviceStateMessage& message, std::span<char> buffer) noexcept;
std::size_t EncodeDeviceCommand(const DeviceCommandMessage& message, std::span<char> buffer) noexcept;

}  // namespace hapnav::sim
