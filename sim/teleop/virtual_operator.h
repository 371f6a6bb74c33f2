#pragma once
// A virtual surgeon holding the master handle (docs/design.md §2, one tick: "operator intent → master
// device"; §1: repeat the paper's user study in silico). Per tick it reads the handle and the
// force the device applied to it, and returns the force its hand applies to the handle.
//
// Model, in the device frame D, SI:
//  - Intent: a minimum-jerk path through the targets (sim/teleop/minimum_jerk_path.h), run on a phase
//    clock φ that the reaction may slow or stop: p_path(φ), v_path(φ)·r with the phase rate r.
//  - Tremor: physiological, 8–12 Hz, added to the intent (sim/teleop/physiological_tremor.h), on the
//    wall clock t (it goes on while the operator halts).
//  - Reaction to felt force, after a reaction delay τ_r: the operator reads only the force the
//    device applied to the handle — never the distance field, the regions or the slave — delayed
//    by D = round(τ_r/T) ticks through a delay line, F_d(n) = F(n − D) (zero before the start).
//    With g = clamp((|F_d| − F_th)/(F_full − F_th), 0, 1):
//      · the phase slows, r = 1 − g (halts at |F_d| ≥ F_full);
//      · the operator yields along the felt force: the retreat offset o grows by g·v_r·T·F_d/|F_d|
//        per tick (|o| ≤ max_retreat_m), and once g = 0 relaxes back, o ← o·exp(−T/τ_relax).
//  - Intent: x_i = p_path(φ) + o + x_tremor(t), v_i = r·v_path(φ) + ȯ + v_tremor(t) (ȯ the
//    offset's change over the tick divided by T).
//  - Hand impedance: the force the hand applies to the handle is
//        F_hand = K_h·(x_i − x_handle) + B_h·(v_i − v_handle),
//    a spring–damper pulling the handle toward the intent. The hand's mass moves rigidly with the
//    handle (a firm grasp), so it is not a force term here — an explicit −m_h·â from a differenced
//    acceleration would make the light handle unstable — it belongs to the device's handle mass:
//    WithHandMass(device_config, hand).
//
// Pass the handle's true state (MasterDevice::true_position/true_velocity: the hand feels where
// the handle is, not the encoder reading) or a device's reported one.

#include <cstdint>
#include <vector>

#include "haptics/geometry_types.h"
#include "haptics/master_device.h"
#include "sim/teleop/minimum_jerk_path.h"
#include "sim/teleop/physiological_tremor.h"

namespace hapnav::sim {

/// The hand's grip on the handle. Defaults: plausible values for a pen grasp on a PHANToM-class
/// stylus (hand stiffness of the order of a few hundred N/m, damping a few N·s/m, a few hundred
/// grams of fingers and hand moving with the handle); chosen by hapnav, not measured.
struct HandImpedance {
  double mass_kg = 0.1;              ///< m_h, moves with the handle (WithHandMass), finite and ≥ 0
  double stiffness_N_per_m = 200.0;  ///< K_h, finite and > 0
  double damping_N_s_per_m = 3.0;    ///< B_h, finite and ≥ 0
};

/// Reaction to the felt force (see the file comment). Defaults chosen by hapnav (a haptic reaction
/// time of the order of 0.1–0.2 s; thresholds within the touch profile's 3.3 N), not measured.
struct ReactionConfig {
  bool enabled = true;
  double delay_s = 0.15;                ///< τ_r, finite, in [0, 10] s; rounded to whole periods
  double threshold_N = 0.5;             ///< F_th, finite and ≥ 0
  double full_N = 1.5;                  ///< F_full, finite and > F_th
  double retreat_speed_m_per_s = 0.01;  ///< v_r, finite and ≥ 0
  double max_retreat_m = 0.01;          ///< bound on |o|, finite and ≥ 0
  double relax_time_s = 1.0;            ///< τ_relax, finite and > 0
};

/// Everything that makes one operator (OperatorPopulation draws these, sim/teleop/operator_population.h).
struct OperatorTraits {
  HandImpedance hand;
  TremorConfig tremor;
  ReactionConfig reaction;
  double nominal_speed_m_per_s = 0.05;  ///< mean speed of a movement whose duration is not given, finite and > 0
  double min_movement_s = 0.2;          ///< shortest movement time, finite and ≥ 0
  std::uint64_t seed = 0;               ///< the tremor's draws

