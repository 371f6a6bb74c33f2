#include "sim/robot/slave_world.h"

#include "sim/robot/joint_gains.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/satellite_layout.h"
#include "haptics/triangle_mesh.h"
#include "haptics/tube_mesh.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::Vec3;

constexpr double kUnitRoundoffFloat = 1.0 / (1 << 24);  // btScalar is float: u = 2^-24
constexpr double kPi = std::numbers::pi;

fs::path ArmUrdf() { return fs::path(HAPNAV_SOURCE_DIR) / "models/robot/microsurgery_arm.urdf"; }

// The arm's tool: tool_link carries a 1 mm-radius, 45 mm cylinder along its +z with the tip at
// z = 45 mm (see the URDF). The tool frame T has its origin at the tip and +z up the shaft, i.e.
// along −z of the link: a half turn about x.
SlaveWorldConfig ArmConfig() {
  SlaveWorldConfig c;
  c.tool_link = "tool_link";
  c.X_LT = Pose::Identity();
  c.X_LT.translation() = Vec3(0, 0, 0.045);
  c.X_LT.linear() = Eigen::AngleAxisd(kPi, Vec3::UnitX()).toRotationMatrix();
  c.tool.kind = haptics::ToolShapeKind::kCylinder;
  c.tool.radius_m = 1e-3;
  c.tool.length_m = 45e-3;
  return c;
}

haptics::SatelliteSet Cube26(const SlaveWorldConfig& c) {
  haptics::LayoutConfig o;
  o.kind = haptics::LayoutKind::kCube26;
  o.aura_m = 2e-3;
  return haptics::MakeLayout(c.tool, o);
}

// A pose with the tool pointing straight down: the three pitch joints (axes all along y) sum to
// π, so tool_link's +z points along −z of the world and T's +z (up the shaft) along +z.
std::vector<double> DownPose(const RobotModel& m, double shoulder, double elbow) {
  std::vector<double> q(m.joints.size(), 0.0);
  q[static_cast<std::size_t>(m.FindJoint("shoulder_pitch"))] = shoulder;
  q[static_cast<std::size_t>(m.FindJoint("elbow_pitch"))] = elbow;
  q[static_cast<std::size_t>(m.FindJoint("wrist_pitch"))] = kPi - shoulder - elbow;
  return q;
}

// PD gains per joint from the composite rigid-body inertia I_j of the subtree beyond joint j
// about its axis at q (the diagonal of the joint-space mass matrix): kp = I ω², kd = 2 ζ I ω with
// ω = 30 rad/s, ζ = 1. Then kd·h/I = 2ωh = 0.06 < 2 and kp·h²/I = (ωh)² = 9e-4 ≪ 1 for every
// joint — the BulletRobot stability rule holds for the lightest one (tool_roll, I ≈ 1e-9 kg·m²)
// by construction — with a closed-loop time constant of 1/ω ≈ 33 ms.
constexpr double kOmega = 30.0;
void Gains(const RobotModel& m, const std::vector<double>& q, std::vector<double>* kp, std::vector<double>* kd) {
  CriticallyDampedGains(m, q, kOmega, kp, kd);
}

void Hold(SlaveWorld& w, const std::vector<double>& q) {
  std::vector<double> kp, kd;
  Gains(w.robot().model(), q, &kp, &kd);
  w.robot().SetJointTargets(q, kp, kd);
}

double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// Depth of the tool's flat bottom disc below a horizontal plane at z_top: the disc's lowest
// point is the tip minus r·sin(tilt) (exact for a disc whose contact patch lies inside the face).
double SignedDepth(const Pose& X_WT, double radius, double z_top) {
  const double a_z = X_WT.linear()(2, 2);
  const double lowest = X_WT.translation().z() - radius * std::sqrt(std::max(0.0, 1.0 - a_z * a_z));
  return z_top - lowest;
}
double ExpectedDepth(const Pose& X_WT, double radius, double z_top) {
  return std::max(0.0, SignedDepth(X_WT, radius, z_top));
}

