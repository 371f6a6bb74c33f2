#pragma once
// The simulated master device (docs/design.md §6): a PHANToM-class handle with 3-DoF force and 6-DoF
// pose on a fixed-period servo (1 kHz by default), and the small interface that it shares with the
// scripted device of the tests (haptics/scripted_device.h).
//
// Frames: D is the device's base frame, its origin at the centre of the workspace sphere; H is the
// handle (stylus) frame. p_DH is the handle position, R_DH its orientation; forces are in D, on the
// handle.

#include <array>
#include <cstdint>
#include <string_view>

#include <Eigen/Geometry>

#include "haptics/device_profile.h"
#include "haptics/geometry_types.h"
#include "haptics/passivity_bounds.h"

namespace hapnav::haptics {

/// What the 1 kHz loop reads from and sends to a device. One Step() is one servo period; the
/// readings are those at the end of the last Step (at time_s()). noexcept, no allocation.
class HapticDevice {
 public:
  virtual ~HapticDevice() = default;

  /// One servo period: the hand pushes the handle with `hand_force_N` and the loop asks the device
  /// for `commanded_force_N` (both in D, N, held over the period).
  virtual void Step(const Vec3& hand_force_N, const Vec3& commanded_force_N) noexcept = 0;

  virtual const Vec3& position() const noexcept = 0;                   ///< p_DH as reported (m)
  virtual const Vec3& velocity() const noexcept = 0;                   ///< as reported (m/s, in D)
  virtual const Eigen::Quaterniond& orientation() const noexcept = 0;  ///< R_DH (unit)
  virtual const Vec3& applied_force() const noexcept = 0;  ///< force on the handle over the last Step (N, in D)
  virtual double time_s() const noexcept = 0;              ///< time of the readings
  virtual double period_s() const noexcept = 0;            ///< T

  /// X_DH from orientation() and position().
  Pose pose() const noexcept {
    Pose X = Pose::Identity();
    X.linear() = orientation().toRotationMatrix();
    X.translation() = position();
    return X;
  }
};

/// The device's state machine. Disabled → Enable() → Ramping → (ramp done) → Enabled;
/// any fault → Faulted (latched) until Enable() again; Disable() from any state.
enum class DeviceState { kDisabled, kRamping, kEnabled, kFaulted };

/// Why the device last went to Faulted.
enum class DeviceFault {
  kNone,
  kNonFiniteCommand,  ///< a commanded force or its time stamp was NaN or ±∞
  kStaleCommand,      ///< the held force command is older than command_timeout_s (or stamped in the future)
  kBadHandInput,      ///< hand force non-finite or beyond max_hand_force_N, or a bad hand orientation
  kWorkspace,         ///< the handle left the workspace sphere (only with workspace_fault)
  kExternal,          ///< Fault() was called
};

std::string_view ToString(DeviceState state);
std::string_view ToString(DeviceFault fault);

struct MasterDeviceConfig {
  DeviceProfile profile = FindDeviceProfile("touch");
  double period_s = 1e-3;  ///< T, the servo period (the force is held over it)
  /// Physics substeps per period. The handle moves continuously while the force is held; one
  /// substep per period would hide the sample-and-hold energy leak of Colgate–Schenkel (the
  /// symplectic step cancels it), so the default integrates at h = T/10: the simulated handle then
  /// loses about K·(T − h)/2 of damping (first order in ωT) to a sampled wall of stiffness K, a
  /// real device's K·T/2 to within h (docs/device.md).
  int substeps = 10;
  double enable_ramp_s = 0.1;  ///< Enable(): force gain 0 → 1 linearly over this time (0: at once)
  /// A held command older than this faults the device (Step with a stamp, StepWithoutCommand).
  double command_timeout_s = 0.01;
  bool workspace_fault = false;  ///< leaving the workspace sphere is a fault (else only reported)
  /// Mechanical stop beyond the workspace sphere: F = −(k_s·d + b_s·ḋ)·n, pushing inward only,
  /// d the depth beyond the radius, n the outward radial direction. Needs k_s·h² ≤ m and b_s·h ≤ m
  /// (h = T/substeps, m the handle mass) so that the explicit stop force is stable.
  double stop_stiffness_N_per_m = 5000.0;
  double stop_damping_N_s_per_m = 5.0;
  /// A hand force beyond this (N) is a fault of the hand model; the physics uses it clamped.
  double max_hand_force_N = 100.0;
  Vec3 initial_position_m = Vec3::Zero();  ///< p_DH at time 0, inside the workspace sphere

