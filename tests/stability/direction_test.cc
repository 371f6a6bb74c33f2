// Steady direction on voxel fields (docs/design.md §7 jitter and jump), along each region's head-on
// approach (the curve command's default), at 0.1–1 mm voxels, with and without smoothing of φ.
//
// Bounds. One object's contribution g(x) n changes in magnitude at most k·L per mm of travel, L
// the field's Lipschitz bound: ≤ √3 for the samples of an exact distance field, and the zero-level
// hold's offset adds its slope near convex voxel features (docs/force-models.md): √3·k = 0.61 N/mm
// for k = 0.35 N/mm, and any field with L ≤ 2 stays within hapnav's stated bound of 2k = 0.7 N/mm.
// Its direction turns with the normal, which on a voxel field comes from φ smoothed over 4 passes;
// the stated bound is 20 °/mm (measured 0–7 °/mm). Both hold for max_normal where the exact field is smooth (plane, oblique
// wall, sphere, nerve). The gap and the corner have medial planes: there max_normal's satellites
// switch sides and its metrics are large on the exact field itself (jump 7.9 N/mm on the gap,
// jitter 98 °/mm at the corner), and the voxel fields make them larger. The continuous aura reads
// one minimum per object, its magnitude Lipschitz in the tool's position, and blends its direction
// over the sample points within 1 mm of that minimum (ForceModel::kContinuousAuraBlend_m), so the
// direction turns continuously where the minimum passes from one point to another, on a medial
// plane too: the 20 °/mm bound holds for it on every region, the gap and the corner included,
// and two opposed objects change the net force by at most 2·k·L ≤ 2√3·k per mm, bounded by 4k.

#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "haptics/stability_metrics.h"
#include "sim/curve/curve_runner.h"
#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

struct Approach {
  RunMetrics metrics;
};

Approach RunApproach(RegionShape shape, double voxel_m, int smoothing, ForceModelKind kind) {
  RegionConfig o;
  o.shape = shape;
  o.voxelised = voxel_m > 0.0;
  o.voxel_size_m = voxel_m > 0.0 ? voxel_m : kVoxel;
  o.padding_m = 3 * mm;
  o.smoothing_passes = smoothing;
  const Region region = MakeRegion(o);
  const HapticsConfig config = PaperConfig();
  ForceModel model = MakeForceModel(kind, config);
  const std::vector<Vec3> path = sim::DefaultPath(shape, config.tool);
  const Vec3 axis = sim::DefaultToolAxis(shape).normalized();
  const Mat3 R_WT = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis).toRotationMatrix();
  // 5 µm steps (the curve command's 5 mm/s at 1 kHz).
  std::vector<RunSample> samples;
  for (std::size_t leg = 0; leg + 1 < path.size(); ++leg) {
    const int steps = static_cast<int>(std::ceil((path[leg + 1] - path[leg]).norm() / 5e-6));
    for (int s = 0; s < steps; ++s) {
      const Vec3 tip = path[leg] + (path[leg + 1] - path[leg]) * (double(s) / steps);
      const ForceResult r = model.Evaluate(TipAt(tip, R_WT), *region.field);
      EXPECT_FALSE(r.fault);
      samples.push_back(RunSample{double(samples.size()) * 1e-3, tip, r.force_W, 0.0, R_WT});
    }
  }
  Approach out;
  out.metrics = ComputeRunMetrics(samples);
  return out;
}

constexpr double kJitterBound_deg_per_mm = 20.0;
constexpr double kJumpBound_N_per_mm = 2.0 * kStiffness * mm;         // 2k
constexpr double kOpposedJumpBound_N_per_mm = 4.0 * kStiffness * mm;  // 4k ≥ 2√3·k

void ExpectSteady(RegionShape shape, double voxel_m, int smoothing, ForceModelKind kind) {
  const Approach a = RunApproach(shape, voxel_m, smoothing, kind);
  const bool opposed = shape == RegionShape::kGap || shape == RegionShape::kCorner;
  std::cout << ToString(kind) << " on " << ToString(shape) << " at " << voxel_m / mm << " mm, smoothing " << smoothing
            << ": jitter " << a.metrics.jitter_deg_per_mm << " deg/mm, jump " << a.metrics.jump_N_per_mm
            << " N/mm, peak " << a.metrics.peak_N << " N\n";
  EXPECT_GT(a.metrics.peak_N, 0.1);  // the approach reached the region
  EXPECT_LE(a.metrics.jitter_deg_per_mm, kJitterBound_deg_per_mm);
  EXPECT_LE(a.metrics.jump_N_per_mm, opposed ? kOpposedJumpBound_N_per_mm : kJumpBound_N_per_mm);
}

constexpr RegionShape kSmoothRegions[] = {RegionShape::kPlane, RegionShape::kOblique, RegionShape::kSphere,
                                          RegionShape::kCylinder};

TEST(DirectionStability, MaxNormalIsSteadyOnSmoothVoxelRegions) {
  for (double voxel : {0.25 * mm, 1 * mm}) {
    for (RegionShape shape : kSmoothRegions) {
      for (int smoothing : {0, 1}) {
        SCOPED_TRACE(std::string(ToString(shape)) + " at " + std::to_string(voxel / mm) + " mm, smoothing " +
                     std::to_string(smoothing));
        ExpectSteady(shape, voxel, smoothing, ForceModelKind::kMaxNormal);
      }
    }
  }
}

// 0.1 mm voxels on the compact regions (the oblique wall's sample box at 0.1 mm is 18 M samples;
// docs/force-models.md gives its figures from the curve command).
TEST(DirectionStability, MaxNormalIsSteadyOnCompactVoxelRegionsAtATenthOfAMillimetre) {
  for (RegionShape shape : {RegionShape::kSphere, RegionShape::kCylinder}) {
    for (int smoothing : {0, 1}) {
      SCOPED_TRACE(std::string(ToString(shape)) + ", smoothing " + std::to_string(smoothing));
      ExpectSteady(shape, 0.1 * mm, smoothing, ForceModelKind::kMaxNormal);
    }
  }
}

TEST(DirectionStability, TheContinuousAuraIsSteadyOnEveryVoxelRegionIncludingTheGapAndTheCorner) {
  for (double voxel : {0.25 * mm, 1 * mm}) {
    for (RegionShape shape : {RegionShape::kPlane, RegionShape::kOblique, RegionShape::kSphere, RegionShape::kCylinder,
                              RegionShape::kGap, RegionShape::kCorner}) {
      for (int smoothing : {0, 1}) {
        SCOPED_TRACE(std::string(ToString(shape)) + " at " + std::to_string(voxel / mm) + " mm, smoothing " +
                     std::to_string(smoothing));
        ExpectSteady(shape, voxel, smoothing, ForceModelKind::kContinuousAura);
      }
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics::stability