// Accuracy of the monitor's depth (sim/robot/slave_world.h): it reads the box's exact analytic field on
// a sample of the tool surface that holds 64 points on each rim. The deepest point of a tilted
// flat end lies on its rim, at most π/64 of arc from a sample point, which then sits
// r·(1 − cos(π/64)) · sin(tilt) ≤ 1.2e-3 · 1 mm higher: the reading under-reads by ≤ 1.2 µm.
// Bullet holds the tool pose in float, but the expectation is computed from the same ToolPose(),
// so that rounding does not enter; the field's own arithmetic adds ≈ 1e-15 m.
constexpr double kDepthTol = 1.3e-6;

TEST(SlaveWorld, ArmHoldsAPoseUnderGravityWithPdAndGravityCompensation) {
  const RobotModel model = LoadRobotModel(ArmUrdf());
  const SlaveWorldConfig config = ArmConfig();
  SlaveWorld w(model, config, Cube26(config));
  const auto q0 = DownPose(model, 0.9, 1.6);
  w.robot().SetJointPositions(q0);
  Hold(w, q0);
  w.Refresh();
  const Pose X0 = w.ToolPose();
  // Without compensation the arm would sag by G_j / kp_j at steady state; report the largest so
  // the hold below is seen to beat it by orders of magnitude.
  const auto G = w.robot().GravityCompensation();
  std::vector<double> kp, kd;
  Gains(model, q0, &kp, &kd);
  double sag = 0;
  for (std::size_t j = 0; j < G.size(); ++j)
    if (kp[j] > 0) sag = std::max(sag, std::abs(G[j]) / kp[j]);
  ASSERT_GT(sag, 1e-2);  // gravity matters: ≥ 10 mrad of uncompensated sag
  for (int i = 0; i < 2000; ++i) w.Step();
  // At rest, G(q) balances gravity exactly up to float rounding of the torques (relative
  // ≈ 1e-6): the residual is ≈ 1e-6 × sag, plus the solver's float noise on q (≈ 1e-7 rad per
  // step, damped by the PD). 1e-5 rad is ≥ 1000× below the uncompensated sag.
  EXPECT_LT(MaxAbsDiff(w.robot().JointPositions(), q0), 1e-5);
  EXPECT_LT(MaxAbsDiff(w.robot().JointVelocities(), std::vector<double>(q0.size(), 0.0)), 1e-4);
  // Tip drift ≤ lever (≤ 0.5 m) × 1e-5 rad = 5 µm.
  EXPECT_LT((w.ToolPose().translation() - X0.translation()).norm(), 5e-6);
  EXPECT_DOUBLE_EQ(w.time_s(), 2.0);
}

TEST(SlaveWorld, SatelliteSpheresAndToolObjectFollowTheTool) {
  const RobotModel model = LoadRobotModel(ArmUrdf());
  const SlaveWorldConfig config = ArmConfig();
  const haptics::SatelliteSet set = Cube26(config);
  SlaveWorld w(model, config, set);
  const auto q0 = DownPose(model, 0.9, 1.6), q1 = DownPose(model, 0.5, 1.2);
  w.robot().SetJointPositions(q0);
  Hold(w, q1);  // a step in the targets: the tool swings through a large motion
  for (int i = 0; i < 300; ++i) {
    w.Step();
    const Pose X_WT = w.ToolPose();
    const auto p_W = w.SatellitePositions();
    ASSERT_EQ(p_W.size(), set.points.size());
    for (std::size_t k = 0; k < p_W.size(); ++k) {
      // Bullet stores float(X_WT · p_T), rounded to nearest per component: |error| ≤ u·|p|.
      const Vec3 exact = X_WT * set.points[k].p_T;
      EXPECT_LE((p_W[k] - exact).norm(), 1.01 * kUnitRoundoffFloat * exact.norm()) << "step " << i << " sat " << k;
    }
    // The tool object's centre is half way up the shaft; same rounding bound.
    const Vec3 centre = X_WT * Vec3(0, 0, 0.5 * config.tool.length_m);
    EXPECT_LE((w.ToolObjectPose().translation() - centre).norm(), 1.01 * kUnitRoundoffFloat * centre.norm());
  }
  // The arm really moved (the check above is not vacuous): > 1 cm.
  EXPECT_GT((w.ToolPose().translation() -
             LinkPoses(model, q0)[static_cast<std::size_t>(model.FindLink("tool_link"))].translation())
                .norm(),
            1e-2);
}

