#include "sim/robot/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

fs::path ArmUrdf() { return fs::path(HAPNAV_SOURCE_DIR) / "models/robot/microsurgery_arm.urdf"; }
fs::path UrdfDir() { return fs::path(HAPNAV_SOURCE_DIR) / "tests/data/urdf"; }
fs::path KukaUrdf() { return fs::path(HAPNAV_REAL_DATA_DIR) / "kuka_iiwa/model.urdf"; }

// A converged solve has |e| ≤ tolerance_m with e = [w_p·dp; w_o·dθ], so |dp| ≤ tol / w_p and
// |dθ| ≤ tol / w_o: with the defaults 1e-7 m and 5e-6 rad, inside the required 1e-6 m / 1e-5 rad.
const IkConfig kDefaults;
const double kPositionTol = kDefaults.tolerance_m / kDefaults.position_weight;
const double kOrientationTol = kDefaults.tolerance_m / kDefaults.orientation_weight;

// The arm's tool frame: tool_link translated to the tip, 45 mm along tool_link's +z.
Pose ArmTipInToolLink() {
  Pose X_LT = Pose::Identity();
  X_LT.translation() = Vec3(0, 0, 0.045);
  return X_LT;
}

// "Tool pointing down": tool_link's +z (base → tip) along −z of the world, its x along −x — the
// orientation the arm has with the two pitch sums at π and both rolls at 0, mid-range. (A tool x
// along +x needs a roll of ±π, just past tool_roll's ±3.1 limit.)
Mat3 ToolDown() { return Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix(); }

Pose ToolPose(const RobotModel& model, int tool_link, const Pose& X_LT, const Pose& X_WB,
              const std::vector<double>& q) {
  return X_WB * LinkPoses(model, q)[static_cast<std::size_t>(tool_link)] * X_LT;
}

double AngleBetween(const Mat3& A, const Mat3& B) { return Eigen::AngleAxisd(A * B.transpose()).angle(); }

