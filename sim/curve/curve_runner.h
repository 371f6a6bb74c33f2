#pragma once
// The force-comparison run behind `hapnav curve` (the paper's Fig. 6): the tool moves along a
// polyline at constant speed, sampled at a fixed rate, against one untouchable region, and every
// selected force model is evaluated on the same samples.

#include <string>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/region_library.h"
#include "haptics/stability_metrics.h"
#include "haptics/stability_probes.h"
#include "haptics/voxel_distance_field.h"

namespace hapnav::sim {

struct CurveConfig {
  haptics::RegionShape region = haptics::RegionShape::kCylinder;
  /// Voxel size of the voxelised region (m); 0 uses the exact analytic shape.
  double voxel_size_m = 0.25e-3;
  int smoothing_passes = haptics::kDefaultFieldSmoothingPasses;
  haptics::HapticsConfig haptics;
  std::vector<haptics::ForceModelKind> models;  ///< empty = all eight
  /// Tool-tip positions of the polyline (world, m); empty = the region's default approach.
  std::vector<haptics::Vec3> path_W;
  /// The tool's shaft direction in the world (tip at −axis); zero = the region's default.
  haptics::Vec3 tool_axis_W = haptics::Vec3::Zero();
  double speed_m_per_s = 5e-3;
  double rate_hz = 1000.0;

  /// Throws std::invalid_argument "CurveConfig: FIELD must be RULE, got VALUE" for a negative or
  /// non-finite voxel size, negative smoothing, a speed or rate that is not finite and > 0, a
  /// non-finite tool axis or path point, a path of one point, or a negative margin.
  void Validate() const;
};

/// The default approach of each region: straight at its surface, head-on, ending with the tool's
/// surface 0.5 mm inside (1 mm into the gap between the nerves).
std::vector<haptics::Vec3> DefaultPath(haptics::RegionShape region, const haptics::ToolShape& tool);
haptics::Vec3 DefaultToolAxis(haptics::RegionShape region);

/// Per-model output of a run.
struct ModelTrace {
  haptics::ForceModelKind kind;
  std::vector<haptics::ForceResult> results;  ///< one per sample
  haptics::RunMetrics run_metrics;
  haptics::Spread count_spread;
  haptics::Spread shape_spread;
  double ripple = 0.0;
  double loop_energy_J = 0.0;
};

struct CurveResult {
  std::vector<double> t_s;
  std::vector<haptics::Pose> X_WT;
  std::vector<double> tool_distance_m;  ///< exact distance from the tool surface to the region
  std::vector<ModelTrace> models;
  int region_objects = 0;
  std::size_t region_voxels = 0;
};

/// Validates the config (CurveConfig::Validate) and runs it.
CurveResult RunCurve(const CurveConfig& config);

}  // namespace hapnav::sim
