#include "haptics/master_device.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

constexpr ConfigCheck Require("MasterDeviceConfig");

bool Finite(const Vec3& v) noexcept { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// Δ·round(x/Δ) per axis; Δ = 0 is an ideal encoder.
Vec3 Quantise(const Vec3& x, double delta) noexcept {
  if (delta == 0.0) return x;
  return Vec3(delta * std::round(x.x() / delta), delta * std::round(x.y() / delta), delta * std::round(x.z() / delta));
}

// `f` scaled to magnitude ≤ limit, its direction kept; robust to components near the overflow
// threshold (the norm is taken after dividing by the largest component).
Vec3 ClampNorm(const Vec3& f, double limit) noexcept {
  const double largest = f.cwiseAbs().maxCoeff();
  if (largest == 0.0) return Vec3::Zero();
  const Vec3 u = f / largest;
  const double norm_u = u.norm();
  if (largest <= limit / norm_u) return f;
  return u * (limit / norm_u);
}

}  // namespace

std::string_view ToString(DeviceState state) {
  switch (state) {
    case DeviceState::kDisabled:
      return "disabled";
    case DeviceState::kRamping:
      return "ramping";
    case DeviceState::kEnabled:
      return "enabled";
    case DeviceState::kFaulted:
      return "faulted";
  }
  return "?";
}

std::string_view ToString(DeviceFault fault) {
  switch (fault) {
    case DeviceFault::kNone:
      return "none";
    case DeviceFault::kNonFiniteCommand:
      return "non_finite_command";
    case DeviceFault::kStaleCommand:
      return "stale_command";
    case DeviceFault::kBadHandInput:
      return "bad_hand_input";
    case DeviceFault::kWorkspace:
      return "workspace";
    case DeviceFault::kExternal:
      return "external";
  }
  return "?";
}

void MasterDeviceConfig::Validate() const {
  profile.Validate("MasterDeviceConfig.profile");
  Require.Positive("period_s", period_s);
  Require(substeps >= 1 && substeps <= 1000, "substeps", "in [1, 1000]", substeps);
  Require.NonNegative("enable_ramp_s", enable_ramp_s);
  Require.NonNegative("command_timeout_s", command_timeout_s);
  const double h = period_s / substeps;
  const double m = profile.handle_mass_kg;
  Require.Positive("stop_stiffness_N_per_m", stop_stiffness_N_per_m);
  Require(stop_stiffness_N_per_m * h * h <= m, "stop_stiffness_N_per_m",
          "<= handle_mass_kg/h^2 = " + std::to_string(m / (h * h)) + " (h = period_s/substeps)",
          stop_stiffness_N_per_m);
  Require.NonNegative("stop_damping_N_s_per_m", stop_damping_N_s_per_m);
  Require(stop_damping_N_s_per_m * h <= m, "stop_damping_N_s_per_m",
          "<= handle_mass_kg/h = " + std::to_string(m / h) + " (h = period_s/substeps)", stop_damping_N_s_per_m);
  Require.Positive("max_hand_force_N", max_hand_force_N);
  for (int i = 0; i < 3; ++i) {
    Require.Finite("initial_position_m[" + std::to_string(i) + "]", initial_position_m[i]);
  }
  Require(initial_position_m.norm() <= profile.workspace_radius_m, "|initial_position_m|",
          "<= the profile's workspace_radius_m = " + std::to_string(profile.workspace_radius_m),
          initial_position_m.norm());
}

MasterDevice::MasterDevice(const MasterDeviceConfig& config) : config_(config) {
  config_.Validate();
  h_ = config_.period_s / config_.substeps;
  x_ = config_.initial_position_m;
  position_ = Quantise(x_, config_.profile.encoder_resolution_m);
  previous_position_ = position_;
  workspace_excess_m_ = std::max(0.0, x_.norm() - config_.profile.workspace_radius_m);
}

void MasterDevice::Enable() noexcept {
  if (active()) return;
  ramp_ticks_ = 0;
  gain_ = config_.enable_ramp_s > 0.0 ? 0.0 : 1.0;
  state_ = gain_ >= 1.0 ? DeviceState::kEnabled : DeviceState::kRamping;
  held_command_.setZero();
  held_stamp_s_ = time_s();
}

