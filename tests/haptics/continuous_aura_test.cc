// The continuous-aura model (ForceModelKind::kContinuousAura): the max-normal rule over the whole
// aura, read at the tool surface's nearest point to each object.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/force_model.h"
#include "haptics/region_library.h"
#include "haptics/tool_surface_distance.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;
constexpr double k = 350.0;

Pose TipAt(const Vec3& p, const Mat3& R = Mat3::Identity()) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// Head-on onto a plane, from 3 mm above to 0.5 mm inside: the force is g(m + δ − h) along the
// normal from the moment the aura reaches the plane, h the tip's height (the tip disc is the
// tool's nearest surface, and every point of it reads φ = h exactly).
TEST(ContinuousAura, HeadOnOntoAPlaneIsTheAuraPenetrationAlongTheNormal) {
  const PlaneField plane(Vec3::Zero(), Vec3(0.3, 0.2, 1.0).normalized());
  const Mat3 R = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), plane.normal_W()).toRotationMatrix();
  for (double margin : {0.0, 0.3 * mm}) {
    HapticsConfig config;
    config.margin_m = margin;
    ForceModel model = MakeForceModel(ForceModelKind::kContinuousAura, config);
    const double reach = margin + config.layout.aura_m;
    for (double h = 3 * mm; h >= -0.5 * mm; h -= 0.05 * mm) {
      const ForceResult r = model.Evaluate(TipAt(h * plane.normal_W(), R), plane);
      const double want = std::max(0.0, k * (reach - h));
      // Rounding of φ at millimetres (1e-18 m) times k, and of the normal.
      EXPECT_NEAR(r.force_W.norm(), want, 1e-12) << h;
      if (want > 0.0) {
        EXPECT_NEAR((r.force_W.normalized() - plane.normal_W()).norm(), 0.0, 1e-12);
        EXPECT_EQ(r.contacts, 1);
      } else {
        EXPECT_EQ(r.contacts, 0);
      }
    }
  }
}

// A nerve thinner than the aura (0.5 mm radius) crossing the tool's side, pushed in until the
// tool's surface reaches the nerve's axis: near the axis the field normal at the deepest surface
// point may point into the tool, and the model reflects it about the tool surface. No force may
// point into the nerve from the side of the tool's axis (docs/design.md §4, thin structures): F pushes
// the tool away from the nerve at every depth, with at least the aura's force k·δ while the tool
// is in it. (Deeper still the nerve's axis runs through the tool's cross-section and "away" has
// no side; docs/force-models.md.)
TEST(ContinuousAura, AThinNervePushedPastItsAxisStillPushesTheToolAway) {
  HapticsConfig config;
  config.tool.length_m = 20 * mm;
  ForceModel model = MakeForceModel(ForceModelKind::kContinuousAura, config);
  const ToolSurfaceDistance surface(config.tool);
  const double radius = 0.5 * mm, r = config.tool.radius_m;
  for (double depth = -1.0 * mm; depth <= radius + 1e-9; depth += 0.02 * mm) {
    // Nerve along y at height 10 mm, its axis at x = r + radius − depth.
    const double x_axis = r + radius - depth;
    const CapsuleField nerve(Vec3(x_axis, -20 * mm, 10 * mm), Vec3(x_axis, 20 * mm, 10 * mm), radius);
    const ForceResult f = model.Evaluate(Pose::Identity(), nerve);
    SCOPED_TRACE(testing::Message() << "depth " << depth / mm << " mm");
    ASSERT_GT(f.force_W.norm(), 0.0);
    EXPECT_LT(f.force_W.x(), 0.0);
    // The nearest sample point lies within about half the sample's spacing (0.2 mm) of the true
    // nearest point at height 10 mm, so the normal there tilts by up to atan(0.2 / ρ) from −x, ρ
    // its distance from the nerve's axis (≥ 0.2 mm through this sweep's depths): 45° at most.
    EXPECT_GT(-f.force_W.x(), std::cos(M_PI / 4) * f.force_W.norm());
    if (surface(Pose::Identity(), nerve) < 0.0) {
      EXPECT_GE(f.force_W.norm(), k * config.layout.aura_m * (1.0 - 1e-12));
    }
  }
}

