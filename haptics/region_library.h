#pragma once
// The standard untouchable regions of the force comparison and the stability suite, each
// available as an exact analytic field or voxelised into a label volume (so the voxel path —
// label volume → objects → per-object distance fields — is exercised).
//
// World frame W, metres. Every region's surface passes through or near the origin and the tool
// approaches from +z:
//   plane     z < 0
//   sphere    radius 3 mm, centre (0, 0, −3 mm)
//   cylinder  a nerve of radius 1 mm along x, axis at z = −1 mm, x ∈ [−10, 10] mm
//   corner    concave 90°: {z < 0} ∪ {x < 0}
//   gap       two nerves of radius 1 mm along x, axes at y = ±2.5 mm, z = −1 mm
//             (3 mm between their surfaces: a 2 mm tool has 0.5 mm on either side)
//   oblique   a wall not aligned with any grid axis: n·p < 0, n ∝ (0.3, 0.2, 1)
// Voxelised regions are finite slabs of these (a few mm thick, ≥ 16 mm wide) whose border is
// far from where the tool works.

#include <memory>
#include <optional>
#include <string_view>

#include "haptics/distance_field.h"
#include "haptics/untouchable_field.h"

namespace hapnav::haptics {

enum class RegionShape { kPlane, kSphere, kCylinder, kCorner, kGap, kOblique };

std::string_view ToString(RegionShape shape);
std::optional<RegionShape> ParseRegionShape(std::string_view name);

inline constexpr double kNerveRadius_m = 1e-3;
inline constexpr double kSphereRadius_m = 3e-3;
inline constexpr double kGapNerveOffset_m = 2.5e-3;

/// Unit normal of the oblique wall.
Vec3 ObliqueWallNormal();

struct RegionConfig {
  RegionShape shape = RegionShape::kCylinder;
  bool voxelised = true;
  double voxel_size_m = 0.25e-3;
  double padding_m = 3e-3;   ///< per-object field padding: ≥ the largest aura + margin (docs/design.md §5)
  int smoothing_passes = 0;  ///< see VoxelFieldConfig
};

struct Region {
  RegionShape shape = RegionShape::kPlane;
  bool voxelised = false;
  /// What the force models read: every object of the region, all marked untouchable.
  std::shared_ptr<UntouchableField> field;
  /// The exact analytic shape (for reference distances such as the onset metric).
  std::shared_ptr<const DistanceField> exact;
  std::size_t labelled_voxels = 0;  ///< 0 for analytic regions
  int object_count = 0;
};

/// Builds the region. Throws std::invalid_argument for a voxel size that is not finite and > 0
/// (when voxelised) or a negative padding.
Region MakeRegion(const RegionConfig& options);

}  // namespace hapnav::haptics
