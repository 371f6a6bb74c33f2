#pragma once
// The signed-distance interface every force model reads (DESIGN §4, §5).

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// Signed distance φ at a point and the unit normal of the field there.
struct FieldSample {
  double phi_m = 0.0;             ///< signed distance to the region's surface, negative inside (m)
  Vec3 normal_W = Vec3::Zero();   ///< unit ∇φ/|∇φ| in world coordinates, pointing out of the region
  bool in_bounds = true;          ///< false where φ is a lower bound (outside a sampled field's box)
};

/// A signed distance field over the world frame. Implementations are immutable after
/// construction, evaluate without allocating or throwing, and are safe to query from several
/// threads at once.
///
/// Contract:
///  - φ is continuous and 1-Lipschitz up to interpolation error; its normal is continuous
///    wherever φ is differentiable.
///  - Outside the box where a sampled field holds samples, φ is a valid lower bound of the true
///    distance (never a sentinel), `in_bounds` is false, and φ there is ≥ the field's padding, so
///    no force arises from it (DESIGN §4 "leaving the field").
///  - For the empty region, φ = +∞ and the normal is zero.
class DistanceField {
 public:
  virtual ~DistanceField() = default;
  virtual FieldSample Evaluate(const Vec3& p_W) const noexcept = 0;
};

}  // namespace hapnav::haptics
