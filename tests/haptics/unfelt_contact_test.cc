#include "haptics/unfelt_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "haptics/analytic_fields.h"
#include "haptics/tool_surface_distance.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;
constexpr double k = MappingFunction::kPaperStiffness_N_per_m;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Relative slack for "just below / just at the threshold": the owed force is one multiplication
// and one addition away from the values written here, a few ulps (≈ 1e-16 relative) each.
constexpr double kUlps = 1e-12;

Pose TipAt(const Vec3& p, const Mat3& R = Mat3::Identity()) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

TEST(UnfeltContactRule, OwesTheMappingAtMarginPlusAuraPlusDepth) {
  const UnfeltContactRule rule(MappingFunction::Linear(k), 0.3 * mm, 2 * mm);
  // k·(m + δ + d) = 350 N/m · 2.8 mm.
  EXPECT_NEAR(rule.OwedForce_N(0.5 * mm), k * 2.8e-3, 1e-15);
  // Out of contact nothing is owed: d = 0, d < 0 (outside) and NaN (a faulted pose).
  EXPECT_EQ(rule.OwedForce_N(0.0), 0.0);
  EXPECT_EQ(rule.OwedForce_N(-1 * mm), 0.0);
  EXPECT_EQ(rule.OwedForce_N(kNaN), 0.0);
}

TEST(UnfeltContactRule, HalfTheOwedForceIsTheThreshold) {
  const UnfeltContactRule rule(MappingFunction::Linear(k), 0.0, 2 * mm);
  const double d = 0.5 * mm;
  const double half = 0.5 * k * (2 * mm + d);  // ½·k·(δ + d) = 0.4375 N
  EXPECT_TRUE(rule.Unfelt(d, half * (1 - kUlps)));
  EXPECT_FALSE(rule.Unfelt(d, half * (1 + kUlps)));
  EXPECT_FALSE(rule.Unfelt(d, 10.0));
  EXPECT_TRUE(rule.Unfelt(d, 0.0));
  EXPECT_TRUE(rule.Unfelt(d, kNaN));  // a NaN force is never "felt"
  // No contact, no unfelt contact, whatever the force.
  for (double depth : {0.0, -0.1 * mm, kNaN}) {
    EXPECT_FALSE(rule.Unfelt(depth, 0.0)) << depth;
    EXPECT_FALSE(rule.Unfelt(depth, kNaN)) << depth;
  }
}

TEST(UnfeltContactRule, ASaturatingMappingOwesItsOwnSaturatedForce) {
  // g(x) = min(k x, 0.5 N): at d = 1 mm, k·(δ + d) = 1.05 N is beyond the saturation, so the
  // model owes 0.5 N, not the line's 1.05 N. A force of 0.3 N is felt (≥ 0.25 N) although it is
  // below half the line's value (0.525 N).
  const UnfeltContactRule rule(MappingFunction::SaturatingLinear(k, 0.5), 0.0, 2 * mm);
  EXPECT_NEAR(rule.OwedForce_N(1 * mm), 0.5, 1e-15);
  EXPECT_FALSE(rule.Unfelt(1 * mm, 0.3));
  EXPECT_TRUE(rule.Unfelt(1 * mm, 0.25 * (1 - kUlps)));
  // Below the saturation (k x < 0.5 N, x < 1.43 mm: only without an aura) it is the line.
  const UnfeltContactRule surface(MappingFunction::SaturatingLinear(k, 0.5), 0.0, 0.0);
  EXPECT_NEAR(surface.OwedForce_N(1 * mm), k * 1e-3, 1e-15);
}

TEST(UnfeltContactRule, ATableMappingOwesItsTableValue) {
  // (0, 0) → (1 mm, 0.1 N) → (3 mm, 1.1 N): the second segment's slope is 1 N / 2 mm = 500 N/m,
  // so at m + δ + d = 2 mm + 0.5 mm g = 0.1 + 500·1.5e-3 = 0.85 N, not the initial slope's
  // 100 N/m · 2.5 mm.
  const UnfeltContactRule rule(MappingFunction::Table({{1 * mm, 0.1}, {3 * mm, 1.1}}), 0.0, 2 * mm);
  EXPECT_NEAR(rule.OwedForce_N(0.5 * mm), 0.85, 1e-12);
  EXPECT_TRUE(rule.Unfelt(0.5 * mm, 0.425 * (1 - kUlps)));
  EXPECT_FALSE(rule.Unfelt(0.5 * mm, 0.425 * (1 + kUlps)));
}

