#pragma once
// The probe metrics of docs/design.md §7, measured by placing the tool in standard configurations:
//   count spread  max/min |F| at one pose over N ∈ {6, 26, 98, 386} satellites
//   shape spread  max/min |F| at equal penetration into plane, sphere, 1 mm cylinder, corner
//   ripple        std/mean |F| sliding along the oblique wall at constant depth
//   loop energy   |∮ F·dx| around a small closed loop (0 for a conservative field)

#include <array>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/region_library.h"

namespace hapnav::haptics {

/// Regions the shape and ripple probes use, built once (voxelised or analytic alike).
struct ProbeRegions {
  Region plane, sphere, cylinder, corner, oblique;
};
/// `base` gives voxelisation, voxel size, padding and smoothing; its shape is ignored.
ProbeRegions MakeProbeRegions(const RegionConfig& base);

struct ProbeConfig {
  double depth_m = 0.25e-3;  ///< how far the tool's surface is inside the region
  std::array<int, 4> counts = {6, 26, 98, 386};
  double ripple_length_m = 6e-3;  ///< sliding distance
  int ripple_samples = 600;
  double loop_radius_m = 0.5e-3;
  int loop_steps = 2000;
};

/// The tool pose that puts the tool's surface `depth_m` inside `shape` head-on (tool axis along the
/// surface normal, tip first; in the corner, 45° between its walls is not used: the tool stands on
/// the floor touching the wall with its side). Throws std::invalid_argument for kGap.
Pose HeadOnPose(RegionShape shape, const ToolShape& tool, double depth_m);

/// A value and the per-case magnitudes it was computed from.
struct Spread {
  double value = 1.0;              ///< max/min; +∞ when some case gives no force
  std::vector<double> magnitudes;  ///< N, in the order of the cases
};

/// |F| at pose X_WT for fibonacci layouts (surface layouts for the surface models) of each count.
/// The tip probe has one point whatever N is: its spread is 1 by definition.
Spread CountSpread(ForceModelKind kind, const HapticsConfig& config, const DistanceField& field, const Pose& X_WT,
                   const ProbeConfig& settings = {});
/// |F| at HeadOnPose for plane, sphere, cylinder and corner (in that order).
Spread ShapeSpread(ForceModelKind kind, const HapticsConfig& config, const ProbeRegions& regions,
                   const ProbeConfig& settings = {});
/// std/mean of |F| sliding along the oblique wall, tool head-on at constant depth. +∞ when the
/// mean is 0.
double Ripple(ForceModelKind kind, const HapticsConfig& config, const ProbeRegions& regions,
              const ProbeConfig& settings = {});
/// |∮ F·dx| (J) around a circle of radius settings.loop_radius_m centred at the tool origin of
/// X_WT, in the plane spanned by the world directions u and v (orthonormalised).
double LoopEnergy(ForceModelKind kind, const HapticsConfig& config, const DistanceField& field, const Pose& X_WT,
                  const Vec3& u, const Vec3& v, const ProbeConfig& settings = {});

/// The rotation whose z axis is `axis_W` (the tool's shaft direction, tip at −axis), with its x axis
/// chosen deterministically.
Mat3 RotationWithZAxis(const Vec3& axis_W);

}  // namespace hapnav::haptics
