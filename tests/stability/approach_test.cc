// Approach detection (paper §3-3, Fig. 6): on the way to a nerve the force rises smoothly, without
// jumps or turns, and does not depend on how the tool is turned about its own axis.

#include <gtest/gtest.h>

#include <vector>

#include "haptics/stability_metrics.h"
#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

std::vector<RunSample> HeadOnApproach(ForceModel& model, const DistanceField& field) {
  std::vector<RunSample> samples;
  const double step = 0.005 * mm;  // 5 mm/s at 1 kHz
  for (int i = 0; i <= 1300; ++i) {
    const Vec3 tip(0, 0, 6 * mm - i * step);
    samples.push_back({i * 1e-3, tip, model.Evaluate(TipAt(tip), field).force_W, tip.z()});
  }
  return samples;
}

// Head-on over the nerve the deepest satellite is the one on the tool axis, and every reading
// (direct, or along its stalk) changes at most as fast as the tool moves: φ sampled at voxel
// centres is 1-Lipschitz, and trilinear interpolation along a grid axis stays within the sample
// differences. The samples are stored in fixed point, each within half a step q of its value, so
// a sample difference exceeds the exact one by at most q and the slope along an axis by q/h:
// |ΔF| ≤ k·(1 + q/h)·|Δp|. The direction is +z by the symmetry of the voxelised nerve about the
// approach line, up to float rounding of the stored gradients (~1e-7 rad per step; the fixed
// point rounds mirrored gradients to mirrored steps).
TEST(ApproachStability, NoJumpOrTurnOnTheHeadOnApproachToAVoxelNerve) {
  const Region nerve = MakeTestRegion(RegionShape::kCylinder, true);
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, PaperConfig());
  const RunMetrics m = ComputeRunMetrics(HeadOnApproach(model, *nerve.field));
  EXPECT_LE(m.jump_N_per_mm, kStiffness * mm * (1 + StepsOf(nerve).phi_m / kVoxel + 1e-6));
  EXPECT_LE(m.jitter_deg_per_mm, Degrees(1e-7) / 0.005);
  // The force ends at k(δ + 0.5 mm): the tool's surface finishes 0.5 mm inside the nerve.
  EXPECT_NEAR(m.peak_N, kStiffness * (2.5 * mm), kStiffness * kVoxelError);
}

// Rotating the tool about its axis: head-on, the deciding satellite is on the axis and does not
// move, so |F| is unchanged up to rounding. With the nerve across the shaft's side, the deciding
// satellite is one of the 8 at mid-shaft, 45° apart: the one nearest the nerve is at most 22.5°
// off, on a circle of radius R = r + δ, so the depth falls short by at most R(1 − cos 22.5°).
TEST(ApproachStability, TurningTheToolAboutItsAxisKeepsTheForce) {
  const HapticsConfig config = PaperConfig();
  const Region nerve = MakeTestRegion(RegionShape::kCylinder, false);
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
  const double R = config.tool.radius_m + config.layout.aura_m;
  const double x_side = 1 * mm;
  const double side_deficit = R * (1 - std::cos(std::numbers::pi / 8));
  // Side contact: the tool stands beside the nerve (axis along x at z = −1 mm), its mid-shaft at
  // the nerve's height, the aura reaching x_side into it.
  const Vec3 side_tip(0, -(R - x_side + kNerveRadius_m), -1 * mm - 0.5 * config.tool.length_m);
  double lo = 1e9, hi = 0.0;
  for (int i = 0; i < 360; ++i) {
    const Mat3 R_turn = Eigen::AngleAxisd(i * std::numbers::pi / 180, Vec3::UnitZ()).toRotationMatrix();
    const double head_on = model.Evaluate(TipAt(Vec3(0, 0, 0.5 * mm), R_turn), *nerve.field).force_W.norm();
    EXPECT_NEAR(head_on, kStiffness * 1.5 * mm, 1e-12);
    const double side = model.Evaluate(TipAt(side_tip, R_turn), *nerve.field).force_W.norm();
    lo = std::min(lo, side);
    hi = std::max(hi, side);
  }
  EXPECT_LE(hi, kStiffness * x_side * (1 + 1e-9));
  EXPECT_GE(lo, kStiffness * (x_side - side_deficit) * (1 - 1e-9));
}

}  // namespace
}  // namespace hapnav::haptics::stability
