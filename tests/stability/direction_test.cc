// Steady direction on voxel fields (DESIGN §7 jitter and jump): the paper's model on voxelised
// planes, oblique walls, spheres, nerves, the gap and the corner, at 0.1–1 mm voxels, with and
// without smoothing of φ, along each region's head-on approach (the curve command's default).
//
// Bounds. Where the exact field is smooth, the exact max_normal force moves at most k per mm of
// travel along the approach (one satellite's depth grows at most as fast as the tool moves) and
// turns by the exact normal's own curvature only: on these regions ≤ 0.35 N/mm and a few °/mm.
// A voxel field adds the staircase: φ within √3h/2 of the true distance (docs/force-models.md),
// and normals from φ smoothed over 4 passes. hapnav's stated bounds are 20 °/mm of direction
// jitter and 2k = 0.7 N/mm of magnitude jump on these approaches, which leave the staircase a
// factor of 2 on the jump and several on the jitter (measured 1–5 °/mm and 0.35–0.45 N/mm).
// The corner's and gap's exact fields are not smooth (medial planes): there the jump bound is
// 2k as well, the jitter bound applies once the force exceeds 0.1 N (below it the direction of a
// few grazing satellites is not a force a hand feels).

#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "haptics/stability_metrics.h"
#include "sim/curve_runner.h"
#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

struct Approach {
  RunMetrics metrics;
  double jitter_above_0_1N = 0.0;
};

Approach RunApproach(RegionShape shape, double voxel_m, int smoothing) {
  RegionOptions o;
  o.shape = shape;
  o.voxelised = voxel_m > 0.0;
  o.voxel_size_m = voxel_m > 0.0 ? voxel_m : kVoxel;
  o.padding_m = 3 * mm;
  o.smoothing_passes = smoothing;
  const Region region = MakeRegion(o);
  const HapticsConfig config = PaperConfig();
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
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
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const Vec3& a = samples[k - 1].force_W;
    const Vec3& b = samples[k].force_W;
    const double travel_mm = (samples[k].p_WTo - samples[k - 1].p_WTo).norm() / mm;
    if (a.norm() < 0.1 || b.norm() < 0.1 || travel_mm <= 0.0) continue;
    out.jitter_above_0_1N = std::max(out.jitter_above_0_1N, Degrees(std::atan2(a.cross(b).norm(), a.dot(b))) / travel_mm);
  }
  return out;
}

constexpr double kJitterBound_deg_per_mm = 20.0;
constexpr double kJumpBound_N_per_mm = 2.0 * kStiffness * mm;  // 2k

void ExpectSteady(RegionShape shape, double voxel_m, int smoothing) {
  const Approach a = RunApproach(shape, voxel_m, smoothing);
  const bool smooth_exact_field = shape != RegionShape::kCorner && shape != RegionShape::kGap;
  const double jitter = smooth_exact_field ? a.metrics.jitter_deg_per_mm : a.jitter_above_0_1N;
  std::cout << ToString(shape) << " at " << voxel_m / mm << " mm, smoothing " << smoothing << ": jitter " << jitter
            << " deg/mm, jump " << a.metrics.jump_N_per_mm << " N/mm, peak " << a.metrics.peak_N << " N\n";
  EXPECT_GT(a.metrics.peak_N, 0.1);  // the approach reached the region
  EXPECT_LE(jitter, kJitterBound_deg_per_mm);
  EXPECT_LE(a.metrics.jump_N_per_mm, kJumpBound_N_per_mm);
}

TEST(DirectionStability, MaxNormalIsSteadyOnEveryVoxelRegionAtQuarterMillimetreVoxels) {
  for (RegionShape shape : {RegionShape::kPlane, RegionShape::kOblique, RegionShape::kSphere, RegionShape::kCylinder,
                            RegionShape::kGap, RegionShape::kCorner}) {
    for (int smoothing : {0, 1}) {
      SCOPED_TRACE(std::string(ToString(shape)) + ", smoothing " + std::to_string(smoothing));
      ExpectSteady(shape, 0.25 * mm, smoothing);
    }
  }
}

TEST(DirectionStability, MaxNormalIsSteadyOnEveryVoxelRegionAtOneMillimetreVoxels) {
  for (RegionShape shape : {RegionShape::kPlane, RegionShape::kOblique, RegionShape::kSphere, RegionShape::kCylinder,
                            RegionShape::kGap, RegionShape::kCorner}) {
    for (int smoothing : {0, 1}) {
      SCOPED_TRACE(std::string(ToString(shape)) + ", smoothing " + std::to_string(smoothing));
      ExpectSteady(shape, 1 * mm, smoothing);
    }
  }
}

// 0.1 mm voxels on the compact regions (the oblique wall's sample box at 0.1 mm is 18 M samples;
// the curve command measures it, docs/force-models.md).
TEST(DirectionStability, MaxNormalIsSteadyOnCompactVoxelRegionsAtATenthOfAMillimetre) {
  for (RegionShape shape : {RegionShape::kSphere, RegionShape::kCylinder}) {
    for (int smoothing : {0, 1}) {
      SCOPED_TRACE(std::string(ToString(shape)) + ", smoothing " + std::to_string(smoothing));
      ExpectSteady(shape, 0.1 * mm, smoothing);
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics::stability