// A scripted approach: the targets go from q_above to q_contact (smoothstep, 300 ms), hold
// 300 ms, go back (300 ms) and hold 200 ms. The tissue box's top is d above the tip at q_contact.
struct ApproachRun {
  std::vector<ContactEvent> events;
  std::vector<Pose> tool_poses;
  std::vector<double> penetration, expected;
  std::vector<double> gap;  // signed: z_top − lowest point of the tool end (> 0 inside)
};

constexpr double kDepth = 0.5e-3;  // d: < r − margins, so every depth reading is the face's
const Vec3 kBoxHalf(50e-3, 50e-3, 10e-3);

ApproachRun RunApproach(const RobotModel& model) {
  const SlaveWorldConfig config = ArmConfig();
  SlaveWorld w(model, config, Cube26(config));
  const auto q_contact = DownPose(model, 0.9, 1.6), q_above = DownPose(model, 0.9, 1.56);
  const Pose X_WT_contact =
      LinkPoses(model, q_contact)[static_cast<std::size_t>(model.FindLink("tool_link"))] * config.X_LT;
  const double z_top = X_WT_contact.translation().z() + kDepth;
  // Box centre such that the tip sits at (+20, −20) mm from it: 28 mm from the top face's
  // diagonal (vertex (−,−) to (+,+)) and 30 mm from its edges.
  Pose X_WO = Pose::Identity();
  X_WO.translation() = X_WT_contact.translation() - Vec3(20e-3, -20e-3, 0);
  X_WO.translation().z() = z_top - kBoxHalf.z();
  const int id = w.AddTissue("box", haptics::TransformMesh(haptics::MakeBoxMesh(kBoxHalf), X_WO),
                             std::make_shared<haptics::BoxField>(X_WO, kBoxHalf));
  w.robot().SetJointPositions(q_above);
  w.Refresh();
  ApproachRun run;
  auto smooth = [](double s) {
    s = std::clamp(s, 0.0, 1.0);
    return s * s * (3 - 2 * s);
  };
  for (int i = 0; i < 1100; ++i) {
    const double t = i * 1e-3;
    const double s = t < 0.6 ? smooth(t / 0.3) : 1.0 - smooth((t - 0.6) / 0.3);
    std::vector<double> q(q_above.size());
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = (1 - s) * q_above[j] + s * q_contact[j];
    Hold(w, q);
    w.Step();
    run.tool_poses.push_back(w.ToolPose());
    run.penetration.push_back(w.CurrentPenetration(id));
    run.expected.push_back(ExpectedDepth(w.ToolPose(), config.tool.radius_m, z_top));
    run.gap.push_back(SignedDepth(w.ToolPose(), config.tool.radius_m, z_top));
  }
  w.Finish();
  run.events = w.contacts();
  return run;
}

