#pragma once
// Time-domain passivity observer and controller (Hannaford & Ryu, "Time-domain passivity control
// of haptic interfaces", IEEE T-RA 18(1), 2002; docs/design.md §7 energy).
//
// The observed one-port is the virtual environment behind the device: everything that produces
// the force F the device applies to the handle (force model, stabiliser, teleoperation). Its flow
// is the handle velocity v, its effort the force the handle exerts on it, f = −F. Sign convention:
//     E(n) = T · Σ_{k ≤ n} f(k)·v(k) = −T · Σ_{k ≤ n} F(k)·v(k)
// is the energy the environment has absorbed; E ≥ 0 means passive so far, E < 0 that it has
// delivered energy to the hand it never received. A spring pressed and released returns to 0.
//
// Pairing: F(k) must be the force held over period k and v(k) the mean velocity over the same
// period — with a MasterDevice, applied_force() and velocity() read right after its Step. The
// energy is then exact for sample-and-hold forces (T·v(k) is the period's displacement).
//
// Controller: before the force of the next period is sent, the energy it would add at the latest
// velocity v is predicted, E* = E(n) − T·F·v; if E* < 0 the controller adds the variable damping
//     α = −E*/(T·|v|²)   (clamped to max_damping),     F' = F − α·v,
// Hannaford & Ryu's α = −E/(T·v²) with the coming period included, so that E stays at 0 if the
// velocity holds. What is observed is the force actually applied, so a velocity change within one
// period can still leave E(n+1) ≥ −T·|F'|·|v(n+1) − v(n)|, corrected in the period after.
//
// Switching the controller while running (SetController): it comes in and goes out over a ramp,
// its damping weighted by w ∈ [0, 1] stepping 1/ramp_periods a period, so the switch changes the
// force by at most α·|v|/ramp_periods a period (α ≤ max_damping) on top of what the controller
// itself does. Switched on, it guards the energy from then on: it acts when E* falls below
// E_ref = min(E, 0) of that moment (0 when the controller was on from the start), so the energy
// a delayed channel generated while it was off is not dissipated at once in one period.

#include <cstdint>
#include <limits>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

struct PassivityObserverConfig {
  double period_s = 1e-3;           ///< T, finite and > 0
  bool controller_enabled = false;  ///< off: Control() returns its input (observer only)
  /// α_max (N·s/m), > 0; +∞ (the default) is Hannaford & Ryu's unclamped controller. The device
  /// still saturates what it is sent.
  double max_damping_N_s_per_m = std::numeric_limits<double>::infinity();
  /// Below this speed the controller does not act (α would be unbounded); finite and > 0. The
  /// default, 1 nm/s, is far below one encoder count per period of any profile.
  double min_speed_m_per_s = 1e-9;

  /// Throws std::invalid_argument naming the field and the value.
  void Validate() const;
};

/// Observer and controller. Observe and Control allocate nothing and throw nothing.
class PassivityObserver {
 public:
  /// Validates the config (throws std::invalid_argument).
  explicit PassivityObserver(const PassivityObserverConfig& config = {});

  /// Adds the period that just ended: E += −T·F·v with F the force the device applied to the
  /// handle over it (N, in D) and v the handle's mean velocity over it (m/s). A non-finite input
  /// leaves E unchanged and sets fault() (counted).
  void Observe(const Vec3& applied_force_N, const Vec3& velocity_m_per_s) noexcept;

  /// The force to send for the next period: `force_N` damped by the controller (see the file
  /// comment) using `velocity_m_per_s`, the latest velocity reading; `force_N` itself when the
  /// controller is off or not needed. A non-finite input gives zero with fault() set (counted).
  const Vec3& Control(const Vec3& force_N, const Vec3& velocity_m_per_s) noexcept;

  /// E = 0 and the controller at rest; keeps the fault count.
  void Reset() noexcept;

  /// Switches the controller on or off from the next Control on (config().controller_enabled
  /// follows), its weight moving to 1 or 0 by 1/ramp_periods each Control (ramp_periods ≤ 1: at
  /// once); switched on, the energy reference becomes min(E, 0) (see the file comment).
  void SetController(bool enabled, int ramp_periods) noexcept;
  /// α_max from the next Control on; a value not > 0 (or NaN) is ignored.
  void SetMaxDamping(double max_damping_N_s_per_m) noexcept;

  double energy_J() const noexcept { return energy_J_; }          ///< E(n) (J)
  double min_energy_J() const noexcept { return min_energy_J_; }  ///< min over n of E(n), ≤ 0 (J)
  double alpha_N_s_per_m() const noexcept { return alpha_; }      ///< α of the last Control
  double controller_weight() const noexcept { return weight_; }   ///< w of the last Control, in [0, 1]
  double reference_J() const noexcept { return reference_J_; }    ///< E_ref (J), ≤ 0
  /// Σ T·α·|v|² over the Control calls: the dissipation the controller intended (J).
  double controller_energy_J() const noexcept { return controller_energy_J_; }
  const Vec3& output() const noexcept { return output_; }
  bool fault() const noexcept { return fault_; }
  std::int64_t fault_count() const noexcept { return fault_count_; }
  const PassivityObserverConfig& config() const noexcept { return config_; }

 private:
  PassivityObserverConfig config_;
  double energy_J_ = 0.0;
  double min_energy_J_ = 0.0;
  double alpha_ = 0.0;
  double weight_ = 0.0;       // w: 1 when the controller is on from the start
  double weight_step_ = 1.0;  // what w moves by per Control toward its target
  double reference_J_ = 0.0;  // E_ref
  double controller_energy_J_ = 0.0;
  Vec3 output_ = Vec3::Zero();
  bool fault_ = false;
  std::int64_t fault_count_ = 0;
};

}  // namespace hapnav::haptics