  /// Throws std::invalid_argument naming the field and the value (the profile through
  /// DeviceProfile::Validate): period finite and > 0; substeps in [1, 1000]; ramp, timeout finite and
  /// ≥ 0; stop stiffness finite, > 0 and k_s·h² ≤ m; stop damping finite, ≥ 0 and b_s·h ≤ m; max
  /// hand force finite and > 0; initial position finite and within the workspace radius.
  void Validate() const;
};

/// The simulated master device.
///
/// One Step (period T, noexcept, no allocation):
///  1. Inputs: a non-finite hand force (or one beyond max_hand_force_N) faults kBadHandInput and
///     is replaced by zero (clamped); a non-finite command or stamp faults kNonFiniteCommand and is
///     not accepted; while Ramping/Enabled a held command older than command_timeout_s faults
///     kStaleCommand, and with workspace_fault a handle beyond the workspace radius faults
///     kWorkspace. Faults are detected in every state but Faulted; stale and workspace faults only
///     while Ramping/Enabled (a disabled device expects no commands and renders no force).
///  2. Target force: while Ramping/Enabled, the command saturated to profile.max_force_N (its
///     direction kept) times the ramp gain; zero when Disabled or Faulted.
///  3. Applied force: the target, slewed at profile.force_rate_limit_N_per_s (|ΔF| ≤ R·T per
///     period, the vector norm). So on a fault or Disable the output ramps to zero at the rate
///     limit — within max_force/R (3.3 ms on touch) — and never jumps. Guarantee: |F| ≤ F_max and
///     |ΔF| ≤ R·T (up to rounding), F finite, whatever the inputs.
///  4. Handle dynamics, m·ẍ = F_hand + F_applied + F_stop − b·ẋ − f_c·∂|ẋ|, integrated over
///     `substeps` steps of h = T/substeps, semi-implicitly: viscous damping and Coulomb friction
///     implicit (backward Euler), then x += h·v (symplectic). The Coulomb term is the exact
///     set-valued (stick-slip) law: with v* = (m·v + h·F)/(m + h·b), the handle sticks (v = 0)
///     when |v*| ≤ h·f_c/(m + h·b), else v = v*·(1 − h·f_c/((m + h·b)|v*|)); static = kinetic
///     friction, isotropic, stable for any h.
///  5. Readings: position() is the true position quantised per axis to the encoder resolution
///     (Δ·round(x/Δ)); velocity() the backward difference of quantised positions over T (what a
///     driver computes, unfiltered); orientation() follows the hand kinematically
///     (SetHandOrientation), unquantised. The workspace state is that of the true position.
class MasterDevice final : public HapticDevice {
 public:
  /// Validates the config (throws std::invalid_argument, see MasterDeviceConfig::Validate).
  /// Starts Disabled at rest at config.initial_position_m, orientation identity, time 0.
  explicit MasterDevice(const MasterDeviceConfig& config = {});

  /// Disabled or Faulted → Ramping (gain from 0; Enabled at once for a ramp time of 0), with no
  /// command held (zero, stamped now: the timeout counts from here). No-op when already
  /// Ramping or Enabled.
  void Enable() noexcept;
  /// Any state → Disabled; the output slews to zero. Keeps the last fault's record.
  void Disable() noexcept;
  /// Explicit fault (kExternal) with `reason` as its text (truncated to the message buffer).
  /// No-op when already Faulted.
  void Fault(std::string_view reason = "external fault") noexcept;

  /// The hand's orientation of the handle, R_DH, for the next readings (normalised). A
  /// non-finite or (near) zero quaternion faults kBadHandInput and keeps the last orientation.
  void SetHandOrientation(const Eigen::Quaterniond& q_DH) noexcept;

  /// One period with a fresh command (stamped at time_s(), the start of the period).
  void Step(const Vec3& hand_force_N, const Vec3& commanded_force_N) noexcept override;
  /// One period with a command computed at `command_time_s` (e.g. delayed by a channel): its age
  /// time_s() − command_time_s must be in [0, command_timeout_s].
  void Step(const Vec3& hand_force_N, const Vec3& commanded_force_N, double command_time_s) noexcept;
  /// One period with no new command: the last one is held (zero-order hold) until it times out.
  void StepWithoutCommand(const Vec3& hand_force_N) noexcept;

