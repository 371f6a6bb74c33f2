// The force-comparison run of `hapnav curve`: its configuration check and the paper's force on the
// exact plane.
#include "sim/curve/curve_runner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hapnav::sim {
namespace {

using haptics::ForceModelKind;
using haptics::Vec3;

// The message of `config`'s refusal ("" when it is accepted).
std::string Refusal(const CurveConfig& config) {
  try {
    config.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CurveConfig, RefusalsNameTheOwnerTheFieldTheRuleAndTheValue) {
  EXPECT_EQ(Refusal(CurveConfig{}), "");
  CurveConfig c;
  c.voxel_size_m = -1e-3;
  EXPECT_EQ(Refusal(c), "CurveConfig: voxel_size_m must be >= 0 (0 = analytic), got -0.001");
  c = CurveConfig{};
  c.speed_m_per_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Refusal(c), "CurveConfig: speed_m_per_s must be finite and > 0, got nan");
  c = CurveConfig{};
  c.path_W = {Vec3::Zero()};
  EXPECT_EQ(Refusal(c), "CurveConfig: path_W must be empty (the default) or at least 2 points, got 1");
  c = CurveConfig{};
  c.haptics.margin_m = -1.0;
  EXPECT_EQ(Refusal(c), "CurveConfig: haptics.margin_m must be finite and >= 0, got -1");
  EXPECT_THROW(RunCurve(c), std::invalid_argument);
}

TEST(CurveRun, MaxNormalOnTheExactPlaneEndsAtTheAuraPlusTheDepth) {
  CurveConfig c;
  c.region = haptics::RegionShape::kPlane;
  c.voxel_size_m = 0.0;  // the exact plane
  c.models = {ForceModelKind::kMaxNormal};
  const CurveResult r = RunCurve(c);
  ASSERT_EQ(r.models.size(), 1u);
  ASSERT_FALSE(r.models[0].results.empty());
  // The default approach ends with the tool's surface 0.5 mm inside, and its last sample is the
  // path's end. cube26's satellite below the tip stands δ = 2 mm ahead along the normal, so the
  // largest penetration is δ + 0.5 mm and the paper's linear g gives 0.35 N/mm · 2.5 mm. On an
  // exact field the only error is rounding (1e-12 N).
  EXPECT_NEAR(r.tool_distance_m.back(), -0.5e-3, 1e-12);
  const haptics::ForceResult& last = r.models[0].results.back();
  EXPECT_NEAR(last.force_W.norm(), 0.35 * 2.5, 1e-9);
  // Head-on, the force is along the plane's normal, against the approach.
  const Vec3 travel = r.X_WT.back().translation() - r.X_WT.front().translation();
  EXPECT_NEAR(last.force_W.normalized().dot(-travel.normalized()), 1.0, 1e-12);
  // Before the aura reaches the plane (the first sample), nothing is felt.
  EXPECT_EQ(r.models[0].results.front().force_W.norm(), 0.0);
}

}  // namespace
}  // namespace hapnav::sim