// Centred between two nerves parallel to the tool (a gap): equal and opposite contributions; the
// max-normal rule limits the magnitude to the net force, so it fades to zero at the centre instead
// of taking a full magnitude along an ill-conditioned direction, and reports the case as opposed.
// The nerves run along the tool's axis, so the rim points facing them (64 per rim, two of them at
// azimuths 0 and π) are the exact nearest points and the magnitudes are exact. Each direction is
// blended over the sample points near its nerve (ForceModel::kContinuousAuraBlend_m); the
// area-uniform sample is not mirror-symmetric about the tool's axis, so the two blended normals
// cancel only up to that asymmetry: the stated tolerance of the fade is a thousandth of the aura
// force k·δ at the centre and of the net force off it.
TEST(ContinuousAura, OpposedObjectsFadeToZeroAtTheCentre) {
  HapticsConfig config;
  config.tool.length_m = 20 * mm;
  ForceModel model = MakeForceModel(ForceModelKind::kContinuousAura, config);
  std::vector<std::shared_ptr<const DistanceField>> nerves = {
      std::make_shared<CapsuleField>(Vec3(-2.5 * mm, 0, -5 * mm), Vec3(-2.5 * mm, 0, 25 * mm), 1 * mm),
      std::make_shared<CapsuleField>(Vec3(2.5 * mm, 0, -5 * mm), Vec3(2.5 * mm, 0, 25 * mm), 1 * mm)};
  const UnionField gap(nerves);
  const ForceResult centred = model.Evaluate(Pose::Identity(), gap);
  EXPECT_EQ(centred.contacts, 2);
  EXPECT_TRUE(centred.opposed);
  EXPECT_LT(centred.force_W.norm(), 1e-3 * k * config.layout.aura_m);
  // Off centre by e: each nerve is 0.5 mm ∓ e from the tool, so the net force is 2k·e toward the
  // centre (one side gains k·e, the other loses it).
  const double e = 0.1 * mm;
  const ForceResult off = model.Evaluate(TipAt(Vec3(e, 0, 0)), gap);
  EXPECT_NEAR(off.force_W.x(), -2.0 * k * e, 1e-3 * 2.0 * k * e);
  EXPECT_NEAR(off.force_W.norm(), 2.0 * k * e, 1e-3 * 2.0 * k * e);
}

// What the scenario run reads as the tool distance when it has a continuous_aura model: the
// model's least φ over the tool sample, which must be ToolSurfaceDistance's to the bit wherever it
// is given (an object within m + δ), and given nowhere else. Down between the voxelised gap's two
// nerves, and off to the side of the exact one, from far (no object within reach) to inside.
TEST(ContinuousAura, ItsSurfaceMinimumIsTheToolDistanceToTheBitWhereAnObjectIsWithinReach) {
  HapticsConfig config;
  const ToolSurfaceDistance tool_distance(config.tool);
  const double reach = config.margin_m + config.layout.aura_m;
  RegionConfig voxel;
  voxel.shape = RegionShape::kGap;
  RegionConfig exact = voxel;
  exact.voxelised = false;
  for (const RegionConfig& o : {voxel, exact}) {
    const Region gap = MakeRegion(o);
    ForceModel model = MakeForceModel(ForceModelKind::kContinuousAura, config);
    int given = 0, none = 0;
    for (const Vec3& at : {Vec3(0, 0, 8 * mm), Vec3(0, 0, 3 * mm), Vec3(0, 0, 1 * mm), Vec3(0, 0.3 * mm, 0.2 * mm),
                           Vec3(0.5 * mm, 0.8 * mm, -0.5 * mm), Vec3(0, 1.6 * mm, -1 * mm), Vec3(0, -1.2 * mm, 0)}) {
      const Pose X = TipAt(at);
      model.Evaluate(X, *gap.field);
      const double d = tool_distance(X, *gap.field);
      if (const std::optional<double> m = model.last_surface_minimum_m()) {
        EXPECT_EQ(*m, d) << "at " << at.transpose() / mm << " mm, voxelised " << o.voxelised;
        ++given;
      } else {
        EXPECT_GE(d, reach) << "at " << at.transpose() / mm << " mm, voxelised " << o.voxelised;
        ++none;
      }
    }
    EXPECT_GE(given, 4);
    EXPECT_GE(none, 1);
    // A non-finite pose forgets it; the other kinds never give one.
    Pose bad = Pose::Identity();
    bad.translation().x() = std::nan("");
    model.Evaluate(bad, *gap.field);
    EXPECT_FALSE(model.last_surface_minimum_m().has_value());
    ForceModel max_normal = MakeForceModel(ForceModelKind::kMaxNormal, config);
    max_normal.Evaluate(TipAt(Vec3(0, 0, 0.2 * mm)), *gap.field);
    EXPECT_FALSE(max_normal.last_surface_minimum_m().has_value());
  }
}

TEST(ContinuousAura, RejectsABadAuraOrMarginAndFaultsOnANonFinitePose) {
  EXPECT_THROW(ForceModel(ToolShape{}, -1e-3, MappingFunction(), 0.0), std::invalid_argument);
  EXPECT_THROW(ForceModel(ToolShape{}, 2e-3, MappingFunction(), NAN), std::invalid_argument);
  ToolShape bad;
  bad.radius_m = 0.0;
  EXPECT_THROW(ForceModel(bad, 2e-3, MappingFunction(), 0.0), std::invalid_argument);
  ForceModel model(ToolShape{}, 2e-3, MappingFunction(), 0.0);
  const PlaneField plane(Vec3::Zero(), Vec3::UnitZ());
  const ForceResult r = model.Evaluate(TipAt(Vec3(NAN, 0, 0)), plane);
  EXPECT_TRUE(r.fault);
  EXPECT_EQ(r.force_W, Vec3::Zero());
  EXPECT_TRUE(model.satellite_states().empty());
}

}  // namespace
}  // namespace hapnav::haptics
