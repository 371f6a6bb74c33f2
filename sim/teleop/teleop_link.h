#pragma once
// The teleoperation link (docs/design.md §2, one tick): two channels (sim/teleop/teleop_channel.h) — master →
// slave the handle pose with the clutch state, slave → master the world force — the motion and
// force mapping (sim/teleop/teleop_mapping.h), the energy exchanged at each port, and optionally the
// passivity observer/controller of Hannaford & Ryu (2002) on the master side
// (haptics/passivity_observer.h).
//
// One Step per tick n (noexcept, no allocation), called after the device's Step of period n − 1:
//  1. master port: the observer adds period n − 1, E_m += −T · F_applied · v (the device's
//     applied force and mean velocity over that period);
//  2. slave port: E_s += −T · F_W(n − 1) · v_WT(n − 1 → n) (the force given at the last Step,
//     held over the period, with the tool's mean velocity over it given now);
//  3. the master sends its pose and clutch state, the slave its force, both stamped n;
//  4. the slave receives a pose → mapping → slave target X_WT;
//  5. the master receives a force → F_D = k · R_WDᵀ · F_W (zero while clutched out) → passivity
//     controller (if enabled) → the force command for the device's period n.
// The caller then steps the device with the command (a fresh command: the master-side controller
// computed it this tick; the age of the slave data it rests on is force_age_ticks) and drives the
// slave toward the target, and passes the slave's new force and velocity to the next Step.
//
// Energy (the observer's sign convention, haptics/passivity_observer.h): E is the energy the
// port has absorbed — at the master, E_m ≥ 0 means everything behind the device (channel, mapping,
// slave) has been passive so far; at the slave, E_s is what the slave's environment (the force
// field) has absorbed from the tool's motion. With an ideal channel and k/s = 1 the two agree up
// to the loop's one-tick hold; delay makes E_m fall below (k/s)·E_s by the energy the channel
// generates (sim/teleop/teleop_mapping.h for the k/s factor).

#include <cstdint>

#include <Eigen/Geometry>

#include "haptics/geometry_types.h"
#include "haptics/master_device.h"
#include "haptics/passivity_observer.h"
#include "sim/teleop/teleop_channel.h"
#include "sim/teleop/teleop_mapping.h"

namespace hapnav::sim {

struct TeleopLinkConfig {
  double period_s = 1e-3;                          ///< T; every part's period must equal it
  TeleopChannelConfig master_to_slave;             ///< carries PoseMessage
  TeleopChannelConfig slave_to_master{.seed = 1};  ///< carries ForceMessage (another seed: independent losses)
  TeleopMappingConfig mapping;
  /// The master-side observer (always on: it logs E_m) and controller (controller_enabled, off
  /// by default). With the controller on, bound its damping: set max_damping_N_s_per_m to about
  /// m/T, m the handle's mass with the hand on it (the deadbeat damping). Hannaford & Ryu's
  /// unbounded α = −E*/(T|v|²) grows without limit as v → 0, and an explicit sampled damper on a
  /// mass m is unstable beyond 2m/T: behind a delayed channel the unbounded controller diverges.
  haptics::PassivityObserverConfig passivity;

  /// Throws std::invalid_argument naming the field: each part's own Validate (its message names
  /// the part), period finite and > 0, and master_to_slave.period_s, slave_to_master.period_s,
  /// passivity.period_s equal to period_s.
  void Validate() const;
};

/// The master side's readings at the start of tick n (right after the device's Step of period
/// n − 1), in the device frame D, SI.
struct MasterSample {
  haptics::Vec3 p_DH = haptics::Vec3::Zero();                ///< handle position (m)
  Eigen::Quaterniond q_DH = Eigen::Quaterniond::Identity();  ///< handle orientation
  haptics::Vec3 velocity_D = haptics::Vec3::Zero();          ///< mean handle velocity over period n − 1 (m/s)
  haptics::Vec3 applied_force_D = haptics::Vec3::Zero();     ///< force the device applied over period n − 1 (N)
  bool clutch_engaged = true;                                ///< the clutch pedal now

