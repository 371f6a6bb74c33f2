#pragma once
// The slave tool's collision shape and its aura (docs/design.md §4), as surfaces of revolution.

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

enum class ToolShapeKind { kCylinder, kCapsule };

/// The tool body, in the tool frame T: the axis is +z, the origin is the tool's tip (the body's
/// lowest point on the axis), and the body spans z ∈ [0, length_m].
///  - cylinder: flat ends, radius `radius_m`;
///  - capsule: hemispherical ends of radius `radius_m` (requires length_m ≥ 2·radius_m).
struct ToolShape {
  ToolShapeKind kind = ToolShapeKind::kCylinder;
  double radius_m = 1e-3;   ///< the paper's microsurgery tool: 1 mm radius
  double length_m = 10e-3;  ///< body length along the axis, tip to back

  /// Throws std::invalid_argument "ToolShape: FIELD must be RULE, got VALUE" when a dimension is
  /// not finite and > 0, or a capsule is shorter than its diameter.
  void Validate() const;
};

/// A convex surface of revolution about the tool axis: a core segment z ∈ [z0, z1] carrying a
/// disc of radius a, grown by a ball of radius b. The tool itself and its aura (the tool grown
/// outward by δ) are both of this form:
///   cylinder body: a = r, b = 0;      cylinder aura: a = r, b = δ;      core [0, L]
///   capsule body:  a = 0, b = r;      capsule aura:  a = 0, b = r + δ;  core [r, L − r]
/// Its meridian, walked from the bottom pole to the top pole, is: bottom disc (length a), bottom
/// rim (quarter circle of radius b), side (radius a + b, length z1 − z0), top rim, top disc.
struct RevolutionProfile {
  double z0 = 0.0;
  double z1 = 0.0;
  double a = 0.0;
  double b = 0.0;

  /// Point and outward unit normal at meridian arc length s ∈ [0, length()] and azimuth θ.
  void PointAt(double s, double theta, Vec3* p_T, Vec3* n_T) const;
  double length() const;
  /// Surface area of the part of the surface with meridian arc length below s (m²).
  double AreaBelow(double s) const;
  double area() const { return AreaBelow(length()); }
  /// The surface point where the support function in direction d is attained (d ≠ 0); ties
  /// (d ⟂ a face) resolve to the face's centre. The outward normal there is d/|d|.
  Vec3 SupportPoint(const Vec3& d) const;
};

/// The profile of the tool grown outward by aura_m ≥ 0 (aura_m = 0 gives the tool's surface).
RevolutionProfile AuraProfile(const ToolShape& tool, double aura_m);

}  // namespace hapnav::haptics
