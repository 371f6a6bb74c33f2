#pragma once
// Shared settings of the force-stability suite: the paper's setting (docs/design.md §4) and helpers.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "haptics/force_model.h"
#include "haptics/region_library.h"
#include "haptics/stability_probes.h"
#include "haptics/voxel_distance_field.h"

namespace hapnav::haptics::stability {

inline constexpr double mm = 1e-3;
inline constexpr double kStiffness = 350.0;  // N/m, the paper's y = 0.35 x [N, mm]
inline constexpr double kVoxel = 0.25e-3;    // the default voxel size
/// Staircase error of a distance field computed from binary voxels: the true surface lies within
/// half a voxel diagonal of the half-way zero level.
inline const double kVoxelError = 0.5 * std::sqrt(3.0) * kVoxel;

/// The paper's setting (HapticsConfig's defaults): cylinder tool r = 1 mm, 26 satellites (cube26)
/// on a 2 mm aura, k = 350 N/m, margin 0.
inline HapticsConfig PaperConfig() { return HapticsConfig{}; }

inline Region MakeTestRegion(RegionShape shape, bool voxelised) {
  RegionConfig o;
  o.shape = shape;
  o.voxelised = voxelised;
  o.voxel_size_m = kVoxel;
  o.padding_m = 3 * mm;
  return MakeRegion(o);
}

/// The fixed-point steps of a voxelised region's fields (the largest over its objects; 0 for an
/// analytic region): φ's (m) and the world gradient's (haptics/voxel_distance_field.h).
struct FieldSteps {
  double phi_m = 0.0;
  double gradient = 0.0;
};
inline FieldSteps StepsOf(const Region& region) {
  FieldSteps steps;
  for (int i = 0; i < region.field->object_count(); ++i) {
    if (const auto* voxels = dynamic_cast<const VoxelDistanceField*>(&region.field->field(i))) {
      steps.phi_m = std::max(steps.phi_m, voxels->phi_step_m());
      steps.gradient = std::max(steps.gradient, voxels->gradient_step());
    }
  }
  return steps;
}

inline Pose TipAt(const Vec3& p, const Mat3& R = Mat3::Identity()) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

inline double Degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace hapnav::haptics::stability
