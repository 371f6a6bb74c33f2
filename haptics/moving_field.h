#pragma once
// A distance field carried by a moving rigid object (docs/design.md §4, §5): tissue motion such as
// pulsation moves a nerve's untouchable field together with its collider (sim/robot/slave_world.h).

#include <memory>

#include "haptics/distance_field.h"

namespace hapnav::haptics {

/// The field `inner`, defined in an object frame O, seen in the world while O sits at the rigid
/// pose X_WO:
///   Evaluate(p_W) = inner.Evaluate(X_WO⁻¹ · p_W), with the normal rotated to the world,
///   normal_W = R_WO · normal_O;  φ and in_bounds are the inner field's (a rigid motion keeps
///   distances), so the moved field is exact whenever the inner one is.
/// Evaluate is noexcept and allocation free (one 3×3 product each way). An inner φ = +∞ with a
/// zero normal (the empty region) stays so; a NaN φ (non-finite query) is passed through.
///
/// Threads: unlike the immutable fields, this one changes. Evaluate may run on several threads
/// at once, but set_X_WO must not run concurrently with anything else on the same instance; the
/// caller serialises it (e.g. once per tick, before the force update).
class MovingField final : public DistanceField {
 public:
  /// `inner` is expressed in O (its "world" is O). Throws std::invalid_argument for a null
  /// inner field or a bad initial pose (see set_X_WO).
  explicit MovingField(std::shared_ptr<const DistanceField> inner, const Pose& X_WO = Pose::Identity());

  /// Moves O to X_WO (O(1), no allocation on valid input). Throws std::invalid_argument, naming
  /// the function, when X_WO is not finite or not rigid (rotation not orthonormal with det +1
  /// within 1e-9, as BoxField); the previous pose is kept then.
  void set_X_WO(const Pose& X_WO);
  const Pose& X_WO() const { return X_WO_; }
  const DistanceField& inner() const { return *inner_; }

  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  /// The inner field's Phi at X_WO⁻¹ · p_W.
  double Phi(const Vec3& p_W) const noexcept override;
  /// Evaluate / Phi of each point, bit for bit: the points moved to O (kChunk at a time, on the
  /// stack), the inner field's EvaluateMany / PhiMany, the normals rotated back.
  void EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept override;
  void PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept override;
  static constexpr int kChunk = 16;
  /// The inner field's (a rigid motion keeps distances).
  double lipschitz_bound() const noexcept override { return inner_->lipschitz_bound(); }
  double level_tolerance_m() const noexcept override { return inner_->level_tolerance_m(); }
  /// The inner field's shape, seen through X_WO (and the inner field's own frame, if it has one);
  /// shape 0 when the inner field reports none. Moving O changes the frame, not the shape.
  FieldState state() const noexcept override;
  double lower_bound_floor_m() const noexcept override { return inner_->lower_bound_floor_m(); }

 private:
  std::shared_ptr<const DistanceField> inner_;
  Pose X_WO_ = Pose::Identity();
  Mat3 R_OW_ = Mat3::Identity();  // X_WO⁻¹ cached: p_O = R_OW (p_W − p_WO)
};

}  // namespace hapnav::haptics
