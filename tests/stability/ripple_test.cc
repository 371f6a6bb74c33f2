// Sliding along a wall at constant depth, the force should not ripple (docs/design.md §7 ripple).

#include <gtest/gtest.h>

#include <iostream>

#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

// On the exact plane every satellite keeps its depth while sliding parallel to it, so the
// max-normal force is constant: ripple 0 up to rounding.
TEST(RippleStability, MaxNormalHasNoRippleOnAnExactWall) {
  RegionConfig base;
  base.voxelised = false;
  EXPECT_LT(Ripple(ForceModelKind::kMaxNormal, PaperConfig(), MakeProbeRegions(base)), 1e-9);
}

// On a voxelised wall that is not aligned with the grid, the staircase of the binary voxels
// shows through the distance field; hapnav's requirement is ≤ 2 % for the paper's model at the
// default voxel size. The other models are reported, not bounded.
TEST(RippleStability, MaxNormalRippleOnAnObliqueVoxelWallIsAtMostTwoPercent) {
  RegionConfig base;
  base.voxel_size_m = kVoxel;
  const ProbeRegions regions = MakeProbeRegions(base);
  const double ripple = Ripple(ForceModelKind::kMaxNormal, PaperConfig(), regions);
  EXPECT_LE(ripple, 0.02);
  for (ForceModelKind kind : AllForceModels()) {
    const double r = Ripple(kind, PaperConfig(), regions);
    std::cout << "ripple on the oblique voxel wall: " << ToString(kind) << " " << r << '\n';
    ::testing::Test::RecordProperty(std::string("ripple_") + std::string(ToString(kind)), std::to_string(r));
  }
}

// The scenarios' untouchable fields get one pass of the [1 2 1]/4 filter by default
// (haptics.field_smoothing). The filter reproduces a linear field exactly, so on the oblique
// wall it keeps the wall's distance and removes only the staircase of the binary voxels, the
// source of the ripple: every model's ripple must drop, and the paper's model must stay within
// its 2 % with it.
TEST(RippleStability, OneSmoothingPassLowersTheRippleOnAnObliqueVoxelWall) {
  RegionConfig raw;
  raw.voxel_size_m = kVoxel;
  RegionConfig smoothed = raw;
  smoothed.smoothing_passes = 1;
  const ProbeRegions raw_regions = MakeProbeRegions(raw);
  const ProbeRegions smoothed_regions = MakeProbeRegions(smoothed);
  for (ForceModelKind kind : {ForceModelKind::kMaxNormal, ForceModelKind::kSum, ForceModelKind::kMean}) {
    const double before = Ripple(kind, PaperConfig(), raw_regions);
    const double after = Ripple(kind, PaperConfig(), smoothed_regions);
    std::cout << "ripple on the oblique voxel wall, " << ToString(kind) << ": raw " << before << ", one pass " << after
              << '\n';
    EXPECT_LT(after, before) << ToString(kind);
    if (kind == ForceModelKind::kMaxNormal) {
      EXPECT_LE(after, 0.02);
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics::stability
