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
#include <numbers>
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

// The tool moved straight from `start` to `end` (tool axis `axis`) in 5 µm steps (the curve
// command's 5 mm/s at 1 kHz).
RunMetrics RunPath(const Region& region, ForceModel& model, const std::vector<Vec3>& path, const Vec3& axis) {
  const Mat3 R_WT = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis.normalized()).toRotationMatrix();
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
  return ComputeRunMetrics(samples);
}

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
  Approach out;
  out.metrics = RunPath(region, model, sim::DefaultPath(shape, config.tool), sim::DefaultToolAxis(shape));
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

// The plane and the oblique wall at 0.1 mm: their sample boxes hold 16–18 M samples (about 0.75 GB
// while the field is built, 20 s each on the 2-core machine), so the asan stage leaves this out
// (tests/CMakeLists.txt); the compact regions above cover 0.1 mm there.
TEST(DirectionStability, MaxNormalIsSteadyOnVoxelPlanesAndObliqueWallsAtATenthOfAMillimetre) {
  for (RegionShape shape : {RegionShape::kPlane, RegionShape::kOblique}) {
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

// Off the sphere's axis (the tool axis vertical, 0.7–2.5 mm from the centre line): a satellite's
// stalk grazes the sphere, and on a voxel staircase it grazes terraces of φ, within a few µm of
// the level while the smoothed normal meets it at 20–30°. The near touch (StalkMarch,
// DistanceField::level_tolerance_m) keeps those readings from jumping as a terrace reaches the
// level (before it: 0.54–5.8 N/mm at 0.25 mm voxels, 1.0–5.1 N/mm at 0.1 mm). Bounds, at the
// shared default of one smoothing pass:
//  - magnitude: |F| = min(max_i|f_i|, |Σf_i|) changes by at most k·L per mm where every reading
//    it takes is L-Lipschitz along the path (L the field's bound, ≤ 2.07 here: k·L ≤ 0.73 N/mm);
//  - direction: off the axis, satellites enter the aura one by one while the net force is small,
//    and Σf turns by the angle between their normals — the max-normal rule itself does this on
//    the exact sphere (49–172 °/mm on these paths). The voxel normals move those onsets but do
//    not add switches of their own: the stated bound is twice the exact field's jitter on the
//    same path;
//  - the whole step: |ΔF| ≤ |Δ|F|| + |F|·Δθ, so jump ≤ k·L + peak·(jitter bound in rad/mm).
//  At 0.1, 0.25 and 0.5 mm voxels. At 1 mm, a third of the sphere's radius, two of the five paths
//  turn faster than that (212 and 151 °/mm against 80 and 49 on the exact sphere; their jumps stay
//  within the bound): not asserted (docs/force-models.md).
TEST(DirectionStability, MaxNormalOffTheSpheresAxisOnVoxelsTurnsNoMoreThanTwiceAsFastAsOnTheExactSphere) {
  const HapticsConfig config = PaperConfig();
  const Vec3 axis = Vec3::UnitZ();
  for (const Vec3& offset : {Vec3(2 * mm, 0.5 * mm, 0), Vec3(1 * mm, 0, 0), Vec3(1.5 * mm, 1 * mm, 0),
                             Vec3(2.5 * mm, 0, 0), Vec3(0.7 * mm, 0.7 * mm, 0)}) {
    const std::vector<Vec3> path = {offset + Vec3(0, 0, 8 * mm), offset + Vec3(0, 0, -1 * mm)};
    RegionConfig exact_config;
    exact_config.shape = RegionShape::kSphere;
    exact_config.voxelised = false;
    const Region exact = MakeRegion(exact_config);
    ForceModel exact_model = MakeForceModel(ForceModelKind::kMaxNormal, config);
    const RunMetrics on_exact = RunPath(exact, exact_model, path, axis);
    for (double voxel : {0.1 * mm, 0.25 * mm, 0.5 * mm}) {
      RegionConfig o;
      o.shape = RegionShape::kSphere;
      o.voxelised = true;
      o.voxel_size_m = voxel;
      o.padding_m = 3 * mm;
      o.smoothing_passes = 1;
      const Region region = MakeRegion(o);
      ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
      const RunMetrics m = RunPath(region, model, path, axis);
      const double L = region.field->lipschitz_bound();
      const double jitter_bound = 2.0 * on_exact.jitter_deg_per_mm;
      const double jump_bound = kStiffness * mm * L + m.peak_N * jitter_bound * std::numbers::pi / 180.0;
      SCOPED_TRACE(testing::Message() << "offset " << offset.transpose() / mm << " mm, voxel " << voxel / mm
                                      << " mm: jitter " << m.jitter_deg_per_mm << " deg/mm (exact "
                                      << on_exact.jitter_deg_per_mm << "), jump " << m.jump_N_per_mm << " N/mm (exact "
                                      << on_exact.jump_N_per_mm << ", bound " << jump_bound << ")");
      EXPECT_GT(m.peak_N, 0.1);
      EXPECT_LE(m.jitter_deg_per_mm, jitter_bound);
      EXPECT_LE(m.jump_N_per_mm, jump_bound);
    }
  }
}

// The gap and the corner have medial planes, where max_normal's satellites switch sides and its
// metrics are large on the exact field itself (the gap's net force falls steeply as the two
// nerves' contributions cancel; the corner's direction turns with the side that dominates). On
// the voxel fields the same switches happen where the voxel readings put them. Bounds, at 0.1 and
// 0.25 mm voxels:
//  - jitter ≤ max(20 °/mm, twice the exact field's on the same path) — the switches move, they
//    are not multiplied (stated, as off the sphere's axis);
//  - jump ≤ the exact field's + 2·k·L: each of the two opposed objects' contributions changes by
//    at most k·L per mm on the voxel field (L its Lipschitz bound), so the net limit |Σf| and the
//    largest |f_i| move by at most that much more than on the exact field, once per object.
TEST(DirectionStability, MaxNormalOnTheVoxelGapAndCornerIsNoLessSteadyThanTheMedialPlanesAllow) {
  const HapticsConfig config = PaperConfig();
  for (RegionShape shape : {RegionShape::kGap, RegionShape::kCorner}) {
    const std::vector<Vec3> path = sim::DefaultPath(shape, config.tool);
    const Vec3 axis = sim::DefaultToolAxis(shape);
    RegionConfig exact_config;
    exact_config.shape = shape;
    exact_config.voxelised = false;
    const Region exact = MakeRegion(exact_config);
    ForceModel exact_model = MakeForceModel(ForceModelKind::kMaxNormal, config);
    const RunMetrics on_exact = RunPath(exact, exact_model, path, axis);
    for (double voxel : {0.1 * mm, 0.25 * mm}) {
      for (int smoothing : {0, 1}) {
        RegionConfig o;
        o.shape = shape;
        o.voxelised = true;
        o.voxel_size_m = voxel;
        o.padding_m = 3 * mm;
        o.smoothing_passes = smoothing;
        const Region region = MakeRegion(o);
        ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
        const RunMetrics m = RunPath(region, model, path, axis);
        const double L = region.field->lipschitz_bound();
        const double jitter_bound = std::max(kJitterBound_deg_per_mm, 2.0 * on_exact.jitter_deg_per_mm);
        const double jump_bound = on_exact.jump_N_per_mm + 2.0 * kStiffness * mm * L;
        SCOPED_TRACE(testing::Message() << ToString(shape) << " at " << voxel / mm << " mm, smoothing " << smoothing
                                        << ": jitter " << m.jitter_deg_per_mm << " deg/mm (exact "
                                        << on_exact.jitter_deg_per_mm << "), jump " << m.jump_N_per_mm
                                        << " N/mm (exact " << on_exact.jump_N_per_mm << ", bound " << jump_bound
                                        << ")");
        EXPECT_GT(m.peak_N, 0.1);
        EXPECT_LE(m.jitter_deg_per_mm, jitter_bound);
        EXPECT_LE(m.jump_N_per_mm, jump_bound);
      }
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics::stability
