// Paper §3-3: the max-normal force "is independent from 3D shape of untouchable region".

#include <gtest/gtest.h>

#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

constexpr double kDepth = 0.25 * mm;  // the tool's surface this far inside each shape

// Head-on, cube26 has a satellite exactly on the line of deepest approach for every shape (the
// bottom satellite for plane, sphere and nerve; bottom and mid-side for the corner), so its depth
// is δ + 0.25 mm for all four: the max-normal |F| is k(δ + depth) exactly on analytic fields.
TEST(ShapeStability, MaxNormalAgreesAcrossShapesOnAnalyticFields) {
  const HapticsConfig config = PaperConfig();
  const double expected = kStiffness * (config.layout.aura_m + kDepth);
  ProbeConfig settings;
  settings.depth_m = kDepth;
  RegionConfig base;
  base.voxelised = false;
  const Spread s = ShapeSpread(ForceModelKind::kMaxNormal, config, MakeProbeRegions(base), settings);
  for (double f : s.magnitudes) EXPECT_NEAR(f, expected, 1e-9 * expected);
  EXPECT_NEAR(s.value, 1.0, 1e-9);
}

// On voxelised shapes each reading is off by at most the staircase error ε, so
// |F| ∈ k(X ± ε) and the spread is at most (X + ε)/(X − ε).
TEST(ShapeStability, MaxNormalAgreesAcrossVoxelisedShapesWithinTheVoxelError) {
  const HapticsConfig config = PaperConfig();
  const double x = config.layout.aura_m + kDepth;
  ProbeConfig settings;
  settings.depth_m = kDepth;
  RegionConfig base;
  base.voxel_size_m = kVoxel;
  const Spread s = ShapeSpread(ForceModelKind::kMaxNormal, config, MakeProbeRegions(base), settings);
  for (double f : s.magnitudes) EXPECT_NEAR(f, kStiffness * x, kStiffness * kVoxelError);
  EXPECT_LE(s.value, (x + kVoxelError) / (x - kVoxelError));
}

// The point-shell models depend on how many satellites a shape engages: the plane engages the
// whole bottom 3×3 of cube26, the 1 mm nerve (2 mm wide) only the column of three above its axis,
// whose side members are shallower than the centre one. So the sum on the plane exceeds the
// nerve's by at least the plane's six extra contacts, each at least as deep as the shallowest:
// more than twice as much. The mean divides by those counts and so also differs across shapes.
TEST(ShapeStability, SumAndMeanDependOnTheShape) {
  const HapticsConfig config = PaperConfig();
  ProbeConfig settings;
  settings.depth_m = kDepth;
  RegionConfig base;
  base.voxelised = false;
  const ProbeRegions regions = MakeProbeRegions(base);
  const Spread sum = ShapeSpread(ForceModelKind::kSum, config, regions, settings);
  const Spread mean = ShapeSpread(ForceModelKind::kMean, config, regions, settings);
  const Spread max_normal = ShapeSpread(ForceModelKind::kMaxNormal, config, regions, settings);
  EXPECT_GT(sum.value, 2.0);
  EXPECT_GT(sum.magnitudes[0], 2.0 * sum.magnitudes[2]);  // plane vs nerve
  EXPECT_GT(mean.value, max_normal.value + 0.05);         // a visible dependence, against exactly 1
}

}  // namespace
}  // namespace hapnav::haptics::stability