std::vector<double> RandomWithinLimits(const RobotModel& model, std::mt19937& rng, double margin) {
  std::vector<double> q(model.joints.size(), 0.0);
  for (std::size_t j = 0; j < q.size(); ++j) {
    const RobotJoint& joint = model.joints[j];
    if (joint.type == RobotJoint::kFixed || joint.has_mimic) continue;
    const double lo = std::isfinite(joint.lower) ? joint.lower + margin : -kPi;
    const double hi = std::isfinite(joint.upper) ? joint.upper - margin : kPi;
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

void ExpectWithinLimits(const RobotModel& model, const std::vector<double>& q) {
  ASSERT_EQ(q.size(), model.joints.size());
  for (std::size_t j = 0; j < q.size(); ++j) {
    const RobotJoint& joint = model.joints[j];
    if (joint.type == RobotJoint::kFixed) continue;
    EXPECT_GE(q[j], joint.lower) << joint.name;
    EXPECT_LE(q[j], joint.upper) << joint.name;
  }
}

// The reported errors are those of the returned q, recomputed here by forward kinematics. Both
// sides round at ~1e-16 per product over ≤ 8 transforms of sub-metre links: 1e-12 is ample.
void ExpectReportedErrorsMatch(const RobotModel& model, int tool_link, const Pose& X_LT, const Pose& X_WB,
                               const Pose& target, const IkResult& r) {
  const Pose X_WT = ToolPose(model, tool_link, X_LT, X_WB, r.q);
  EXPECT_NEAR(r.position_error_m, (target.translation() - X_WT.translation()).norm(), 1e-12);
  EXPECT_NEAR(r.orientation_error_rad, AngleBetween(target.linear(), X_WT.linear()), 1e-7);
}

// Weighted task Jacobian by central differences of FK (independent of the solver's analytic one),
// one column per joint (all joints of the arm and the iiwa are movable and on the tool's chain).
Eigen::MatrixXd NumericJacobian(const RobotModel& model, int tool_link, const Pose& X_LT, const std::vector<double>& q,
                                const IkConfig& options) {
  constexpr double h = 1e-6;
  Eigen::MatrixXd J(6, static_cast<Eigen::Index>(q.size()));
  for (std::size_t j = 0; j < q.size(); ++j) {
    std::vector<double> qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    const Pose Xp = ToolPose(model, tool_link, X_LT, Pose::Identity(), qp);
    const Pose Xm = ToolPose(model, tool_link, X_LT, Pose::Identity(), qm);
    const Eigen::AngleAxisd dR(Xp.linear() * Xm.linear().transpose());
    J.col(static_cast<Eigen::Index>(j)) << options.position_weight * (Xp.translation() - Xm.translation()) / (2 * h),
        options.orientation_weight * dR.angle() * dR.axis() / (2 * h);
  }
  return J;
}

// Solves random reachable targets (FK of random q within limits) from starts perturbed by up to
// `perturbation` rad per joint, and checks each solution against FK. Targets at or near a
// singularity (weighted σ_min(J) < kMinSigma) are redrawn: there the solution is not isolated and
// DLS converges only linearly or slides along the singular direction into a limit, so "converged
// in 50 iterations" is not a property the solver can promise.
constexpr double kMinSigma = 0.005;  // weighted m per rad: 0.25 rad of wrist pitch on the 0.02 weight

void RandomTargetsConverge(const RobotModel& model, int tool_link, const Pose& X_LT, const Pose& X_WB,
                           double perturbation, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-perturbation, perturbation);
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<double> q_true = RandomWithinLimits(model, rng, 0.0);
    while (Eigen::JacobiSVD<Eigen::MatrixXd>(NumericJacobian(model, tool_link, X_LT, q_true, kDefaults))
               .singularValues()
               .minCoeff() < kMinSigma)
      q_true = RandomWithinLimits(model, rng, 0.0);
    const Pose target = ToolPose(model, tool_link, X_LT, X_WB, q_true);
    std::vector<double> q_start = q_true;
    for (std::size_t j = 0; j < q_start.size(); ++j) {
      const RobotJoint& joint = model.joints[j];
      if (joint.type != RobotJoint::kFixed && !joint.has_mimic)
        q_start[j] = std::clamp(q_start[j] + noise(rng), joint.lower, joint.upper);
    }
    const IkResult r = SolveIk(model, tool_link, X_LT, X_WB, target, q_start);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    EXPECT_TRUE(r.converged) << "position error " << r.position_error_m << " m, orientation error "
                             << r.orientation_error_rad << " rad after " << r.iterations << " iterations";
    const Pose X_WT = ToolPose(model, tool_link, X_LT, X_WB, r.q);
    EXPECT_LT((target.translation() - X_WT.translation()).norm(), kPositionTol);
    EXPECT_LT(AngleBetween(target.linear(), X_WT.linear()), kOrientationTol);
    ExpectWithinLimits(model, r.q);
  }
}

class MicrosurgeryArm : public testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadRobotModel(ArmUrdf());
    tool_link_ = model_.FindLink("tool_link");
    ASSERT_GE(tool_link_, 0);
    ASSERT_EQ(model_.joints.size(), 6u);
  }
  // Elbow up, forearm forward, wrist pitched down: a posture near the workspace cube below.
  std::vector<double> Home() const { return {0.0, 0.6, 1.2, 0.0, 1.3, 0.0}; }
  Pose Target(const Vec3& p_WT) const {
    Pose X = Pose::Identity();
    X.linear() = ToolDown();
    X.translation() = p_WT;
    return X;
  }
  RobotModel model_;
  int tool_link_ = -1;
  const Pose X_LT_ = ArmTipInToolLink();
};

TEST_F(MicrosurgeryArm, RandomReachableTargetsConvergeFromPerturbedStarts) {
  // 0.2 rad per joint moves the tip by up to ~0.2 rad × 0.4 m ≈ 80 mm: "nearby", not trivial.
  RandomTargetsConverge(model_, tool_link_, X_LT_, Pose::Identity(), 0.2, 200, 7u);
}

TEST_F(MicrosurgeryArm, RootPoseIsHonoured) {
  // The same joint solution must serve a target expressed in a world where the base is moved.
  Pose X_WB = Pose::Identity();
  X_WB.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  X_WB.translation() = Vec3(0.4, -0.2, 0.1);
  RandomTargetsConverge(model_, tool_link_, X_LT_, X_WB, 0.2, 50, 11u);
}

