// Coverage: a force model feels only what its satellites and their stalks reach. A nerve about as
// thick as the aura can touch the tool's side between the paper's 26 satellites and get no force
// at all — the study's finding (docs/study.md: 959 of 1 332 contact ticks with zero force for one
// virtual operator). Denser layouts close the gaps.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/tool_surface_distance.h"
#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

// The scenarios' tool (r = 1 mm, 45 mm shaft) with the paper's 2 mm aura and margin 0.
HapticsConfig ScenarioTool(LayoutKind kind, int count) {
  HapticsConfig config = PaperConfig();
  config.tool.length_m = 45 * mm;
  config.layout.kind = kind;
  config.layout.count = count;
  return config;
}

// A 2.5 mm nerve (the vestibulocochlear nerve of the synthetic anatomy) crossing the shaft at
// right angles, `depth_m` into the tool's side, at height z above the tip and azimuth θ.
struct Crossing {
  double z_m, theta_rad, depth_m;
};

constexpr double kNerveRadius = 1.25 * mm;

CapsuleField NerveAt(const Crossing& c, const ToolShape& tool) {
  const Vec3 radial(std::cos(c.theta_rad), std::sin(c.theta_rad), 0.0);
  const Vec3 along(-std::sin(c.theta_rad), std::cos(c.theta_rad), 0.0);
  const Vec3 centre = (tool.radius_m + kNerveRadius - c.depth_m) * radial + Vec3(0, 0, c.z_m);
  return CapsuleField(centre - 20 * mm * along, centre + 20 * mm * along, kNerveRadius);
}

// Every crossing of the sweep: the shaft from 3 mm above the tip to 3 mm below its back, every
// 1 mm and every 7.5° around, 0.1 mm and 0.5 mm deep.
std::vector<Crossing> Sweep() {
  std::vector<Crossing> out;
  for (int iz = 3; iz <= 42; ++iz) {
    for (int it = 0; it < 48; ++it) {
      for (double depth : {0.1 * mm, 0.5 * mm}) out.push_back({iz * mm, it * 2 * std::numbers::pi / 48, depth});
    }
  }
  return out;
}

// How many crossings of the sweep leave the model (max_normal unless said) with no force although
// the tool is in the nerve (its surface distance is negative).
int UnfeltContacts(const HapticsConfig& config, ForceModelKind kind = ForceModelKind::kMaxNormal) {
  ForceModel model = MakeForceModel(kind, config);
  const ToolSurfaceDistance surface(config.tool);
  int unfelt = 0;
  for (const Crossing& c : Sweep()) {
    const CapsuleField nerve = NerveAt(c, config.tool);
    // The sample of the tool surface finds the contact (its spacing, ≈ 0.38 mm, is below the
    // nerve's 2.5 mm width, and the nerve reaches 0.1 mm or more into the tool).
    EXPECT_LT(surface(Pose::Identity(), nerve), 0.0) << c.z_m << " " << c.theta_rad;
    if (!(model.Evaluate(Pose::Identity(), nerve).force_W.norm() > 0.0)) ++unfelt;
  }
  return unfelt;
}

// The paper's cube26 leaves most of the shaft uncovered: its satellites sit at the tip, at
// mid-shaft and at the back, so a nerve crossing the shaft elsewhere goes unfelt. The test shows
// the sweep can find such gaps.
TEST(SatelliteCoverage, ThePapersCube26MissesANerveCrossingTheShaftBetweenItsSatellites) {
  const int unfelt = UnfeltContacts(ScenarioTool(LayoutKind::kCube26, 26));
  std::cout << "cube26: " << unfelt << " of " << Sweep().size() << " crossings unfelt\n";
  EXPECT_GT(unfelt, 0);
}

// The study's layout, 128 satellites on a Fibonacci spiral over the aura, feels every crossing.
TEST(SatelliteCoverage, OneHundredTwentyEightFibonacciSatellitesFeelEveryCrossing) {
  for (int count : {64, 128, 256}) {
    const int unfelt = UnfeltContacts(ScenarioTool(LayoutKind::kFibonacci, count));
    std::cout << "fibonacci " << count << ": " << unfelt << " of " << Sweep().size() << " crossings unfelt\n";
    if (count >= 128) {
      EXPECT_EQ(unfelt, 0) << count;
    }
  }
}

// The continuous aura has no satellites to miss between: every crossing is felt, with the
// magnitude g(δ + depth) of the deepest point of the tool's surface sample — for one object the
// max-normal rule gives exactly the largest (and only) contribution, so the tolerance is rounding.
TEST(SatelliteCoverage, TheContinuousAuraFeelsEveryCrossingWithTheAuraPlusTheDepth) {
  const HapticsConfig config = ScenarioTool(LayoutKind::kCube26, 26);
  EXPECT_EQ(UnfeltContacts(config, ForceModelKind::kContinuousAura), 0);
  ForceModel model = MakeForceModel(ForceModelKind::kContinuousAura, config);
  const ToolSurfaceDistance surface(config.tool);
  for (const Crossing& c : Sweep()) {
    const CapsuleField nerve = NerveAt(c, config.tool);
    const double depth = -surface(Pose::Identity(), nerve);
    const ForceResult r = model.Evaluate(Pose::Identity(), nerve);
    ASSERT_NEAR(r.force_W.norm(), kStiffness * (config.layout.aura_m + depth), 1e-9) << c.z_m << " " << c.theta_rad;
    // It pushes the tool away from the nerve: the nerve's axis is on the side of +radial.
    const Vec3 radial(std::cos(c.theta_rad), std::sin(c.theta_rad), 0.0);
    ASSERT_LT(r.force_W.dot(radial), 0.0);
  }
}

}  // namespace
}  // namespace hapnav::haptics::stability
