#pragma once
// Master → slave motion mapping and slave → master force mapping (docs/design.md §2, one tick: "teleop
// channel (scale, clutch, delay)"). Runs on the slave side of the link, on the handle poses the
// channel delivers (sim/teleop/teleop_channel.h); the force mapping runs on the master side.
//
// Frames (docs/design.md §3): D is the master device's base frame, H its handle; W is the slave's world
// frame, T the slave tool frame. R_WD (the "R_SM" of a master–slave alignment) rotates device
// coordinates into the world — e.g. so that moving the handle to the right moves the tool to
// the right in the endoscope view. Anchors: a pair of poses (X_DH_a, X_WT_a) that correspond.
//
// Motion (s = motion_scale, slave displacement per master displacement; 0.2 is 1:5):
//     p_WT = p_WT_a + s · R_WD · (p_DH − p_DH_a)
//     R_WT = R_WD · R_DH · R_DH_aᵀ · R_WDᵀ · R_WT_a          (rotations are not scaled)
// i.e. the slave tool moves by the master's displacement and rotation since the anchor, seen in
// W, the displacement scaled. With map_orientation off, R_WT = R_WT_a (a 3-DoF master).
//
// Clutch: while disengaged the slave target holds and the master moves freely; on re-engaging,
// the anchors become (the handle pose of the engaging message, the held slave target), so the
// target continues from where it was held — no jump — and follows the master's motion from there.
// The mapping starts engaged with the configured master anchor and the slave's initial pose
// (the absolute workspace mapping: the master at X_DH_a puts the slave at its initial pose).
//
// Force (k = force_scale): F_D = k · R_WDᵀ · F_W, the slave's world force rotated into D; zero
// while the master's clutch is disengaged unless force_while_clutched (a constant force on a
// freely repositioned handle does work the slave never saw). Note the power at the two ports:
// with ideal transmission F_D · v_D = (k/s) · F_W · v_WT, so the mapping scales exchanged energy by
// k/s (5 for 1:5 motion and unit force scale) — it keeps its sign (a passive slave environment
// stays passive as seen from the master) but not its size.

#include <cstdint>

#include <Eigen/Geometry>

#include "haptics/geometry_types.h"

namespace hapnav::sim {

struct TeleopMappingConfig {
  double motion_scale = 1.0;  ///< s: slave displacement per master displacement, finite and > 0 (0.2 is 1:5)
  /// R_WD: device axes in the world; a rotation (orthonormal to 1e-9, det +1).
  haptics::Mat3 R_WD = haptics::Mat3::Identity();
  /// X_DH_a: the master handle pose that corresponds to the slave's initial pose while the clutch
  /// has not been cycled (default: the device centre, identity orientation). Finite, its linear
  /// part a rotation.
  haptics::Pose X_DH_anchor = haptics::Pose::Identity();
  bool map_orientation = true;        ///< false: the slave keeps its anchor orientation (3-DoF master)
  double force_scale = 1.0;           ///< k: master force per slave force, finite and ≥ 0
  bool force_while_clutched = false;  ///< render the slave force while the clutch is disengaged

  /// Throws std::invalid_argument naming "TeleopMappingConfig", the field and the bad value.
  void Validate() const;
};

/// The mapping's state: anchors, clutch, the held slave target. Update and ForceToMaster
/// allocate nothing and throw nothing.
class TeleopMapping {
 public:
  /// Validates the config (throws std::invalid_argument) and starts engaged with anchors
  /// (config.X_DH_anchor, X_WT_initial); throws std::invalid_argument when X_WT_initial is not
  /// finite or its linear part is not a rotation.
  TeleopMapping(const TeleopMappingConfig& config, const haptics::Pose& X_WT_initial);

  /// A handle pose (p_DH in m and R_DH, in D) with the clutch state it was sampled with; returns
  /// the slave target X_WT. Engaged → mapped from the anchors; disengaged → the held target;
  /// disengaged → engaged → re-anchors first (returns exactly the held target that tick).
  /// A non-finite position or a non-finite / zero quaternion is ignored (the target holds) and
  /// counted in bad_inputs(); the quaternion is normalised.
  const haptics::Pose& Update(const haptics::Vec3& p_DH, const Eigen::Quaterniond& q_DH, bool clutch_engaged) noexcept;

  /// Changes the scales while running (preconditions: motion_scale finite and > 0, force_scale
  /// finite and ≥ 0). The next engaged Update re-anchors as after a clutch cycle (and counts in
  /// reanchor_count()), so the target continues from where it is — no jump — and the handle's
  /// motion from there is scaled by the new motion scale; the force scale applies at once.
  void SetScales(double motion_scale, double force_scale) noexcept;
  /// F_D = force_scale · R_WDᵀ · F_W (N), or zero while `clutch_engaged` is false (the master's
  /// own clutch, now) and !force_while_clutched. A non-finite F_W gives zero.
  haptics::Vec3 ForceToMaster(const haptics::Vec3& F_W, bool clutch_engaged) const noexcept;

  /// The master point that maps to the slave point p_W with the current anchors (the inverse of
  /// the position map): p_DH_a + R_WDᵀ · (p_W − p_WT_a) / s. For planning a virtual operator's
  /// targets from slave-side goals.
  haptics::Vec3 MasterPointFor(const haptics::Vec3& p_W) const noexcept;

  const haptics::Pose& target() const noexcept { return X_WT_; }  ///< X_WT, the current slave target
  bool engaged() const noexcept { return engaged_; }
  const haptics::Pose& master_anchor() const noexcept { return X_DH_a_; }  ///< X_DH_a
  const haptics::Pose& slave_anchor() const noexcept { return X_WT_a_; }   ///< X_WT_a
  std::int64_t reanchor_count() const noexcept { return reanchors_; }      ///< clutch re-engagements
  std::int64_t bad_inputs() const noexcept { return bad_inputs_; }
  const TeleopMappingConfig& config() const noexcept { return config_; }

 private:
  TeleopMappingConfig config_;
  haptics::Pose X_DH_a_;
  haptics::Pose X_WT_a_;
  haptics::Pose X_WT_;
  bool engaged_ = true;
  std::int64_t reanchors_ = 0;
  std::int64_t bad_inputs_ = 0;
};

/// True when R is a rotation: finite, ‖RᵀR − I‖_max ≤ tolerance and det R > 0.
bool IsRotation(const haptics::Mat3& R, double tolerance = 1e-9) noexcept;

}  // namespace hapnav::sim