TEST_F(MicrosurgeryArm, ReportedErrorsAreThoseOfTheReturnedJoints) {
  std::mt19937 rng(3u);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose target = ToolPose(model_, tool_link_, X_LT_, Pose::Identity(), RandomWithinLimits(model_, rng, 0.0));
    // Two iterations from a far start: not converged, so the errors are non-trivial.
    IkConfig few;
    few.max_iterations = 2;
    const IkResult r = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, Home(), few);
    EXPECT_LE(r.iterations, 2);
    ExpectReportedErrorsMatch(model_, tool_link_, X_LT_, Pose::Identity(), target, r);
  }
}

TEST_F(MicrosurgeryArm, TargetBeyondTheWorkspaceKeepsLimitsAndReportsTheGap) {
  // Reach from the shoulder pitch axis (z = 0.11 m): 0.16 + 0.14 + 0.04 + 0.03 + 0.045 = 0.415 m.
  // A target 1 m out is at least 1 − 0.415 − 0.11 > 0.45 m from every reachable point.
  const Pose target = Target(Vec3(1.0, 0.0, 0.0));
  const IkResult r = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, Home());
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error_m, 0.45);
  ExpectWithinLimits(model_, r.q);
  ExpectReportedErrorsMatch(model_, tool_link_, X_LT_, Pose::Identity(), target, r);

  // A target behind and below the base wants joints past their limits: clamped, not converged.
  const Pose under = Target(Vec3(0.0, 0.0, -0.3));
  const IkResult s = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), under, Home());
  EXPECT_FALSE(s.converged);
  EXPECT_GT(s.position_error_m, 0.0);
  ExpectWithinLimits(model_, s.q);
}

TEST_F(MicrosurgeryArm, StartOutsideTheLimitsIsClamped) {
  // The first iterate is clamped too: even with no iteration allowed, q is inside the limits.
  IkConfig none;
  none.max_iterations = 0;
  const std::vector<double> wild = {5.0, -5.0, 5.0, -5.0, 5.0, -5.0};
  const IkResult r = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), Target(Vec3(0.25, 0, 0.05)), wild, none);
  EXPECT_EQ(r.iterations, 0);
  ExpectWithinLimits(model_, r.q);
}

// The workspace requirement: the arm, base at the origin, reaches every point of a 60 mm
// cube centred at (0.25, 0, 0.05) m with the tool pointing down. Sampled on a 7×7×7 grid (10 mm
// pitch, corners and faces included); each point is solved from the centre's solution, which is
// solved from the fixed Home() posture.
TEST_F(MicrosurgeryArm, ReachesEveryPointOfTheWorkspaceCubeWithTheToolDown) {
  const Vec3 centre(0.25, 0.0, 0.05);
  const double half_side = 0.030;
  const IkResult c = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), Target(centre), Home());
  ASSERT_TRUE(c.converged) << c.position_error_m << " m, " << c.orientation_error_rad << " rad";
  int unreached = 0;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j)
      for (int k = 0; k <= 6; ++k) {
        const Vec3 p = centre + Vec3(i - 3, j - 3, k - 3) * (half_side / 3);
        const Pose target = Target(p);
        const IkResult r = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, c.q);
        if (!r.converged) ++unreached;
        EXPECT_TRUE(r.converged) << "point " << p.transpose() << ": " << r.position_error_m << " m, "
                                 << r.orientation_error_rad << " rad";
        const Pose X_WT = ToolPose(model_, tool_link_, X_LT_, Pose::Identity(), r.q);
        EXPECT_LT((X_WT.translation() - p).norm(), kPositionTol);
        // Tool axis down: the angle of tool_link's z to −z_W is bounded by the orientation error;
        // acos near 1 turns the ~1e-16 rounding of z into up to √(2e-16) ≈ 1.5e-8 rad, hence +1e-7.
        EXPECT_LT(std::acos(std::clamp(-X_WT.linear().col(2).z(), -1.0, 1.0)), kOrientationTol + 1e-7);
        ExpectWithinLimits(model_, r.q);
      }
  EXPECT_EQ(unreached, 0);
}

