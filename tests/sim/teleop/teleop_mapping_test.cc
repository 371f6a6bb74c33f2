#include "sim/teleop/teleop_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hapnav::sim {
namespace {

using haptics::Mat3;
using haptics::Pose;
using haptics::Vec3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Eigen::Quaterniond kIdentity = Eigen::Quaterniond::Identity();

// Positions here are ≤ 0.1 m and each mapped coordinate is a handful of roundings of such numbers
// (a difference, a 3×3 product, a scale, a sum): ≤ 10·ε·0.1 m ≈ 2e-16 m. 1e-15 m bounds that.
constexpr double kPositionTol = 1e-15;

Pose SlaveStart() {
  Pose X = Pose::Identity();
  X.translation() = Vec3(0.3, -0.1, 0.2);
  X.linear() = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  return X;
}

Mat3 QuarterTurnAboutZ() { return Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()).toRotationMatrix(); }

TEST(TeleopMapping, OneToFiveScalingMapsFiveMillimetresToOne) {
  TeleopMappingConfig c;
  c.motion_scale = 0.2;  // 1:5, microsurgery
  TeleopMapping mapping(c, SlaveStart());
  const Vec3 p0 = mapping.Update(Vec3(0.01, 0.02, -0.01), kIdentity, true).translation();
  const Vec3 p1 = mapping.Update(Vec3(0.015, 0.02, -0.01), kIdentity, true).translation();  // +5 mm along x_D
  EXPECT_NEAR((p1 - p0 - Vec3(0.001, 0, 0)).norm(), 0.0, kPositionTol);

  // With the device turned a quarter about z in the world, 5 mm along x_D is 1 mm along y_W.
  c.R_WD = QuarterTurnAboutZ();
  TeleopMapping turned(c, SlaveStart());
  const Vec3 q0 = turned.Update(Vec3::Zero(), kIdentity, true).translation();
  const Vec3 q1 = turned.Update(Vec3(0.005, 0, 0), kIdentity, true).translation();
  EXPECT_NEAR((q1 - q0 - Vec3(0, 0.001, 0)).norm(), 0.0, kPositionTol);
  // The master at its anchor (the device centre) puts the slave at its initial pose.
  EXPECT_NEAR((q0 - SlaveStart().translation()).norm(), 0.0, kPositionTol);
}

TEST(TeleopMapping, ClutchReanchoringHasNoSlaveJump) {
  TeleopMappingConfig c;
  c.motion_scale = 0.2;
  c.R_WD = QuarterTurnAboutZ();
  TeleopMapping mapping(c, SlaveStart());
  const Eigen::Quaterniond q_a(Eigen::AngleAxisd(0.2, Vec3::UnitX()));
  mapping.Update(Vec3(0.01, 0, 0), q_a, true);
  const Pose held = mapping.Update(Vec3(0.02, 0.01, 0), q_a, true);

  // Clutch out: the master travels 30 mm and turns; the slave target does not move at all.
  for (int k = 0; k <= 30; ++k) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.2 + 0.02 * k, Vec3::UnitX()));
    const Pose& X = mapping.Update(Vec3(0.02 - 0.001 * k, 0.01, 0), q, false);
    ASSERT_EQ(X.matrix(), held.matrix()) << k;  // bit for bit
    ASSERT_FALSE(mapping.engaged());
  }
  // Clutch in at the new master pose: the target is exactly the held one (no jump) ...
  const Vec3 p_new(-0.01, 0.01, 0);
  const Eigen::Quaterniond q_new(Eigen::AngleAxisd(0.8, Vec3::UnitX()));
  const Pose& X_in = mapping.Update(p_new, q_new, true);
  EXPECT_EQ(X_in.matrix(), held.matrix());
  EXPECT_EQ(mapping.reanchor_count(), 1);
  // ... the next tick at the same master pose stays there (the orientation to rounding: R·Rᵀ of
  // one quaternion's matrix is I within a few ε) ...
  const Pose X_same = mapping.Update(p_new, q_new, true);
  EXPECT_NEAR((X_same.translation() - held.translation()).norm(), 0.0, kPositionTol);
  EXPECT_NEAR((X_same.linear() - held.linear()).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  // ... and further master motion moves the slave by the scaled delta from the held pose.
  const Vec3 p_after = mapping.Update(p_new + Vec3(0.005, 0, 0), q_new, true).translation();
  EXPECT_NEAR((p_after - held.translation() - Vec3(0, 0.001, 0)).norm(), 0.0, kPositionTol);
}

