// The Voxmap-PointShell point shell (MakePointShell) and the surface models' tangent-plane force
// (McNeely et al. 1999; force_model.h, "Point shells").

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "haptics/analytic_fields.h"
#include "haptics/force_model.h"
#include "haptics/region_library.h"
#include "haptics/satellite_layout.h"
#include "haptics/tool_shape.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;
constexpr double k = 350.0;  // HapticsConfig's default mapping, N/m

Pose TipAt(const Vec3& p) {
  Pose X = Pose::Identity();
  X.translation() = p;
  return X;
}

ToolShape Tool(ToolShapeKind kind) {
  ToolShape tool;
  tool.kind = kind;
  tool.radius_m = 1 * mm;
  tool.length_m = 10 * mm;
  return tool;
}

class PointShellOnTool : public ::testing::TestWithParam<ToolShapeKind> {};

TEST_P(PointShellOnTool, HasAPointPerSpacingSquaredOfSurfaceAllOnTheSurface) {
  const ToolShape tool = Tool(GetParam());
  const RevolutionProfile body = AuraProfile(tool, 0.0);
  for (double spacing : {1.0 * mm, 0.25 * mm, 0.1 * mm}) {
    const SatelliteSet shell = MakePointShell(tool, spacing);
    EXPECT_EQ(shell.points.size(), static_cast<std::size_t>(std::ceil(body.area() / (spacing * spacing))));
    EXPECT_EQ(shell.aura_m, 0.0);
    for (const Satellite& p : shell.points) {
      // On the body: the support function of the convex body in the point's normal direction is
      // attained at the point itself (rounding only).
      EXPECT_NEAR(p.n_T.norm(), 1.0, 1e-12);
      EXPECT_NEAR(body.SupportPoint(p.n_T).dot(p.n_T), p.p_T.dot(p.n_T), 1e-12);
      EXPECT_TRUE(p.root_T.isApprox(p.p_T, 1e-15));
    }
  }
}

TEST_P(PointShellOnTool, CoversTheWholeSurfaceTipIncludedAtItsSpacing) {
  // One point per s² of area, placed area-uniformly: no point of the surface should be farther
  // than s from its nearest shell point (a square lattice of cell s² leaves at most s/√2, a
  // hexagonal one 0.62 s; s allows for the spiral's seams where the meridian changes face).
  const ToolShape tool = Tool(GetParam());
  const RevolutionProfile body = AuraProfile(tool, 0.0);
  const double spacing = 0.5 * mm;
  const SatelliteSet shell = MakePointShell(tool, spacing);
  int at_tip = 0;  // the tool's tip is the frame origin
  for (const Satellite& p : shell.points) at_tip += p.p_T.norm() <= spacing;
  EXPECT_GT(at_tip, 0) << "no point near the tip";
  constexpr int kMeridian = 120, kAzimuth = 60;
  double worst = 0.0;
  for (int i = 0; i <= kMeridian; ++i) {
    for (int j = 0; j < kAzimuth; ++j) {
      Vec3 q, n;
      body.PointAt(body.length() * i / kMeridian, 2.0 * std::numbers::pi * j / kAzimuth, &q, &n);
      double nearest = 1e9;
      for (const Satellite& p : shell.points) nearest = std::min(nearest, (p.p_T - q).norm());
      worst = std::max(worst, nearest);
    }
  }
  EXPECT_LE(worst, spacing);
}

INSTANTIATE_TEST_SUITE_P(Tools, PointShellOnTool, ::testing::Values(ToolShapeKind::kCylinder, ToolShapeKind::kCapsule));

TEST(PointShell, RefusesABadOrTooFineSpacing) {
  const ToolShape tool = Tool(ToolShapeKind::kCylinder);
  for (double bad : {0.0, -1e-3, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(MakePointShell(tool, bad), std::invalid_argument);
  // 69 mm² of tool at 1 µm would be 6.9e7 points.
  try {
    MakePointShell(tool, 1e-6);
    FAIL() << "a 1 µm shell was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coarser"), std::string::npos) << e.what();
  }
}