TEST(SlaveWorld, ContactMonitorReportsOneEventWithTheKnownDepth) {
  const RobotModel model = LoadRobotModel(ArmUrdf());
  // q_above must start the tool clear of the box (≥ 1 mm above its top).
  const SlaveWorldConfig config = ArmConfig();
  const double z_contact =
      (LinkPoses(model, DownPose(model, 0.9, 1.6))[static_cast<std::size_t>(model.FindLink("tool_link"))] * config.X_LT)
          .translation()
          .z();
  const double z_above =
      (LinkPoses(model, DownPose(model, 0.9, 1.56))[static_cast<std::size_t>(model.FindLink("tool_link"))] *
       config.X_LT)
          .translation()
          .z();
  ASSERT_GT(z_above - (z_contact + kDepth), 1e-3);

  const ApproachRun run = RunApproach(model);
  double max_expected = 0, max_error = 0;
  for (std::size_t i = 0; i < run.penetration.size(); ++i) {
    max_expected = std::max(max_expected, run.expected[i]);
    max_error = std::max(max_error, std::abs(run.penetration[i] - run.expected[i]));
  }
  EXPECT_LT(max_error, kDepthTol);  // every step's reading is the geometric depth
  ASSERT_EQ(run.events.size(), 1u);
  const ContactEvent& e = run.events[0];
  EXPECT_EQ(e.tissue, "box");
  EXPECT_LT(e.start_s, e.end_s);
  EXPECT_LT(e.end_s, 1.1);  // closed by moving away, not by Finish()
  // The deepest reading is the deepest geometric depth (the coupled arm may pass q_contact on the
  // way in, so that can exceed d).
  EXPECT_NEAR(e.deepest_m, max_expected, kDepthTol);
  // By the end of the 300 ms hold (ωt = 9 for ω = 30 rad/s) a critically damped loop has left
  // (1 + ωt)·e^(−ωt) = 1.23e-3 of its lag, and the lag is at most the move itself, z_above − z_contact:
  // the reading then is d within that plus the monitor's tolerance.
  const double settle = 10.0 * std::exp(-9.0) * (z_above - z_contact);
  EXPECT_NEAR(run.penetration[599], kDepth, settle + kDepthTol);
  // The event brackets the contact: it opens no later than the first step deeper than the
  // tolerance and no earlier than the first step within the tolerance of the surface; likewise it
  // closes between the last step within the tolerance and the step after the last one deeper.
  auto first_time = [&](double level) {
    for (std::size_t i = 0; i < run.gap.size(); ++i)
      if (run.gap[i] > level) return (i + 1) * 1e-3;
    return -1.0;
  };
  auto last_time = [&](double level) {
    for (std::size_t i = run.gap.size(); i-- > 0;)
      if (run.gap[i] > level) return (i + 1) * 1e-3;
    return -1.0;
  };
  EXPECT_GE(e.start_s, first_time(-kDepthTol) - 1e-9);
  EXPECT_LE(e.start_s, first_time(kDepthTol) + 1e-9);
  EXPECT_GE(e.end_s, last_time(kDepthTol) + 1e-3 - 1e-9);
  EXPECT_LE(e.end_s, last_time(-kDepthTol) + 1e-3 + 1e-9);
}

TEST(SlaveWorld, SameStepsGiveIdenticalContactsAndToolPoses) {
  const RobotModel model = LoadRobotModel(ArmUrdf());
  const ApproachRun a = RunApproach(model), b = RunApproach(model);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].tissue, b.events[i].tissue);
    EXPECT_EQ(a.events[i].start_s, b.events[i].start_s);
    EXPECT_EQ(a.events[i].end_s, b.events[i].end_s);
    EXPECT_EQ(a.events[i].deepest_m, b.events[i].deepest_m);
  }
  ASSERT_EQ(a.tool_poses.size(), b.tool_poses.size());
  for (std::size_t i = 0; i < a.tool_poses.size(); ++i) {
    ASSERT_EQ(a.tool_poses[i].matrix(), b.tool_poses[i].matrix()) << "step " << i;  // bit for bit
    ASSERT_EQ(a.penetration[i], b.penetration[i]) << "step " << i;
  }
}