  const Vec3& position() const noexcept override { return position_; }
  const Vec3& velocity() const noexcept override { return velocity_; }
  const Eigen::Quaterniond& orientation() const noexcept override { return orientation_; }
  const Vec3& applied_force() const noexcept override { return applied_; }
  double time_s() const noexcept override { return static_cast<double>(ticks_) * config_.period_s; }
  double period_s() const noexcept override { return config_.period_s; }

  const Vec3& true_position() const noexcept { return x_; }  ///< unquantised p_DH (m)
  const Vec3& true_velocity() const noexcept { return v_; }  ///< m/s
  /// The mechanical stop's force on the handle at the end of the last Step (N, in D).
  const Vec3& stop_force() const noexcept { return stop_force_; }
  /// The last accepted (held) command, before saturation and ramp (N, in D).
  const Vec3& held_command() const noexcept { return held_command_; }
  /// Distance of the true handle position beyond the workspace radius (m), 0 inside.
  double workspace_excess_m() const noexcept { return workspace_excess_m_; }
  bool beyond_workspace() const noexcept { return workspace_excess_m_ > 0.0; }
  DeviceState state() const noexcept { return state_; }
  double ramp_gain() const noexcept { return gain_; }
  /// The reason of the last fault (kNone if there was none), kept after Enable().
  DeviceFault last_fault() const noexcept { return last_fault_; }
  /// Its text: what, the offending value, and the time.
  std::string_view fault_message() const noexcept { return std::string_view(message_.data(), message_length_); }
  /// How many times the device entered Faulted.
  std::int64_t fault_count() const noexcept { return fault_count_; }
  std::int64_t tick_count() const noexcept { return ticks_; }
  const MasterDeviceConfig& config() const noexcept { return config_; }

  /// A wall of stiffness K (and virtual damping B) on this device: CheckVirtualWall with the
  /// profile's viscous friction (+ `added_damping_N_s_per_m`, physical damping in parallel such as
  /// a grasping hand), Coulomb friction, encoder resolution and the period; the message also says
  /// when K or B exceed the profile's recommended max stiffness / damping. Throws what
  /// CheckVirtualWall throws, and std::invalid_argument for a negative or non-finite added damping.
  PassivityReport CheckWall(double stiffness_N_per_m, double virtual_damping_N_s_per_m = 0.0,
                            double added_damping_N_s_per_m = 0.0) const;

 private:
  void Tick(const Vec3& hand_force_N, const Vec3* command_N, double command_time_s) noexcept;
  void RaiseFault(DeviceFault fault, const char* format, ...) noexcept __attribute__((format(printf, 3, 4)));
  Vec3 Saturate(const Vec3& force_N) const noexcept;
  void Integrate(const Vec3& hand_force_N) noexcept;
  Vec3 StopForce(const Vec3& x, const Vec3& v) const noexcept;
  void Read() noexcept;
  bool active() const noexcept { return state_ == DeviceState::kRamping || state_ == DeviceState::kEnabled; }

  MasterDeviceConfig config_;
  double h_;  // physics substep, s

  DeviceState state_ = DeviceState::kDisabled;
  double gain_ = 0.0;
  std::int64_t ramp_ticks_ = 0;  // periods since Enable(): gain = min(1, ramp_ticks·T/ramp)
  Vec3 held_command_ = Vec3::Zero();
  double held_stamp_s_ = 0.0;
  Vec3 applied_ = Vec3::Zero();

  Vec3 x_ = Vec3::Zero();
  Vec3 v_ = Vec3::Zero();
  Vec3 position_ = Vec3::Zero();
  Vec3 previous_position_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  Vec3 stop_force_ = Vec3::Zero();
  double workspace_excess_m_ = 0.0;
  std::int64_t ticks_ = 0;

  DeviceFault last_fault_ = DeviceFault::kNone;
  std::int64_t fault_count_ = 0;
  std::array<char, 192> message_{};
  std::size_t message_length_ = 0;
};

}  // namespace hapnav::haptics