// Tracking: a 10 mm line through the cube in 100 steps of 0.1 mm, each solved from the previous
// solution. A step Δx of the weighted task moves the joints by about |Δq| ≈ |Δx| / σ_min(J) (the
// pseudo-inverse's norm); twice that bound covers the second-order terms over 0.1 mm and the
// solver's residual (≤ 2·tol / σ_min), and no step may exceed max_step_rad × iterations.
TEST_F(MicrosurgeryArm, TrackingALineKeepsJointStepsSmall) {
  const Vec3 start(0.24, -0.01, 0.04);
  const Vec3 direction = Vec3(1, 1, 1).normalized();
  const double length = 0.010;
  constexpr int kSteps = 100;
  const double step_m = length / kSteps;

  IkResult previous = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), Target(start), Home());
  ASSERT_TRUE(previous.converged);
  for (int s = 1; s <= kSteps; ++s) {
    const Vec3 p = start + direction * (step_m * s);
    const IkResult r = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), Target(p), previous.q);
    ASSERT_TRUE(r.converged) << "step " << s;
    const Eigen::MatrixXd J = NumericJacobian(model_, tool_link_, X_LT_, r.q, kDefaults);
    const double sigma_min = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
    ASSERT_GT(sigma_min, 0.0) << "singular on the line at step " << s;
    double dq2 = 0, dq_inf = 0;
    for (std::size_t j = 0; j < r.q.size(); ++j) {
      const double d = r.q[j] - previous.q[j];
      dq2 += d * d;
      dq_inf = std::max(dq_inf, std::abs(d));
    }
    const double bound = 2.0 * (kDefaults.position_weight * step_m + 2 * kDefaults.tolerance_m) / sigma_min;
    EXPECT_LT(std::sqrt(dq2), bound) << "step " << s << ", σ_min " << sigma_min;
    EXPECT_LE(dq_inf, kDefaults.max_step_rad * std::max(1, r.iterations) + 1e-15) << "step " << s;
    previous = r;
  }
}

TEST_F(MicrosurgeryArm, SameInputGivesTheSameBits) {
  const Pose target = Target(Vec3(0.26, 0.01, 0.06));
  const IkResult a = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, Home());
  const IkResult b = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, Home());
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.position_error_m, b.position_error_m);
}

TEST_F(MicrosurgeryArm, StepLimitBoundsEveryIteration) {
  // With one iteration allowed, no joint moves further than max_step_rad from the start.
  IkConfig one;
  one.max_iterations = 1;
  one.max_step_rad = 0.05;
  const std::vector<double> q0 = Home();
  const IkResult r = SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), Target(Vec3(0.2, 0.1, 0.0)), q0, one);
  ASSERT_EQ(r.iterations, 1);
  for (std::size_t j = 0; j < q0.size(); ++j) EXPECT_LE(std::abs(r.q[j] - q0[j]), one.max_step_rad + 1e-15);
}

TEST_F(MicrosurgeryArm, BadInputThrows) {
  const Pose target = Target(Vec3(0.25, 0, 0.05));
  EXPECT_THROW(SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, std::vector<double>(5, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, std::vector<double>(7, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(SolveIk(model_, -1, X_LT_, Pose::Identity(), target, Home()), std::invalid_argument);
  EXPECT_THROW(SolveIk(model_, static_cast<int>(model_.links.size()), X_LT_, Pose::Identity(), target, Home()),
               std::invalid_argument);
  std::vector<double> nan_start = Home();
  nan_start[2] = std::nan("");
  EXPECT_THROW(SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, nan_start), std::invalid_argument);
  Pose bad_target = target;
  bad_target.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), bad_target, Home()), std::invalid_argument);
  IkConfig bad;
  bad.max_step_rad = 0;
  EXPECT_THROW(SolveIk(model_, tool_link_, X_LT_, Pose::Identity(), target, Home(), bad), std::invalid_argument);
  try {
    SolveIk(model_, 99, X_LT_, Pose::Identity(), target, Home());
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SolveIk"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
}