TEST(SlaveWorld, TissueNeverPushesTheRobot) {
  // A box whose top face the tool and its link cross: with the filters, the run is bit for bit the run
  // without tissue (no contact constraint ever reaches the solver).
  const RobotModel model = LoadRobotModel(ArmUrdf());
  const SlaveWorldConfig config = ArmConfig();
  auto run = [&](bool with_tissue) {
    SlaveWorld w(model, config, Cube26(config));
    const auto q0 = DownPose(model, 0.9, 1.6), q1 = DownPose(model, 0.6, 1.4);
    if (with_tissue) {
      // Its top face cuts the tool 20 mm above the tip and the tool link's own collider.
      const Vec3 tip =
          (LinkPoses(model, q0)[static_cast<std::size_t>(model.FindLink("tool_link"))] * config.X_LT).translation();
      const Pose X_WO(Eigen::Translation3d(tip + Vec3(0, 0, 20e-3 - 0.1)));
      w.AddTissue("block", haptics::TransformMesh(haptics::MakeBoxMesh(Vec3(0.1, 0.1, 0.1)), X_WO),
                  std::make_shared<haptics::BoxField>(X_WO, Vec3(0.1, 0.1, 0.1)));
    }
    w.robot().SetJointPositions(q0);
    Hold(w, q1);
    std::vector<Pose> poses;
    for (int i = 0; i < 300; ++i) {
      w.Step();
      poses.push_back(w.ToolPose());
    }
    w.robot().SetJointPositions(q0);
    w.Refresh();
    return std::make_pair(poses, w.tissue_count() ? w.CurrentPenetration(0) : 0.0);
  };
  const auto [free_poses, free_pen] = run(false);
  const auto [tissue_poses, tissue_pen] = run(true);
  EXPECT_GT(tissue_pen, 0.5e-3);  // the tool crosses the block's top face
  ASSERT_EQ(free_poses.size(), tissue_poses.size());
  for (std::size_t i = 0; i < free_poses.size(); ++i)
    ASSERT_EQ(free_poses[i].matrix(), tissue_poses[i].matrix()) << "step " << i;
}

TEST(SlaveWorld, SetTissuePoseMovesTheCollider) {
  const RobotModel model = LoadRobotModel(ArmUrdf());
  const SlaveWorldConfig config = ArmConfig();
  SlaveWorld w(model, config, Cube26(config));
  const auto q0 = DownPose(model, 0.9, 1.6);
  w.robot().SetJointPositions(q0);
  Hold(w, q0);
  // The box in its own frame O, at X_WO = identity: around the robot's base, far below the tip.
  const int id = w.AddTissue("pulsing", haptics::MakeBoxMesh(kBoxHalf),
                             std::make_shared<haptics::BoxField>(Pose::Identity(), kBoxHalf));
  w.Step();
  EXPECT_EQ(w.CurrentPenetration(id), 0.0);
  const Pose X_WT = w.ToolPose();
  // Move it under the tool, turned 0.3 rad about z, its top d above the tip and the tip 20 mm
  // from the top face's diagonal and edges (in O: tip at (+20, −20) mm → rotate into W).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  Pose X_WO = Pose::Identity();
  X_WO.linear() = R;
  X_WO.translation() = X_WT.translation() - R * Vec3(20e-3, -20e-3, 0);
  X_WO.translation().z() = X_WT.translation().z() + kDepth - kBoxHalf.z();
  w.SetTissuePose(id, X_WO);
  // Bullet holds the collider's pose in float: ≤ u·|p| in position, a few u in the rotation. The
  // field is placed at X_WO exactly.
  EXPECT_LE((w.TissuePose(id).translation() - X_WO.translation()).norm(),
            1.01 * kUnitRoundoffFloat * X_WO.translation().norm());
  EXPECT_LT((w.TissuePose(id).linear() - R).norm(), 1e-6);
  w.Step();
  const double z_top = X_WO.translation().z() + kBoxHalf.z();
  EXPECT_NEAR(w.CurrentPenetration(id), ExpectedDepth(w.ToolPose(), config.tool.radius_m, z_top), kDepthTol);
  EXPECT_NEAR(w.CurrentPenetration(id), kDepth, kDepthTol + 1e-6);  // the arm holds (test above)
  ASSERT_EQ(w.contacts().size(), 1u);
  // Pulse down by 2 mm: contact ends.
  X_WO.translation().z() -= 2e-3;
  w.SetTissuePose(id, X_WO);
  w.Step();
  EXPECT_EQ(w.CurrentPenetration(id), 0.0);
  ASSERT_EQ(w.contacts().size(), 1u);
  EXPECT_EQ(w.contacts()[0].tissue, "pulsing");
  EXPECT_DOUBLE_EQ(w.contacts()[0].start_s, 2e-3);
  EXPECT_DOUBLE_EQ(w.contacts()[0].end_s, 3e-3);
  EXPECT_NEAR(w.contacts()[0].deepest_m, kDepth, kDepthTol + 1e-6);
  // Up again: a second event, left open and closed by Finish().
  X_WO.translation().z() += 2e-3;
  w.SetTissuePose(id, X_WO);
  w.Step();
  w.Finish();
  ASSERT_EQ(w.contacts().size(), 2u);
  EXPECT_DOUBLE_EQ(w.contacts()[1].start_s, 4e-3);
  EXPECT_DOUBLE_EQ(w.contacts()[1].end_s, 4e-3);
}