void MasterDevice::Disable() noexcept {
  state_ = DeviceState::kDisabled;
  gain_ = 0.0;
}

void MasterDevice::Fault(std::string_view reason) noexcept {
  RaiseFault(DeviceFault::kExternal, "%.*s at t = %.9g s", static_cast<int>(std::min<std::size_t>(reason.size(), 160)),
             reason.data(), time_s());
}

void MasterDevice::RaiseFault(DeviceFault fault, const char* format, ...) noexcept {
  if (state_ == DeviceState::kFaulted) return;
  state_ = DeviceState::kFaulted;
  gain_ = 0.0;
  last_fault_ = fault;
  ++fault_count_;
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(message_.data(), message_.size(), format, args);
  va_end(args);
  message_length_ = n < 0 ? 0 : std::min(static_cast<std::size_t>(n), message_.size() - 1);
}

void MasterDevice::SetHandOrientation(const Eigen::Quaterniond& q_DH) noexcept {
  const double n = q_DH.norm();
  if (!std::isfinite(n) || n < 1e-6) {
    RaiseFault(DeviceFault::kBadHandInput,
               "hand orientation (%g, %g, %g, %g) is not a finite non-zero quaternion at t = %.9g s", q_DH.w(),
               q_DH.x(), q_DH.y(), q_DH.z(), time_s());
    return;
  }
  orientation_ = Eigen::Quaterniond(q_DH.coeffs() / n);
}

void MasterDevice::Step(const Vec3& hand_force_N, const Vec3& commanded_force_N) noexcept {
  Tick(hand_force_N, &commanded_force_N, time_s());
}

void MasterDevice::Step(const Vec3& hand_force_N, const Vec3& commanded_force_N, double command_time_s) noexcept {
  Tick(hand_force_N, &commanded_force_N, command_time_s);
}

void MasterDevice::StepWithoutCommand(const Vec3& hand_force_N) noexcept { Tick(hand_force_N, nullptr, 0.0); }

Vec3 MasterDevice::Saturate(const Vec3& force_N) const noexcept {
  return ClampNorm(force_N, config_.profile.max_force_N);
}

void MasterDevice::Tick(const Vec3& hand_force_N, const Vec3* command_N, double command_time_s) noexcept {
  const double t = time_s();
  const DeviceProfile& p = config_.profile;

  // 1. Inputs.
  Vec3 hand = hand_force_N;
  if (!Finite(hand)) {
    RaiseFault(DeviceFault::kBadHandInput, "non-finite hand force (%g, %g, %g) N at t = %.9g s", hand.x(), hand.y(),
               hand.z(), t);
    hand.setZero();
  } else if (hand.norm() > config_.max_hand_force_N) {
    RaiseFault(DeviceFault::kBadHandInput, "hand force of %g N exceeds max_hand_force_N = %g N at t = %.9g s",
               hand.norm(), config_.max_hand_force_N, t);
    hand = ClampNorm(hand, config_.max_hand_force_N);
  }
  if (command_N != nullptr) {
    if (!Finite(*command_N) || !std::isfinite(command_time_s)) {
      RaiseFault(DeviceFault::kNonFiniteCommand, "non-finite commanded force (%g, %g, %g) N stamped %g s at t = %.9g s",
                 command_N->x(), command_N->y(), command_N->z(), command_time_s, t);
    } else {
      held_command_ = *command_N;
      held_stamp_s_ = command_time_s;
    }
  }
  if (active()) {
    const double age = t - held_stamp_s_;
    // Half a nanosecond of slack absorbs the rounding of stamps computed as n·T elsewhere.
    constexpr double kSlack_s = 0.5e-9;
    if (age > config_.command_timeout_s + kSlack_s) {
      RaiseFault(DeviceFault::kStaleCommand, "force command is %.9g s old (timeout %g s) at t = %.9g s", age,
                 config_.command_timeout_s, t);
    } else if (age < -kSlack_s) {
      RaiseFault(DeviceFault::kStaleCommand, "force command stamped %.9g s in the future at t = %.9g s", -age, t);
    }
  }
  if (active() && config_.workspace_fault && workspace_excess_m_ > 0.0) {
    RaiseFault(DeviceFault::kWorkspace, "handle %.9g m beyond the workspace radius %g m at t = %.9g s",
               workspace_excess_m_, p.workspace_radius_m, t);
  }

  // 2–3. Target, then the slew-rate limit.
  const Vec3 target = active() ? Vec3(gain_ * Saturate(held_command_)) : Vec3::Zero();
  const double max_step = p.force_rate_limit_N_per_s * config_.period_s;
  const Vec3 change = target - applied_;
  if (change.norm() <= max_step) {
    applied_ = target;  // exactly, so that an unlimited command is rendered bit for bit
  } else {
    applied_ = ClampNorm(applied_ + ClampNorm(change, max_step), p.max_force_N);  // the outer clamp absorbs rounding
  }

  // 4. Handle dynamics; 5. readings.
  Integrate(hand);
  ++ticks_;
  Read();

  if (state_ == DeviceState::kRamping) {
    ++ramp_ticks_;
    gain_ = std::min(1.0, static_cast<double>(ramp_ticks_) * config_.period_s / config_.enable_ramp_s);
    if (gain_ >= 1.0) state_ = DeviceState::kEnabled;
  }
}