TEST(TeleopMapping, NewScalesApplyFromWhereTheTargetIsWithoutAJump) {
  TeleopMappingConfig c;
  c.motion_scale = 0.2;
  c.R_WD = QuarterTurnAboutZ();
  TeleopMapping mapping(c, SlaveStart());
  const Pose held = mapping.Update(Vec3(0.02, 0.01, 0), kIdentity, true);
  mapping.SetScales(0.5, 2.0);
  // The next engaged pose re-anchors: the target is the one it was, bit for bit ...
  EXPECT_EQ(mapping.Update(Vec3(0.02, 0.01, 0), kIdentity, true).matrix(), held.matrix());
  EXPECT_EQ(mapping.reanchor_count(), 1);
  // ... and 4 mm along x_D from there is 2 mm along y_W at 1:2.
  const Vec3 p = mapping.Update(Vec3(0.024, 0.01, 0), kIdentity, true).translation();
  EXPECT_NEAR((p - held.translation() - Vec3(0, 0.002, 0)).norm(), 0.0, kPositionTol);
  // The force scale at once: 1 N along y_W is 2 N along x_D.
  EXPECT_NEAR((mapping.ForceToMaster(Vec3(0, 1, 0), true) - Vec3(2, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(mapping.config().motion_scale, 0.5);
}

TEST(TeleopMapping, StartingDisengagedHoldsThenAnchorsOnFirstEngage) {
  TeleopMapping mapping({}, SlaveStart());
  EXPECT_EQ(mapping.Update(Vec3(0.05, 0, 0), kIdentity, false).matrix(), SlaveStart().matrix());
  EXPECT_EQ(mapping.Update(Vec3(0.05, 0, 0), kIdentity, true).matrix(), SlaveStart().matrix());
  const Vec3 p = mapping.Update(Vec3(0.06, 0, 0), kIdentity, true).translation();
  EXPECT_NEAR((p - SlaveStart().translation() - Vec3(0.01, 0, 0)).norm(), 0.0, kPositionTol);
}

TEST(TeleopMapping, OrientationFollowsTheMasterInTheWorldUnscaled) {
  TeleopMappingConfig c;
  c.motion_scale = 0.2;  // rotations are not scaled
  c.R_WD = QuarterTurnAboutZ();
  TeleopMapping mapping(c, SlaveStart());
  // The handle turns 30° about x_D; seen in W that is 30° about R_WD·x_D = y_W, applied on the left.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitX()));
  const Mat3 R_WT = mapping.Update(Vec3::Zero(), q, true).linear();
  const Mat3 expected =
      Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitY()).toRotationMatrix() * SlaveStart().linear();
  // A few 3×3 products of unit-norm entries: ≤ 1e-15 per entry.
  EXPECT_NEAR((R_WT - expected).cwiseAbs().maxCoeff(), 0.0, 1e-15);

  c.map_orientation = false;
  TeleopMapping fixed(c, SlaveStart());
  EXPECT_EQ(fixed.Update(Vec3(0.01, 0, 0), q, true).linear(), SlaveStart().linear());
}

TEST(TeleopMapping, ForceIsRotatedIntoTheDeviceScaledAndOffWhileClutched) {
  TeleopMappingConfig c;
  c.R_WD = QuarterTurnAboutZ();
  c.force_scale = 0.5;
  const TeleopMapping mapping(c, SlaveStart());
  // F_W along y_W is along x_D (R_WDᵀ·y = x), halved.
  EXPECT_NEAR((mapping.ForceToMaster(Vec3(0, 2.0, 0), true) - Vec3(1.0, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(mapping.ForceToMaster(Vec3(0, 2.0, 0), false), Vec3::Zero());
  EXPECT_EQ(mapping.ForceToMaster(Vec3(kNaN, 0, 0), true), Vec3::Zero());
  c.force_while_clutched = true;
  const TeleopMapping clutched(c, SlaveStart());
  EXPECT_NEAR((clutched.ForceToMaster(Vec3(0, 2.0, 0), false) - Vec3(1.0, 0, 0)).norm(), 0.0, 1e-15);
  // The default force scale is 1: the slave's force as it is, in D.
  EXPECT_EQ(TeleopMapping({}, SlaveStart()).ForceToMaster(Vec3(0.1, 0.2, 0.3), true), Vec3(0.1, 0.2, 0.3));
}

TEST(TeleopMapping, MasterPointForInvertsThePositionMap) {
  TeleopMappingConfig c;
  c.motion_scale = 0.2;
  c.R_WD = QuarterTurnAboutZ();
  TeleopMapping mapping(c, SlaveStart());
  mapping.Update(Vec3(0.01, 0.02, 0.0), kIdentity, false);
  mapping.Update(Vec3(0.01, 0.02, 0.0), kIdentity, true);  // re-anchored somewhere else
  const Vec3 goal_W = SlaveStart().translation() + Vec3(0.004, -0.002, 0.001);
  const Vec3 p_DH = mapping.MasterPointFor(goal_W);
  // Inverse then forward: the 1/s amplifies the rounding of the difference by 5, then s undoes it.
  EXPECT_NEAR((mapping.Update(p_DH, kIdentity, true).translation() - goal_W).norm(), 0.0, 5 * kPositionTol);
}

TEST(TeleopMapping, BadInputsHoldTheTarget) {
  TeleopMapping mapping({}, SlaveStart());
  const Pose before = mapping.Update(Vec3(0.01, 0, 0), kIdentity, true);
  EXPECT_EQ(mapping.Update(Vec3(kNaN, 0, 0), kIdentity, true).matrix(), before.matrix());
  EXPECT_EQ(mapping.Update(Vec3::Zero(), Eigen::Quaterniond(0, 0, 0, 0), true).matrix(), before.matrix());
  EXPECT_EQ(mapping.bad_inputs(), 2);
  EXPECT_TRUE(mapping.engaged());
}

TEST(TeleopMapping, ValidateNamesTheBadField) {
  auto expect_field = [](const TeleopMappingConfig& c, const std::string& field) {
    try {
      TeleopMapping mapping(c, Pose::Identity());
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TeleopMappingConfig c;
  c.motion_scale = 0.0;
  expect_field(c, "motion_scale");
  c = {};
  c.R_WD = 1.01 * Mat3::Identity();
  expect_field(c, "R_WD");
  c = {};
  c.R_WD = Vec3(1, 1, -1).asDiagonal();  // a reflection
  expect_field(c, "R_WD");
  c = {};
  c.force_scale = -1.0;
  expect_field(c, "force_scale");
  c = {};
  c.X_DH_anchor.translation().x() = kNaN;
  expect_field(c, "X_DH_anchor");
  Pose bad = Pose::Identity();
  bad.linear() *= 2.0;
  EXPECT_THROW(TeleopMapping({}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::sim