TEST(PointShellForce, HeadOnIntoAPlaneIsTheDepthOfEveryTipPoint) {
  HapticsConfig config;
  config.pointshell_spacing_m = 0.25 * mm;
  const PlaneField plane(Vec3::Zero(), Vec3::UnitZ());
  const Pose X = TipAt(Vec3(0, 0, -0.3 * mm));
  ForceModel sum = MakeForceModel(ForceModelKind::kSurfaceSum, config);
  ForceModel mean = MakeForceModel(ForceModelKind::kSurfaceMean, config);
  // Every point below z = 0 facing the plane (normal −z: the tip disc) is 0.3 mm deep; the side
  // points below the plane face sideways (n·s = 0) and add nothing.
  int tip_points = 0;
  for (const Satellite& p : sum.satellites().points) tip_points += (X * p.p_T).z() < 0.0 && p.n_T.z() < -0.5;
  ASSERT_GT(tip_points, 10);
  const ForceResult r = sum.Evaluate(X, plane);
  EXPECT_EQ(r.contacts, tip_points);
  EXPECT_NEAR(r.force_W.z(), tip_points * k * 0.3 * mm, 1e-9);
  EXPECT_NEAR(r.force_W.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(mean.Evaluate(X, plane).force_W.z(), k * 0.3 * mm, 1e-12);
  // Above the plane nothing is felt: no pre-contact force.
  EXPECT_EQ(sum.Evaluate(TipAt(Vec3(0, 0, 0.01 * mm)), plane).force_W.norm(), 0.0);
}

TEST(PointShellForce, AnObliqueWallPushesAlongTheToolsOwnNormalsByTheTangentPlaneDepth) {
  // VPS's force direction is the point shell's inward normal, its depth the distance below the
  // tangent plane ⟂ that normal through the nearest surface point: −φ·cos θ for a plane tilted by
  // θ. The expected force is summed here from the shell and the plane alone.
  HapticsConfig config;
  config.pointshell_spacing_m = 0.25 * mm;
  const Vec3 normal = Vec3(0.3, 0.0, 1.0).normalized();
  const PlaneField wall(Vec3::Zero(), normal);
  const Pose X = TipAt(Vec3(0, 0, -0.2 * mm));
  ForceModel sum = MakeForceModel(ForceModelKind::kSurfaceSum, config);
  Vec3 expected = Vec3::Zero();
  for (const Satellite& p : sum.satellites().points) {
    const double phi = (X * p.p_T).dot(normal);
    const Vec3 inward = -p.n_T;
    const double depth = -phi * std::max(0.0, normal.dot(inward));
    if (phi < 0.0 && depth > 0.0) expected += k * depth * inward;
  }
  const ForceResult r = sum.Evaluate(X, wall);
  ASSERT_GT(expected.norm(), 0.0);
  EXPECT_TRUE(r.force_W.isApprox(expected, 1e-9)) << r.force_W.transpose() << " vs " << expected.transpose();
}

TEST(PointShellForce, TheVoxelNerveIsFeltHeadOn) {
  // The bundled head-on approach ends with the tip 0.5 mm into the voxelised 1 mm nerve (axis
  // along x at z = −1 mm). Tip points within s = 0.25 mm of the nerve's top line are at least
  // 0.5 − (1 − √(1 − 0.25²)) = 0.468 mm deep; the field's zero level may sit up to 0.31 s inside
  // the voxels at a convex edge (docs/force-models.md), so each reads ≥ 0.39 mm: the sum is at
  // least one point's k·0.39 mm, the mean positive, both pushing the tool back up (+z) within a
  // few degrees (the tip disc's points all push along +z; side points add little sideways).
  const Region nerve = MakeRegion(RegionConfig{});
  HapticsConfig config;
  config.pointshell_spacing_m = 0.25 * mm;
  for (ForceModelKind kind : {ForceModelKind::kSurfaceSum, ForceModelKind::kSurfaceMean}) {
    ForceModel model = MakeForceModel(kind, config);
    const ForceResult r = model.Evaluate(TipAt(Vec3(0, 0, -0.5 * mm)), *nerve.field);
    EXPECT_GE(r.force_W.z(), kind == ForceModelKind::kSurfaceSum ? k * 0.39 * mm : 1e-6) << ToString(kind);
    EXPECT_GT(r.force_W.normalized().z(), std::cos(5.0 * std::numbers::pi / 180.0)) << ToString(kind);
    EXPECT_FALSE(r.fault);
  }
}

}  // namespace
}  // namespace hapnav::haptics
