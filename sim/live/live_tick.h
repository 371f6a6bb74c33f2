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
  /// The device profile this tick (index into haptics::DeviceProfiles(); −1: LiveConfig's own)
  /// and its max_force_N, the bound on sent_force_N, N.
  int profile = -1;
  double max_force_N = 0.0;
  int latency_ticks = 0;          ///< the channels' one-way latency L of this tick's packets, ticks
  int latency_target_ticks = 0;   ///< the latency L is moving to (LiveSession::RequestLatency), ticks
  bool passivity = false;         ///< the passivity controller asked on
  double passivity_weight = 0.0;  ///< its weight, in [0, 1] (ramping in or out)
  double passivity_alpha = 0.0;   ///< its damping this tick, N·s/m
};

/// The support model's satellites at one tick, for the live window's 3D view (LiveSession::
/// TakeSatellites): their positions and penetrations x_i (haptics::SatelliteState), every
/// `stride`-th of the model's satellites when it has more than the capacity. The vectors are
/// sized once (LiveSession::MakeSatellites); `count` of them are filled.
struct LiveSatellites {
  std::int64_t tick = 0;   ///< the tick k they were read at
  double t_s = 0.0;        ///< its time, s (TickRecord::t_s)
  std::size_t model = 0;   ///< the support model then (index into LiveSession::models())
  std::size_t count = 0;   ///< satellites filled; 0 for a model without satellites (continuous_aura)
  std::size_t stride = 1;  ///< every stride-th satellite of the model's, from the first
  /// The penetration drawn fully red, m: the model's aura δ (x_i = δ: the tool's surface at the
  /// region's margin), or LiveSession::kShellFullPenetration_m for a point shell (no aura).
  double full_m = 0.0;
  std::vector<haptics::Vec3> p_W;     ///< positions, world, m (capacity entries, count valid)
  std::vector<double> penetration_m;  ///< x_i ≥ 0, m (capacity entries, count valid)
};

struct LiveTick {
  TickRecord record;                          ///< as `hapnav run` records a tick (target: the teleop target)
  std::vector<haptics::ForceResult> results;  ///< one per model, RunOutput::models order
  LiveDeviceTick device;
  std::int64_t model_generation = 0;  ///< which set of force models computed them (0: the scenario's)
};

}  // namespace hapnav::sim
