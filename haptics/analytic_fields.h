#pragma once
// Exact signed distance fields of simple shapes (docs/design.md §5: "analytic fields share the
// interface, for tests with exact answers"). All are defined everywhere (in_bounds = true), are
// exactly 1-Lipschitz and return unit normals. Positions in the world frame, metres.
//
// At points where the distance has no gradient (medial points: a sphere's centre, a capsule's
// axis, a box's inner medial planes), each class picks a documented deterministic unit normal;
// no class ever returns NaN for a finite query point (a non-finite one gives φ = NaN).

#include <memory>
#include <vector>

#include "haptics/distance_field.h"

namespace hapnav::haptics {

/// Half-space behind a plane: the region is {p : n·(p − point) < 0}, i.e. the normal points
/// out of it. φ = n·(p − point_W), normal = n (the given normal, normalised).
/// Throws std::invalid_argument when a value is not finite or the normal is zero.
class PlaneField final : public DistanceField {
 public:
  PlaneField(const Vec3& point_W, const Vec3& normal_W);
  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  const Vec3& point_W() const { return point_W_; }
  const Vec3& normal_W() const { return normal_W_; }

  /// Never changes: its own shape number, fixed in the world.
  FieldState state() const noexcept override { return {shape_.value(), Pose::Identity()}; }

 private:
  ShapeNumber shape_;
  Vec3 point_W_;
  Vec3 normal_W_;
};

/// Solid ball. φ = |p − c| − r, normal = (p − c)/|p − c|; at the centre the normal is +x (world).
/// Throws std::invalid_argument for a non-finite centre or a radius that is not finite and > 0.
class SphereField final : public DistanceField {
 public:
  SphereField(const Vec3& centre_W, double radius_m);
  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  const Vec3& centre_W() const { return centre_W_; }
  double radius_m() const { return radius_m_; }

  /// Never changes: its own shape number, fixed in the world.
  FieldState state() const noexcept override { return {shape_.value(), Pose::Identity()}; }

 private:
  ShapeNumber shape_;
  Vec3 centre_W_;
  double radius_m_;
};

/// Capsule: the points within `radius_m` of the segment a–b (a 1 mm-radius nerve is a long
/// capsule). φ = dist(p, segment) − r, normal = unit direction from the closest segment point.
/// On the axis the normal is the unit vector perpendicular to the axis u = (b − a)/|b − a|
/// given by normalize(u × e), with e the world axis least aligned with u (lowest index on
/// ties); a = b is allowed (a ball), and at its centre the normal is +x.
/// Throws std::invalid_argument for a non-finite end point or a radius that is not finite and > 0.
class CapsuleField final : public DistanceField {
 public:
  CapsuleField(const Vec3& a_W, const Vec3& b_W, double radius_m);
  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  const Vec3& a_W() const { return a_W_; }
  const Vec3& b_W() const { return b_W_; }
  double radius_m() const { return radius_m_; }

  /// Never changes: its own shape number, fixed in the world.
  FieldState state() const noexcept override { return {shape_.value(), Pose::Identity()}; }

 private:
  ShapeNumber shape_;
  Vec3 a_W_;
  Vec3 b_W_;
  double radius_m_;
  Vec3 axis_;           // b − a
  double inv_length2_;  // 1/|b − a|² (0 when a = b)
  Vec3 axis_normal_W_;  // the normal used on the axis
};

/// Solid box of half extents h in frame B, placed by X_WB (rigid). In B with q = |p_B| − h
/// (per axis): φ = |max(q, 0)| + min(max_a q_a, 0) (exact inside and out). Normal: outside, the
/// direction from the closest box point; inside, the outward normal of the nearest face (ties:
/// lowest axis; on a mid-plane p_B,a = 0 the + face).
/// Throws std::invalid_argument for a non-finite or non-rigid X_WB (rotation not orthonormal
/// with det +1 within 1e-9) or a half extent that is not finite and > 0.
class BoxField final : public DistanceField {
 public:
  BoxField(const Pose& X_WB, const Vec3& half_extents_m);
  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  const Pose& X_WB() const { return X_WB_; }
  const Vec3& half_extents_m() const { return half_extents_m_; }

  /// Never changes: its own shape number, fixed in the world.
  FieldState state() const noexcept override { return {shape_.value(), Pose::Identity()}; }

 private:
  ShapeNumber shape_;
  Pose X_WB_;
  Pose X_BW_;
  Vec3 half_extents_m_;
};

/// Union of regions: φ = min over members, with the normal and in_bounds of the minimiser
/// (ties: the first member). An empty union is the empty region: φ = +∞, normal zero,
/// in_bounds true. A member's NaN φ (a non-finite query point) is returned as it is.
/// Throws std::invalid_argument for a null member.
class UnionField final : public DistanceField {
 public:
  explicit UnionField(std::vector<std::shared_ptr<const DistanceField>> members);
  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  /// The largest member bound (a minimum of L-Lipschitz functions is L-Lipschitz).
  double lipschitz_bound() const noexcept override { return lipschitz_; }
  /// The largest member tolerance.
  double level_tolerance_m() const noexcept override { return level_tolerance_m_; }
  /// The members, in order.
  int part_count() const noexcept override { return static_cast<int>(members_.size()); }
  const DistanceField& part(int k) const noexcept override { return *members_[k]; }
  std::size_t size() const { return members_.size(); }

 private:
  std::vector<std::shared_ptr<const DistanceField>> members_;
  double lipschitz_ = 1.0;
  double level_tolerance_m_ = 0.0;
};

}  // namespace hapnav::haptics