// The case a triangle-mesh depth gets wrong: the tool's flat end pushed 0.5 mm into a thin
// nerve (a 1.5 mm-diameter tube across its path). The monitor reads the nerve's own field, so the
// depth is the geometric one: the nerve's top lies r_n above its axis, the end disc is level
// (the tool points straight down), so depth = z_axis + r_n − z_tip, within kDepthTol (the disc's
// lowest points form the whole face, which the sample covers; a level disc loses nothing on the
// rim bound).
TEST(SlaveWorld, ContactMonitorReadsTheDepthInAThinNerve) {
  const RobotModel model = LoadRobotModel(ArmUrdf());
  const SlaveWorldConfig config = ArmConfig();
  SlaveWorld w(model, config);
  const auto q = DownPose(model, 0.9, 1.6);
  w.robot().SetJointPositions(q);
  w.Refresh();
  const Pose X_WT = w.ToolPose();
  // Straight down up to Bullet's float rounding of the pose (≈ 1e-7 rad): the axis' horizontal
  // part, sin(tilt), is below 1e-6, so the end disc dips ≤ 1 mm × 1e-6 = 1 nm on one side.
  ASSERT_GT(X_WT.linear()(2, 2), 0.0);
  ASSERT_LT(std::hypot(X_WT.linear()(0, 2), X_WT.linear()(1, 2)), 1e-6);
  constexpr double kNerveRadius = 0.75e-3, kIn = 0.5e-3;
  const Vec3 axis_point = X_WT.translation() - Vec3(0, 0, kNerveRadius - kIn);
  const Vec3 a = axis_point - Vec3(0, 10e-3, 0), b = axis_point + Vec3(0, 10e-3, 0);
  const int id = w.AddTissue("nerve", haptics::MakeTubeMesh({a, b}, kNerveRadius),
                             std::make_shared<haptics::CapsuleField>(a, b, kNerveRadius));
  w.Refresh();
  EXPECT_NEAR(w.CurrentPenetration(id), kIn, kDepthTol);
  ASSERT_EQ(w.contacts().size(), 1u);
  EXPECT_NEAR(w.contacts()[0].deepest_m, kIn, kDepthTol);
}

TEST(SlaveWorld, RejectsBadInput) {
  const RobotModel model = LoadRobotModel(ArmUrdf());
  SlaveWorldConfig config = ArmConfig();
  config.tool_link = "no_such_link";
  EXPECT_THROW(SlaveWorld(model, config), std::invalid_argument);
  config = ArmConfig();
  config.satellite_radius_m = 0;
  EXPECT_THROW(SlaveWorld(model, config), std::invalid_argument);
  SlaveWorld w(model, ArmConfig());
  const auto box_field = std::make_shared<haptics::BoxField>(Pose::Identity(), kBoxHalf);
  EXPECT_THROW(w.AddTissue("", haptics::MakeBoxMesh(kBoxHalf), box_field), std::invalid_argument);
  EXPECT_THROW(w.AddTissue("empty", haptics::TriangleMesh{}, box_field), std::invalid_argument);
  EXPECT_THROW(w.AddTissue("no field", haptics::MakeBoxMesh(kBoxHalf), nullptr), std::invalid_argument);
  w.AddTissue("a", haptics::MakeBoxMesh(kBoxHalf), box_field);
  EXPECT_THROW(w.AddTissue("a", haptics::MakeBoxMesh(kBoxHalf), box_field), std::invalid_argument);
  EXPECT_THROW(w.SetTissuePose(1, Pose::Identity()), std::out_of_range);
  EXPECT_THROW(w.CurrentPenetration(-1), std::out_of_range);
}

}  // namespace
}  // namespace hapnav::sim