Vec3 MasterDevice::StopForce(const Vec3& x, const Vec3& v) const noexcept {
  const double r = x.norm();
  const double depth = r - config_.profile.workspace_radius_m;
  if (depth <= 0.0) return Vec3::Zero();
  const Vec3 n = x / r;
  const double push = config_.stop_stiffness_N_per_m * depth + config_.stop_damping_N_s_per_m * v.dot(n);
  return push > 0.0 ? Vec3(-push * n) : Vec3::Zero();
}

void MasterDevice::Integrate(const Vec3& hand_force_N) noexcept {
  const DeviceProfile& p = config_.profile;
  const double m = p.handle_mass_kg;
  const double denominator = m + h_ * p.viscous_friction_N_s_per_m;
  const double stick_speed = h_ * p.coulomb_friction_N / denominator;
  const Vec3 held = hand_force_N + applied_;
  for (int i = 0; i < config_.substeps; ++i) {
    const Vec3 force = held + StopForce(x_, v_);
    const Vec3 trial = (m * v_ + h_ * force) / denominator;
    const double speed = trial.norm();
    v_ = speed <= stick_speed ? Vec3::Zero() : Vec3(trial * (1.0 - stick_speed / speed));
    x_ += h_ * v_;
  }
  stop_force_ = StopForce(x_, v_);
}

void MasterDevice::Read() noexcept {
  previous_position_ = position_;
  position_ = Quantise(x_, config_.profile.encoder_resolution_m);
  velocity_ = (position_ - previous_position_) / config_.period_s;
  workspace_excess_m_ = std::max(0.0, x_.norm() - config_.profile.workspace_radius_m);
}

PassivityReport MasterDevice::CheckWall(double stiffness_N_per_m, double virtual_damping_N_s_per_m,
                                        double added_damping_N_s_per_m) const {
  if (!std::isfinite(added_damping_N_s_per_m) || added_damping_N_s_per_m < 0.0) {
    std::ostringstream msg;
    msg << "MasterDevice::CheckWall: added damping must be finite and >= 0, got " << added_damping_N_s_per_m;
    throw std::invalid_argument(msg.str());
  }
  const DeviceProfile& p = config_.profile;
  VirtualWallCheck check;
  check.stiffness_N_per_m = stiffness_N_per_m;
  check.virtual_damping_N_s_per_m = virtual_damping_N_s_per_m;
  check.device_damping_N_s_per_m = p.viscous_friction_N_s_per_m + added_damping_N_s_per_m;
  check.coulomb_friction_N = p.coulomb_friction_N;
  check.encoder_resolution_m = p.encoder_resolution_m;
  check.period_s = config_.period_s;
  PassivityReport report = CheckVirtualWall(check);
  std::ostringstream note;
  note << " [device '" << p.name << "'";
  if (stiffness_N_per_m > p.max_stiffness_N_per_m) {
    note << "; stiffness exceeds its recommended max " << p.max_stiffness_N_per_m << " N/m";
  }
  if (std::abs(virtual_damping_N_s_per_m) > p.max_damping_N_s_per_m) {
    note << "; virtual damping exceeds its recommended max " << p.max_damping_N_s_per_m << " N*s/m";
  }
  note << "]";
  report.message += note.str();
  return report;
}

}  // namespace hapnav::haptics