TEST(UnfeltContactRule, SurfaceModelsAndTheTipProbeOweTheDepthAlone) {
  HapticsConfig config;  // the paper's: cube26, δ = 2 mm
  config.margin_m = 0.5 * mm;
  for (ForceModelKind kind : {ForceModelKind::kSurfaceSum, ForceModelKind::kSurfaceMean, ForceModelKind::kTipProbe}) {
    const UnfeltContactRule rule = UnfeltContactRule::For(MakeForceModel(kind, config));
    EXPECT_EQ(rule.aura_m(), 0.0) << ToString(kind);
    EXPECT_EQ(rule.margin_m(), 0.0) << ToString(kind);
    EXPECT_NEAR(rule.OwedForce_N(0.4 * mm), k * 0.4 * mm, 1e-15) << ToString(kind);  // g(d)
    EXPECT_TRUE(rule.Unfelt(0.4 * mm, 0.5 * k * 0.4 * mm * (1 - kUlps))) << ToString(kind);
    EXPECT_FALSE(rule.Unfelt(0.4 * mm, 0.5 * k * 0.4 * mm * (1 + kUlps))) << ToString(kind);
  }
  // The aura models keep the configuration's aura and margin: g(m + δ + d).
  for (ForceModelKind kind :
       {ForceModelKind::kMaxNormal, ForceModelKind::kSum, ForceModelKind::kVps10, ForceModelKind::kMean}) {
    const UnfeltContactRule rule = UnfeltContactRule::For(MakeForceModel(kind, config));
    EXPECT_EQ(rule.aura_m(), 2 * mm) << ToString(kind);
    EXPECT_EQ(rule.margin_m(), 0.5 * mm) << ToString(kind);
    EXPECT_NEAR(rule.OwedForce_N(0.4 * mm), k * 2.9 * mm, 1e-15) << ToString(kind);
  }
}

TEST(UnfeltContactRule, RefusesABadMarginOrAura) {
  EXPECT_THROW(UnfeltContactRule(MappingFunction(), -1e-3, 0.0), std::invalid_argument);
  EXPECT_THROW(UnfeltContactRule(MappingFunction(), 0.0, kNaN), std::invalid_argument);
  EXPECT_THROW(UnfeltContactRule(MappingFunction(), std::numeric_limits<double>::infinity(), 0.0),
               std::invalid_argument);
}

TEST(UnfeltContactCount, CountsContactTicksUnfeltTicksTheDeepestAndTheFirst) {
  const UnfeltContactRule rule(MappingFunction::Linear(k), 0.0, 2 * mm);
  UnfeltContactCount c;
  c.Add(rule, 0.001, 0.0, 0.0);       // touching nothing
  c.Add(rule, 0.002, -1 * mm, 0.0);   // a negative depth is no contact
  c.Add(rule, 0.003, 0.2 * mm, 1.0);  // felt: 1 N ≥ ½·350·2.2 mm = 0.385 N
  c.Add(rule, 0.004, 0.3 * mm, 0.1);  // unfelt
  c.Add(rule, 0.005, 0.6 * mm, 0.0);  // unfelt, the deepest
  c.Add(rule, 0.006, 0.4 * mm, 0.0);  // unfelt
  c.Add(rule, 0.007, kNaN, 0.0);      // a faulted reading is no contact
  EXPECT_EQ(c.contact_ticks, 4);
  EXPECT_EQ(c.unfelt_ticks, 3);
  EXPECT_EQ(c.deepest_unfelt_m, 0.6 * mm);
  ASSERT_TRUE(c.first_unfelt_s.has_value());
  EXPECT_EQ(*c.first_unfelt_s, 0.004);

  UnfeltContactCount none;
  none.Add(rule, 0.001, 0.2 * mm, 1.0);
  EXPECT_EQ(none.contact_ticks, 1);
  EXPECT_EQ(none.unfelt_ticks, 0);
  EXPECT_EQ(none.deepest_unfelt_m, 0.0);
  EXPECT_FALSE(none.first_unfelt_s.has_value());
}