TEST(InverseKinematics, RevoluteContinuousPrismaticAndFixedJoints) {
  // 3 movable joints: targets are FK poses, so they are reachable exactly (6 equations, 3
  // unknowns, consistent). The continuous joint is taken past π to show it is not wrapped.
  const RobotModel m = LoadRobotModel(UrdfDir() / "each_joint_type.urdf");
  const int tool = m.FindLink("tool");
  const int c = m.FindJoint("j_continuous"), r = m.FindJoint("j_revolute"), p = m.FindJoint("j_prismatic");
  ASSERT_GE(tool, 0);
  std::vector<double> q_true(m.joints.size(), 0.0), q_start(m.joints.size(), 0.0);
  q_true[static_cast<std::size_t>(r)] = 0.4;
  q_true[static_cast<std::size_t>(c)] = 3.6;
  q_true[static_cast<std::size_t>(p)] = 0.07;
  q_start[static_cast<std::size_t>(r)] = 0.2;
  q_start[static_cast<std::size_t>(c)] = 3.2;
  q_start[static_cast<std::size_t>(p)] = 0.0;
  const Pose target = ToolPose(m, tool, Pose::Identity(), Pose::Identity(), q_true);
  const IkResult s = SolveIk(m, tool, Pose::Identity(), Pose::Identity(), target, q_start);
  EXPECT_TRUE(s.converged);
  EXPECT_LT(s.position_error_m, kPositionTol);
  EXPECT_LT(s.orientation_error_rad, kOrientationTol);
  EXPECT_GT(s.q[static_cast<std::size_t>(c)], kPi);
  ExpectWithinLimits(m, s.q);
}

TEST(InverseKinematics, MimicJointsFollowTheirMaster) {
  // mimic.urdf: the pad hangs on j_slave (q = −2 q_m + 0.1) and j_chain (q = −q_m + 0.25), both
  // mimics of j_master, which is not on the pad's chain: one variable moves the pad.
  const RobotModel m = LoadRobotModel(UrdfDir() / "mimic.urdf");
  const int pad = m.FindLink("pad"), master = m.FindJoint("j_master");
  ASSERT_GE(pad, 0);
  std::vector<double> q_true(m.joints.size(), 0.0);
  q_true[static_cast<std::size_t>(master)] = 0.3;
  const Pose target = ToolPose(m, pad, Pose::Identity(), Pose::Identity(), q_true);
  const IkResult s =
      SolveIk(m, pad, Pose::Identity(), Pose::Identity(), target, std::vector<double>(m.joints.size(), 0.0));
  EXPECT_TRUE(s.converged);
  // Through the prismatic mimic the pad moves ≥ 1 m per rad of q_master, so a converged pose
  // error ≤ 1e-7 m bounds the error of q_master by 1e-7 rad; 1e-6 leaves a decade.
  EXPECT_NEAR(s.q[static_cast<std::size_t>(master)], 0.3, 1e-6);
  for (std::size_t j = 0; j < m.joints.size(); ++j)
    if (m.joints[j].has_mimic) {
      EXPECT_DOUBLE_EQ(s.q[j], EffectiveJointPosition(m, s.q, static_cast<int>(j))) << m.joints[j].name;
    }
  ExpectWithinLimits(m, s.q);
}

TEST(InverseKinematics, KukaIiwaRandomTargetsConverge) {
  if (!fs::exists(KukaUrdf())) GTEST_SKIP() << "no " << KukaUrdf();
  const RobotModel m = LoadRobotModel(KukaUrdf());
  const int tool = m.FindLink("lbr_iiwa_link_7");
  ASSERT_GE(tool, 0);
  Pose X_LT = Pose::Identity();
  X_LT.translation() = Vec3(0, 0, 0.1);  // a point 100 mm beyond the flange
  // The iiwa reaches ~1.2 m: 0.2 rad perturbation moves the tip by up to ~0.25 m.
  RandomTargetsConverge(m, tool, X_LT, Pose::Identity(), 0.2, 100, 5u);
}

}  // namespace
}  // namespace hapnav::sim
