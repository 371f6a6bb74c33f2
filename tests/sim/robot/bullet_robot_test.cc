#include "sim/robot/bullet_robot.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kStep = 1e-3;  // s, the simulator's tick (docs/design.md §2)
// btScalar is float: unit roundoff 2^-24 ≈ 6e-8. Each of ≤ 8 joint compositions rounds a few
// times (≈ 4 u) relative to its lever arm, so poses agree to ≈ 8·4·u ≈ 2e-6 per metre of chain.
constexpr double kFloatChainTolPerMetre = 2e-6;

fs::path UrdfDir() { return fs::path(HAPNAV_SOURCE_DIR) / "tests/data/urdf"; }
fs::path KukaUrdf() { return fs::path(HAPNAV_REAL_DATA_DIR) / "kuka_iiwa/model.urdf"; }

struct World {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  explicit World(double gravity_z) { world.setGravity(btVector3(0, 0, btScalar(gravity_z))); }
  void Step() { world.stepSimulation(btScalar(kStep), 0); }  // exactly one internal step
};

// Chain length: sum of joint offsets and the largest prismatic travel, m (≥ 1 for the tolerance).
double ChainLength(const RobotModel& m) {
  double L = 0;
  for (const auto& j : m.joints) {
    L += j.X_PJ.translation().norm();
    if (j.type == RobotJoint::kPrismatic) L += std::max(std::abs(j.lower), std::abs(j.upper));
  }
  return std::max(1.0, L);
}