// A real model on a flat face pays what the rule owes: head-on, max_normal's bottom satellite
// reads exactly m + δ + d, so the force is g(m + δ + d), twice the threshold. Tilted by θ about x
// (0 … 45°), cube26's bottom-edge satellite of direction (0, −1, −1)/√2 is rooted at the lowest
// rim point (depth d) and points 45° − θ away from the plane's inward normal: it reads
// d + δ cos(45° − θ) ≥ d + 1.41 mm, above the threshold's ½·(δ + d) = 1 mm + d/2. The plane's
// normals all agree, so |Σf_i| ≥ max|f_i| and max_normal's force is that largest reading's.
TEST(UnfeltContactRule, MaxNormalOnAPlaneIsFeltHeadOnAndTilted) {
  const HapticsConfig config;  // r = 1 mm, cube26, δ = 2 mm, k = 350 N/m, m = 0
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
  const UnfeltContactRule rule = UnfeltContactRule::For(model);
  const ToolSurfaceDistance surface(config.tool);
  const PlaneField plane(Vec3::Zero(), Vec3::UnitZ());
  for (double tilt_deg : {0.0, 15.0, 30.0, 45.0}) {
    const Mat3 R = Eigen::AngleAxisd(tilt_deg * std::numbers::pi / 180, Vec3::UnitX()).toRotationMatrix();
    for (double d : {0.05 * mm, 0.2 * mm, 0.5 * mm, 1.0 * mm}) {
      // The tip centre placed so that the tool's lowest rim point is d deep: the rim sits r sin θ
      // below the tip centre.
      const Pose X = TipAt(Vec3(0, 0, -d + config.tool.radius_m * std::sin(tilt_deg * std::numbers::pi / 180)), R);
      const double depth = -surface(X, plane);
      // The surface sample has 64 points per rim: it finds the lowest rim point within
      // r(1 − cos(π/64)) = 1.2 µm (ToolSurfaceDistance).
      EXPECT_NEAR(depth, d, 1.3e-6) << tilt_deg << "° " << d;
      const double force = model.Evaluate(X, plane).force_W.norm();
      EXPECT_FALSE(rule.Unfelt(depth, force)) << tilt_deg << "° " << d << ": " << force << " N";
      if (tilt_deg == 0.0) {
        EXPECT_NEAR(force, rule.OwedForce_N(depth), 1e-12);
      }
    }
  }
}

// A 2.5 mm nerve across the tool's side, 0.3 mm into it, 10 mm above the tip: between cube26's
// satellites (9 at each end, 8 at mid-shaft, 22.5 mm up) nothing meets it — unfelt; 128 Fibonacci
// satellites over the 45 mm shaft stand about 2.4 mm apart, so the 2 mm aura around the crossing
// holds several, and max_normal feels it (tests/stability/coverage_test.cc sweeps the whole shaft).
TEST(UnfeltContactRule, ANerveBetweenCube26SatellitesIsUnfeltAndDenseFibonacciFeelsIt) {
  HapticsConfig config;
  config.tool.length_m = 45 * mm;
  const double radius = 1.25 * mm, depth = 0.3 * mm;
  const Vec3 centre(config.tool.radius_m + radius - depth, 0, 10 * mm);
  const CapsuleField nerve(centre - 20 * mm * Vec3::UnitY(), centre + 20 * mm * Vec3::UnitY(), radius);
  const ToolSurfaceDistance surface(config.tool);
  const double d = -surface(Pose::Identity(), nerve);
  // The surface sample is ≈ 0.38 mm apart on the side; the nerve's cap over the tool's curved
  // side is wider than that, so the sample is within a fraction of the depth of the true 0.3 mm.
  ASSERT_GT(d, 0.5 * depth);

  ForceModel cube26 = MakeForceModel(ForceModelKind::kMaxNormal, config);
  EXPECT_TRUE(UnfeltContactRule::For(cube26).Unfelt(d, cube26.Evaluate(Pose::Identity(), nerve).force_W.norm()));

  config.layout.kind = LayoutKind::kFibonacci;
  config.layout.count = 128;
  ForceModel dense = MakeForceModel(ForceModelKind::kMaxNormal, config);
  EXPECT_FALSE(UnfeltContactRule::For(dense).Unfelt(d, dense.Evaluate(Pose::Identity(), nerve).force_W.norm()));
}

}  // namespace
}  // namespace hapnav::haptics