  /// Throws std::invalid_argument naming "OperatorTraits", the field (e.g. "hand.stiffness_N_per_m")
  /// and the value; the tremor through TremorConfig::Validate.
  void Validate() const;
};

struct VirtualOperatorConfig {
  double period_s = 1e-3;  ///< T, finite and > 0
  OperatorTraits params;
  haptics::Vec3 start_D = haptics::Vec3::Zero();  ///< where the path starts (m, in D)
  std::vector<PathTarget> targets;                ///< the movements, in order (may be empty: hold the start)

  /// Throws std::invalid_argument: the period, the params (OperatorTraits::Validate), a reaction
  /// delay of more than 1e6 periods, and the path (MinimumJerkPath's constructor).
  void Validate() const;
};

class VirtualOperator {
 public:
  /// Validates the config (throws std::invalid_argument), builds the path and the tremor, and
  /// allocates the reaction delay line. Time and phase start at 0.
  explicit VirtualOperator(const VirtualOperatorConfig& config);

  /// One tick at time t = n·T: the handle's position (m) and velocity (m/s) and the force the
  /// device applied to the handle over the last period (N), all in D; returns F_hand for the coming
  /// period (N, in D). A non-finite felt force is read as zero; a non-finite handle state gives
  /// F_hand = 0 for the tick; both counted in bad_inputs(). noexcept, no allocation.
  const haptics::Vec3& Step(const haptics::Vec3& p_DH, const haptics::Vec3& v_DH,
                            const haptics::Vec3& applied_force_D) noexcept;

  const haptics::Vec3& hand_force() const noexcept { return hand_force_; }         ///< F_hand of the last Step (N)
  const haptics::Vec3& intent_position() const noexcept { return intent_p_; }      ///< x_i of the last Step (m)
  const haptics::Vec3& intent_velocity() const noexcept { return intent_v_; }      ///< v_i of the last Step (m/s)
  const haptics::Vec3& tremor_displacement() const noexcept { return tremor_p_; }  ///< x_tremor of the last Step (m)
  const haptics::Vec3& retreat_offset() const noexcept { return offset_; }         ///< o after the last Step (m)
  const haptics::Vec3& delayed_force() const noexcept { return delayed_force_; }   ///< F_d of the last Step (N)
  double reaction_gain() const noexcept { return gain_; }                          ///< g of the last Step, in [0, 1]
  double phase_s() const noexcept { return phase_s_; }                             ///< φ, the path time reached
  double time_s() const noexcept { return static_cast<double>(ticks_) * config_.period_s; }  ///< t of the next Step
  std::int64_t tick_count() const noexcept { return ticks_; }
  int reaction_delay_ticks() const noexcept { return delay_ticks_; }  ///< D
  /// The path's end has been reached (φ ≥ its duration).
  bool finished() const noexcept { return phase_s_ >= path_.duration_s(); }
  std::int64_t bad_inputs() const noexcept { return bad_inputs_; }
  const MinimumJerkPath& path() const noexcept { return path_; }
  const PhysiologicalTremor& tremor() const noexcept { return tremor_; }
  const VirtualOperatorConfig& config() const noexcept { return config_; }

 private:
  VirtualOperatorConfig config_;
  MinimumJerkPath path_;
  PhysiologicalTremor tremor_;
  int delay_ticks_ = 0;
  std::vector<haptics::Vec3> delay_line_;  // D + 1 felt forces, ring
  double relax_factor_ = 1.0;              // exp(−T/τ_relax)

  std::int64_t ticks_ = 0;
  double phase_s_ = 0.0;
  double gain_ = 0.0;
  haptics::Vec3 offset_ = haptics::Vec3::Zero();
  haptics::Vec3 delayed_force_ = haptics::Vec3::Zero();
  haptics::Vec3 tremor_p_ = haptics::Vec3::Zero();
  haptics::Vec3 intent_p_ = haptics::Vec3::Zero();
  haptics::Vec3 intent_v_ = haptics::Vec3::Zero();
  haptics::Vec3 hand_force_ = haptics::Vec3::Zero();
  std::int64_t bad_inputs_ = 0;
};

/// `device` with the hand's mass added to its handle mass (a rigid grasp: hand and handle move
/// together). Throws std::invalid_argument for a negative or non-finite mass.
haptics::MasterDeviceConfig WithHandMass(haptics::MasterDeviceConfig device, const HandImpedance& hand);

}  // namespace hapnav::sim
