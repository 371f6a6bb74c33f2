#pragma once
// The force stabiliser between the force model and the device (docs/design.md §2, one tick): optional
// virtual coupling, first-order low-pass and rate limit, in that order. Every stage is off by
// default — the paper's setting, a pass-through.
//
// Forces and positions are in the device frame D (the caller maps the model's world force to the
// device, e.g. with the teleoperation scale). SI units.

#include <cstdint>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// Virtual coupling (Colgate, Stanley & Brown 1995; Adams & Hannaford 1999): a proxy of mass m_p,
/// pushed by the model force and tied to the device handle by a spring–damper; the device renders
/// the coupling force. Per period T, backward Euler in the spring and damper (unconditionally
/// stable, dissipative):
///     (m_p + T·B_c + T²·K_c)·v_p⁺ = m_p·v_p + T·(F_model + K_c·(x_d − x_p) + B_c·v_d)
///     x_p⁺ = x_p + T·v_p⁺
///     F_out = K_c·(x_p⁺ − x_d) + B_c·(v_p⁺ − v_d)
/// At rest F_out = F_model; a step ΔF in the model force reaches the output as
/// ΔF·(T·B_c + T²·K_c)/(m_p + T·B_c + T²·K_c) in the first period, then with the coupling's
/// natural frequency √(K_c/m_p). The defaults (400 N/m, 4 N·s/m, 10 g) are the touch profile's max
/// stiffness and damping and a proxy critically damped at 32 Hz.
struct VirtualCouplingConfig {
  bool enabled = false;
  double stiffness_N_per_m = 400.0;  ///< K_c, finite and > 0
  double damping_N_s_per_m = 4.0;    ///< B_c, finite and ≥ 0
  double proxy_mass_kg = 0.01;       ///< m_p, finite and > 0
};

/// First-order low-pass y⁺ = y + a·(u − y), a = 1 − exp(−2π·f_c·T): the exact sampling of
/// τ·ẏ = u − y (τ = 1/(2π f_c)) for an input held over each period, so a unit step gives
/// y_n = 1 − exp(−n·T/τ).
struct LowPassConfig {
  bool enabled = false;
  double cutoff_Hz = 100.0;  ///< f_c, finite and > 0
};

/// Slew-rate limit on the output: |F_n − F_{n−1}| ≤ R·T (vector norm).
struct RateLimitConfig {
  bool enabled = false;
  double rate_N_per_s = 1000.0;  ///< R, finite and > 0
};

struct ForceStabiliserConfig {
  double period_s = 1e-3;  ///< T, finite and > 0
  VirtualCouplingConfig coupling;
  LowPassConfig low_pass;
  RateLimitConfig rate_limit;

  /// True when no stage is enabled (the output is the input).
  bool pass_through() const { return !coupling.enabled && !low_pass.enabled && !rate_limit.enabled; }
  /// Throws std::invalid_argument naming the field and the value (every field is checked, enabled
  /// or not).
  void Validate() const;
};

/// The stabiliser. Update allocates nothing and throws nothing.
class ForceStabiliser {
 public:
  /// Validates the config (throws std::invalid_argument).
  explicit ForceStabiliser(const ForceStabiliserConfig& config = {});

  /// One period: the model force (N, in D) and the device handle's position (m) and velocity
  /// (m/s) as the device reports them (read only by the coupling). Returns the force to command.
  /// A non-finite input that is read (the force always; position and velocity with the coupling),
  /// or a stage overflowing on absurd finite inputs, gives zero with fault() set and counted, and restarts every
  /// stage from rest (the proxy at the device's next finite reading, the filter and the limiter at zero) — the caller
  /// should fault the device (MasterDevice::Fault), which then ramps its own output to zero.
  const Vec3& Update(const Vec3& model_force_N, const Vec3& device_position_m,
                     const Vec3& device_velocity_m_per_s) noexcept;
  /// Back to rest (as constructed).
  void Reset() noexcept;

  const Vec3& output() const noexcept { return output_; }
  bool fault() const noexcept { return fault_; }
  std::int64_t fault_count() const noexcept { return fault_count_; }
  const Vec3& proxy_position() const noexcept { return x_p_; }
  const ForceStabiliserConfig& config() const noexcept { return config_; }

 private:
  const Vec3& Faulted() noexcept;  // zero output, state at rest, fault counted

  ForceStabiliserConfig config_;
  double low_pass_a_ = 1.0;
  bool proxy_placed_ = false;
  Vec3 x_p_ = Vec3::Zero();
  Vec3 v_p_ = Vec3::Zero();
  Vec3 filtered_ = Vec3::Zero();
  Vec3 output_ = Vec3::Zero();
  bool fault_ = false;
  std::int64_t fault_count_ = 0;
};

}  // namespace hapnav::haptics
