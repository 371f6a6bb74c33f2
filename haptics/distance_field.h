#pragma once
// The signed-distance interface every force model reads (docs/design.md §4, §5).

#include <limits>

#include "haptics/field_state.h"
#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// Signed distance φ at a point and the unit normal of the field there.
struct FieldSample {
  double phi_m = 0.0;            ///< signed distance to the region's surface, negative inside (m)
  Vec3 normal_W = Vec3::Zero();  ///< unit ∇φ/|∇φ| in world coordinates, pointing out of the region
  bool in_bounds = true;         ///< false where φ is a lower bound (outside a sampled field's samples)
};

/// A signed distance field over the world frame. Implementations are immutable after
/// construction, evaluate without allocating or throwing, and are safe to query from several
/// threads at once.
///
/// Contract:
///  - φ is continuous and Lipschitz with constant lipschitz_bound() ≥ 1 (1 for an exact
///    distance; a trilinear interpolant of voxel samples can be steeper: up to √3 at a voxel
///    corner, and near 2 across the faces of a coarse anisotropic axis). Culling rules that bound
///    φ at one point from its value at another use that constant. The normal is continuous
///    wherever φ is differentiable.
///  - Outside the region where a sampled field holds samples (its box, or its band within the
///    box), φ is a valid lower bound of the true distance (never a sentinel), `in_bounds` is
///    false, and φ there is ≥ the field's padding, so no force arises from it (docs/design.md §4
///    "leaving the field").
///  - For the empty region, φ = +∞ and the normal is zero.
class DistanceField {
 public:
  virtual ~DistanceField() = default;
  virtual FieldSample Evaluate(const Vec3& p_W) const noexcept = 0;
  /// φ alone: Evaluate(p_W).phi_m, bit for bit. Fields override it to skip the normal, for the
  /// culling and tool-distance readings that need only φ. noexcept, allocation free.
  virtual double Phi(const Vec3& p_W) const noexcept { return Evaluate(p_W).phi_m; }
  /// Evaluate at each of p_W[0 .. n): out[m] = Evaluate(p_W[m]), bit for bit. Readings that do
  /// not depend on each other, taken together so that a field can overlap their memory loads
  /// (the force update reads its satellites and its stalks' steps this way). noexcept,
  /// allocation free; out must not alias p_W.
  virtual void EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept {
    for (int m = 0; m < n; ++m) out[m] = Evaluate(p_W[m]);
  }
  /// Phi at each of p_W[0 .. n): phi_m[m] = Phi(p_W[m]), bit for bit. noexcept, allocation free.
  virtual void PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept {
    for (int m = 0; m < n; ++m) phi_m[m] = Phi(p_W[m]);
  }
  /// An upper bound L ≥ 1 of |φ(a) − φ(b)| / |a − b| for a, b where `in_bounds` holds (outside a
  /// sampled field's box φ is a lower bound ≥ its padding instead, which no force rule needs to
  /// link to the inside).
  virtual double lipschitz_bound() const noexcept { return 1.0; }
  /// How far (m) a level set of φ may lie from where the field's normals put it: 0 for a field
  /// whose normal is φ's own gradient (an exact distance). A sampled field's normals come from
  /// smoothed samples while φ keeps the terraces of its voxel staircase, so a ray can graze a
  /// terrace within this distance of a level without reaching it while the normal says it meets
  /// the level at an angle. The stalk march (haptics/stalk_march.h) reads such a near touch as a
  /// touch, ramped out over this distance, so that the reading does not jump where a terrace
  /// first reaches the level.
  virtual double level_tolerance_m() const noexcept { return 0.0; }
  /// A field that is a union — φ the pointwise minimum over parts — lists its parts, so that a
  /// caller minimising φ over many points (ToolSurfaceDistance) can bound and skip each part on
  /// its own, with that part's Lipschitz bound. Every field is one part of itself by default;
  /// an empty union has no part. part(k) for 0 ≤ k < part_count().
  virtual int part_count() const noexcept { return 1; }
  virtual const DistanceField& part(int /*k*/) const noexcept { return *this; }
  /// How φ changes between calls (FieldState): a fixed shape and its frame, or shape 0 (the
  /// default) when nothing may be carried from one call to the next. Fields that never change
  /// report a ShapeNumber of theirs and the identity frame; a moving field its inner shape and
  /// its pose. noexcept, allocation free.
  virtual FieldState state() const noexcept { return {}; }
  /// Outside its samples φ reads a lower bound that is ≥ this (m): a sampled field's padding;
  /// +∞ for a field whose φ is exact everywhere. A minimum of φ below it is a minimum of samples.
  virtual double lower_bound_floor_m() const noexcept { return std::numeric_limits<double>::infinity(); }
};

}  // namespace hapnav::haptics