std::vector<double> RandomQ(const RobotModel& m, std::mt19937& rng) {
  std::vector<double> q(m.joints.size(), 0.0);
  for (std::size_t j = 0; j < q.size(); ++j) {
    const auto& joint = m.joints[j];
    const double lo = std::isfinite(joint.lower) ? joint.lower : -std::numbers::pi;
    const double hi = std::isfinite(joint.upper) ? joint.upper : std::numbers::pi;
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

void ExpectPosesMatchKinematics(const RobotModel& model, btMultiBodyDynamicsWorld* world, int trials) {
  BulletRobot robot(model, world);
  const double tol = kFloatChainTolPerMetre * ChainLength(model);
  std::mt19937 rng(7);
  for (int t = 0; t < trials; ++t) {
    const auto q = RandomQ(model, rng);
    robot.SetJointPositions(q);
    const auto X = LinkPoses(model, q);
    for (std::size_t k = 0; k < model.links.size(); ++k) {
      const Pose B = robot.LinkPose(static_cast<int>(k));
      EXPECT_LT((B.translation() - X[k].translation()).norm(), tol) << model.links[k].name << " trial " << t;
      EXPECT_LT((B.linear() - X[k].linear()).norm(), tol) << model.links[k].name << " trial " << t;
    }
  }
}

TEST(BulletRobot, LinkPosesEqualKinematicsForRandomQ) {
  World w(0);
  const RobotModel model = LoadRobotModel(UrdfDir() / "each_joint_type.urdf");
  {
    BulletRobot robot(model, &w.world);
    EXPECT_EQ(robot.dof(), 3);
  }
  ExpectPosesMatchKinematics(model, &w.world, 20);
  ExpectPosesMatchKinematics(LoadRobotModel(UrdfDir() / "mimic.urdf"), &w.world, 20);
}

TEST(BulletRobot, ZeroGravityStepWithoutControlLeavesStateUnchanged) {
  World w(0);
  const RobotModel model = LoadRobotModel(UrdfDir() / "each_joint_type.urdf");
  BulletRobot robot(model, &w.world);
  std::mt19937 rng(11);
  robot.SetJointPositions(RandomQ(model, rng));
  const auto q0 = robot.JointPositions();
  w.Step();
  const auto q1 = robot.JointPositions(), v1 = robot.JointVelocities();
  // At rest with no force, every acceleration is a sum of products with zero: the step may move q
  // by at most one float rounding of |q| ≤ π (2.4e-7); velocities stay ~0.
  for (std::size_t j = 0; j < q0.size(); ++j) {
    EXPECT_NEAR(q1[j], q0[j], 4e-7) << j;
    EXPECT_NEAR(v1[j], 0.0, 1e-6) << j;
  }
}

TEST(BulletRobot, MimicJointFollowsMasterThroughGearConstraint) {
  World w(0);
  const RobotModel model = LoadRobotModel(UrdfDir() / "mimic.urdf");
  BulletRobot robot(model, &w.world);
  const int master = model.FindJoint("j_master"), slave = model.FindJoint("j_slave"),
            chain = model.FindJoint("j_chain");
  std::vector<double> q(model.joints.size(), 0.0);
  q[static_cast<std::size_t>(master)] = 0.3;
  robot.SetJointPositions(q);
  auto error = [&](int j) {
    const auto now = robot.JointPositions();
    const auto& joint = model.joints[static_cast<std::size_t>(j)];
    return now[static_cast<std::size_t>(j)] - (joint.multiplier * now[static_cast<std::size_t>(master)] + joint.offset);
  };
  EXPECT_NEAR(error(slave), 0, 1e-6);  // SetJointPositions applied the mimic rule
  // Disturb the slave by 0.2 rad, then drive the master to 0.6 rad with a PD and hold. Inertia
  // seen by the master: its finger (7e-4) + 2² × the slave subtree (≈ 2e-3) + 1² × the pad's 0.05 kg
  // on the prismatic mimic ≈ 0.06 kg·m²; kp = 1, kd = 0.5 give ω ≈ 4 rad/s, ζ ≈ 1, kd·h/I ≈ 0.01.
  robot.multibody()->setJointPos(slave, btScalar(-0.5 + 0.2));
  std::vector<double> target = q, kp(q.size(), 0.0), kd(q.size(), 0.0);
  target[static_cast<std::size_t>(master)] = 0.6;
  kp[static_cast<std::size_t>(master)] = 1.0;
  kd[static_cast<std::size_t>(master)] = 0.5;
  robot.SetJointTargets(target, kp, kd);
  for (int i = 0; i < 3000; ++i) {
    robot.ApplyJointControl();
    w.Step();
  }
  // The gear removes erp_world = 0.2 of the error per step: after 3000 steps the initial 0.2 rad
  // is 0.2·0.8^3000 ≈ 0, and the master is at rest (below), so the lag of the iterative solver
  // behind a moving master (two gears share it) is gone; what remains is float rounding of q (≈ 6e-8) amplified by
  // 1/0.2 and the solver's residual while the master moved — 1e-5 is > 30× that floor.
  EXPECT_NEAR(error(slave), 0, 1e-5);
  EXPECT_NEAR(error(chain), 0, 1e-5);
  // The master reached its target: critically damped, ω ≈ 4 rad/s, the 0.3 rad step decays as
  // (1 + ωt) e^(−ωt) ≈ 8e-5 of itself after 3 s; 1e-3 rad leaves room for a ±50 % inertia estimate.
  EXPECT_NEAR(robot.JointPositions()[static_cast<std::size_t>(master)], 0.6, 1e-3);
}

TEST(BulletRobot, MeshesBecomeConvexHullsWithThinMargin) {
  World w(0);
  const RobotModel model = LoadRobotModel(UrdfDir() / "meshes.urdf");
  BulletRobot robot(model, &w.world);
  const btMultiBodyLinkCollider* col = robot.multibody()->getLink(0).m_collider;
  ASSERT_NE(col, nullptr);
  btVector3 lo, hi;
  col->getCollisionShape()->getAabb(col->getWorldTransform(), lo, hi);
  // The 0.02 m cube scaled (2, 1, 0.5) at z = 0.05 + 0.02: half extents (0.02, 0.01, 0.005).
  // The hull's surface lies one margin (0.1 mm) outside its vertices; Bullet's AABBs are
  // conservative and add the margin again at the hull and once more at the compound: the box
  // lies within 3 margins of the scaled cube (far from the 0.04 m default); float adds < 1e-7 m.
  const Vec3 centre(0, 0, 0.07), half(0.02, 0.01, 0.005);
  const double m = BulletRobot::kCollisionMarginM;
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(lo[a], centre[a] - half[a] + 1e-7) << a;
    EXPECT_GE(lo[a], centre[a] - half[a] - 3 * m - 1e-6) << a;
    EXPECT_GE(hi[a], centre[a] + half[a] - 1e-7) << a;
    EXPECT_LE(hi[a], centre[a] + half[a] + 3 * m + 1e-6) << a;
  }
}

TEST(BulletRobot, KukaBuildsAndMatchesKinematics) {
  if (!fs::exists(KukaUrdf())) GTEST_SKIP() << "real data absent: " << KukaUrdf();
  World w(-9.81);
  const RobotModel model = LoadRobotModel(KukaUrdf());
  {
    BulletRobot robot(model, &w.world);
    EXPECT_EQ(robot.dof(), 7);
  }
  ExpectPosesMatchKinematics(model, &w.world, 10);
}

TEST(BulletRobot, KukaHoldsPoseUnderGravityWithPdAndGravityCompensation) {
  if (!fs::exists(KukaUrdf())) GTEST_SKIP() << "real data absent: " << KukaUrdf();
  World w(-9.81);
  const RobotModel model = LoadRobotModel(KukaUrdf());
  BulletRobot robot(model, &w.world);
  const std::vector<double> q0 = {0.3, 0.7, -0.4, -1.2, 0.5, 0.8, 0.1};
  robot.SetJointPositions(q0);
  // Gains for the lightest joint (7: I ≈ 1e-3 kg·m²): kd·h/I = 0.5 < 2, kp·h²/I = 0.02 ≪ 1.
  const std::vector<double> kp(7, 20.0), kd(7, 0.5);
  robot.SetJointTargets(q0, kp, kd);
  const Vec3 p_tip0 = robot.LinkPose(7).translation();
  for (int i = 0; i < 1000; ++i) {
    robot.ApplyJointControl();
    w.Step();
  }
  // Without compensation the arm would sag by G/kp ≈ 80 N·m / 20 ≈ 4 rad. With it, what is left is
  // the float mismatch between Bullet's gravity and ours: ≈ 10 u · 80 N·m ≈ 5e-5 N·m, a static
  // deflection of δτ/kp ≈ 3e-6 rad, at most doubled by the underdamped proximal joints'
  // overshoot. Bound: 1e-4 rad per joint (> 10× margin), and the tip within Σ δq · 1.3 m.
  const auto q = robot.JointPositions();
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(q[j], q0[j], 1e-4) << model.joints[j].name;
  EXPECT_LT((robot.LinkPose(7).translation() - p_tip0).norm(), 7 * 1e-4 * 1.3);
}

}  // namespace
}  // namespace hapnav::sim