  /// position(), orientation(), velocity() and applied_force() of `device`.
  static MasterSample FromDevice(const haptics::HapticDevice& device, bool clutch_engaged = true) noexcept;
};

/// The slave side's readings at tick n, in the world frame W, SI.
struct SlaveSample {
  haptics::Vec3 force_W = haptics::Vec3::Zero();          ///< force on the tool computed now (N), held over period n
  haptics::Vec3 tool_velocity_W = haptics::Vec3::Zero();  ///< mean tool velocity over period n − 1 (m/s)
};

/// What one Step produces.
struct TeleopLinkOutput {
  haptics::Pose X_WT_target = haptics::Pose::Identity();  ///< slave tool target (W)
  haptics::Vec3 force_D = haptics::Vec3::Zero();          ///< mapped force before the passivity controller (N, D)
  haptics::Vec3 force_command_D = haptics::Vec3::Zero();  ///< the force to command for period n (N, D)
  std::int64_t pose_age_ticks = 0;   ///< n − send tick of the pose behind the target (n + 1 before any delivery)
  std::int64_t force_age_ticks = 0;  ///< n − send tick of the force behind the command (n + 1 before any delivery)
};

/// Channels + mapping + master-side passivity control, stepped once per tick.
class TeleopLink {
 public:
  /// Validates the config (throws std::invalid_argument) and builds the parts; the slave starts
  /// at X_WT_initial (throws std::invalid_argument as TeleopMapping does). Until the first pose
  /// arrives the target is X_WT_initial; until the first force arrives the force is zero.
  TeleopLink(const TeleopLinkConfig& config, const haptics::Pose& X_WT_initial);

  /// One tick (see the file comment). Non-finite inputs: a non-finite handle pose is not mapped
  /// (the target holds, TeleopMapping::bad_inputs); a non-finite slave force is sent as zero and
  /// a non-finite slave velocity leaves E_s unchanged (both counted once per Step in
  /// bad_slave_samples()); a non-finite observer input leaves E_m unchanged and a non-finite
  /// velocity makes the command zero (observer().fault_count()).
  const TeleopLinkOutput& Step(const MasterSample& master, const SlaveSample& slave) noexcept;

  /// TeleopMapping::SetScales, between two Steps (same preconditions); config() follows.
  void SetScales(double motion_scale, double force_scale) noexcept {
    mapping_.SetScales(motion_scale, force_scale);
    config_.mapping.motion_scale = motion_scale;
    config_.mapping.force_scale = force_scale;
  }

  /// Both channels' latency L from the next Step on (TeleopChannel::SetLatency: up a tick per
  /// tick, down a tick every other tick, toward `ticks`, so the target and the force hold, or play
  /// at most two ticks of their stream a tick: neither jumps). False (nothing changes) unless both channels take it: 0 ≤ ticks ≤ each one's
  /// max_latency_ticks (or its configured L).
  bool SetLatency(int ticks) noexcept {
    if (ticks < 0 || ticks > pose_channel_.max_latency_ticks() || ticks > force_channel_.max_latency_ticks()) {
      return false;
    }
    return pose_channel_.SetLatency(ticks) && force_channel_.SetLatency(ticks);
  }
  /// The passivity controller on or off from the next Step on, ramped in or out over
  /// `ramp_periods` (haptics::PassivityObserver::SetController); config() follows.
  void SetPassivityController(bool enabled, int ramp_periods) noexcept {
    observer_.SetController(enabled, ramp_periods);
    config_.passivity.controller_enabled = enabled;
  }
  /// The passivity controller's damping bound α_max (haptics::PassivityObserver::SetMaxDamping).
  void SetPassivityMaxDamping(double max_damping_N_s_per_m) noexcept {
    observer_.SetMaxDamping(max_damping_N_s_per_m);
    config_.passivity.max_damping_N_s_per_m = observer_.config().max_damping_N_s_per_m;
  }

  const TeleopLinkOutput& output() const noexcept { return output_; }
  std::int64_t tick() const noexcept { return tick_; }  ///< ticks stepped so far (the next Step is tick n = tick())
  double master_energy_J() const noexcept { return observer_.energy_J(); }  ///< E_m (J)
  double slave_energy_J() const noexcept { return slave_energy_J_; }        ///< E_s (J)
  double min_master_energy_J() const noexcept { return observer_.min_energy_J(); }
  std::int64_t bad_slave_samples() const noexcept { return bad_slave_samples_; }

  const PoseChannel& master_to_slave() const noexcept { return pose_channel_; }
  const ForceChannel& slave_to_master() const noexcept { return force_channel_; }
  const TeleopMapping& mapping() const noexcept { return mapping_; }
  const haptics::PassivityObserver& observer() const noexcept { return observer_; }
  const TeleopLinkConfig& config() const noexcept { return config_; }

 private:
  TeleopLinkConfig config_;
  PoseChannel pose_channel_;
  ForceChannel force_channel_;
  TeleopMapping mapping_;
  haptics::PassivityObserver observer_;
  TeleopLinkOutput output_;
  std::int64_t tick_ = 0;
  haptics::Vec3 previous_slave_force_W_ = haptics::Vec3::Zero();
  double slave_energy_J_ = 0.0;
  std::int64_t bad_slave_samples_ = 0;
};

}  // namespace hapnav::sim
