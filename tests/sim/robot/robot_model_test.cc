#include "sim/robot/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <unistd.h>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

fs::path UrdfDir() { return fs::path(HAPNAV_SOURCE_DIR) / "tests/data/urdf"; }

// Double-precision FK over ≤ 4 joints of sub-metre links: each transform product rounds at
// ~1e-16 relative, so 1e-12 leaves four orders of margin while catching any wrong sign or order.
constexpr double kFkTol = 1e-12;

std::string LoadError(const fs::path& file) {
  try {
    LoadRobotModel(file);
  } catch (const RobotModelError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotModel, EachJointTypeParsesTypesLimitsAxes) {
  const RobotModel m = LoadRobotModel(UrdfDir() / "each_joint_type.urdf");
  EXPECT_EQ(m.name, "each_joint_type");
  ASSERT_EQ(m.links.size(), 5u);
  ASSERT_EQ(m.joints.size(), 4u);
  EXPECT_EQ(m.root_link, 0);
  EXPECT_EQ(m.links[0].name, "base");
  const int r = m.FindJoint("j_revolute"), c = m.FindJoint("j_continuous"), p = m.FindJoint("j_prismatic"),
            f = m.FindJoint("j_fixed");
  ASSERT_GE(r, 0);
  ASSERT_GE(c, 0);
  ASSERT_GE(p, 0);
  ASSERT_GE(f, 0);
  EXPECT_EQ(m.FindJoint("nope"), -1);
  EXPECT_EQ(m.FindLink("nope"), -1);
  EXPECT_EQ(m.joints[r].type, RobotJoint::kRevolute);
  EXPECT_EQ(m.joints[c].type, RobotJoint::kContinuous);
  EXPECT_EQ(m.joints[p].type, RobotJoint::kPrismatic);
  EXPECT_EQ(m.joints[f].type, RobotJoint::kFixed);
  // Depth-first order: a joint's child is the link after it.
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    EXPECT_EQ(m.joints[j].child_link, static_cast<int>(j) + 1);
    EXPECT_EQ(m.links[j + 1].parent_joint, static_cast<int>(j));
  }
  EXPECT_EQ(m.joints[r].parent_link, m.FindLink("base"));
  EXPECT_EQ(m.joints[r].child_link, m.FindLink("l1"));
  // The URDF axis (0 0 2) is normalised.
  EXPECT_TRUE(m.joints[r].axis_J.isApprox(Vec3::UnitZ(), 1e-15));
  EXPECT_DOUBLE_EQ(m.joints[r].lower, -1.5);
  EXPECT_DOUBLE_EQ(m.joints[r].upper, 1.5);
  EXPECT_DOUBLE_EQ(m.joints[r].velocity, 2);
  EXPECT_DOUBLE_EQ(m.joints[r].effort, 30);
  EXPECT_TRUE(std::isinf(m.joints[c].lower) && m.joints[c].lower < 0);
  EXPECT_TRUE(std::isinf(m.joints[c].upper) && m.joints[c].upper > 0);
  EXPECT_TRUE(std::isinf(m.joints[c].effort));
  EXPECT_DOUBLE_EQ(m.joints[p].lower, -0.05);
  EXPECT_DOUBLE_EQ(m.joints[p].upper, 0.1);
  EXPECT_TRUE(m.joints[p].axis_J.isApprox(Vec3::UnitY(), 1e-15));
  EXPECT_TRUE(m.joints[r].X_PJ.translation().isApprox(Vec3(0, 0, 0.5), 1e-15));
  for (const auto& j : m.joints) EXPECT_FALSE(j.has_mimic);
}

TEST(RobotModel, InertialRotatedIntoLinkFrameAndGeometriesRead) {
  const RobotModel m = LoadRobotModel(UrdfDir() / "each_joint_type.urdf");
  const RobotLink& l1 = m.links[static_cast<std::size_t>(m.FindLink("l1"))];
  EXPECT_DOUBLE_EQ(l1.mass, 2);
  EXPECT_TRUE(l1.com_L.isApprox(Vec3(0.15, 0, 0), 1e-15));
  // I_L = Rz(0.5) diag(0.01, 0.02, 0.025) Rz(0.5)^T: xx = d1 c² + d2 s², xy = c s (d1 − d2);
  // a handful of roundings of O(0.02): 1e-15 absolute.
  const double co = std::cos(0.5), si = std::sin(0.5);
  EXPECT_NEAR(l1.inertia(0, 0), 0.01 * co * co + 0.02 * si * si, 1e-15);
  EXPECT_NEAR(l1.inertia(0, 1), co * si * (0.01 - 0.02), 1e-15);
  EXPECT_NEAR(l1.inertia(1, 0), l1.inertia(0, 1), 1e-15);
  EXPECT_NEAR(l1.inertia(2, 2), 0.025, 1e-15);
  ASSERT_EQ(l1.collisions.size(), 1u);
  EXPECT_EQ(l1.collisions[0].kind, RobotGeometry::kCylinder);
  EXPECT_DOUBLE_EQ(l1.collisions[0].size.x(), 0.03);
  EXPECT_DOUBLE_EQ(l1.collisions[0].size.y(), 0.3);
  const RobotLink& base = m.links[0];
  ASSERT_EQ(base.collisions.size(), 1u);
  EXPECT_EQ(base.collisions[0].kind, RobotGeometry::kBox);
  EXPECT_TRUE(base.collisions[0].size.isApprox(Vec3(0.2, 0.1, 0.05), 1e-15));
  const RobotLink& l2 = m.links[static_cast<std::size_t>(m.FindLink("l2"))];
  ASSERT_EQ(l2.collisions.size(), 1u);
  EXPECT_EQ(l2.collisions[0].kind, RobotGeometry::kSphere);
  EXPECT_DOUBLE_EQ(l2.collisions[0].size.x(), 0.04);
  EXPECT_TRUE(l2.collisions[0].X_LG.translation().isApprox(Vec3(0, 0.1, 0), 1e-15));
  EXPECT_NEAR(l2.inertia(0, 1), 0.001, 1e-18);
}

TEST(RobotModel, ForwardKinematicsMatchesHandComputedPoses) {
  const RobotModel m = LoadRobotModel(UrdfDir() / "each_joint_type.urdf");
  // Chain: T(0,0,.5) Rz(q1) · T(.3,0,0) Rx(π/2) Rz(q2) · T(0,.2+q3,0) · T(0,.05,0) Rz(π/2).
  {
    const auto X = LinkPoses(m, {0, 0, 0, 123.0});  // the fixed joint's entry is ignored
    ASSERT_EQ(X.size(), 5u);
    EXPECT_TRUE(X[0].isApprox(Pose::Identity(), kFkTol));
    // q = 0: l2's y axis is world z, so l3 sits 0.2 m above l2 and the tool 0.05 m above l3.
    EXPECT_TRUE(X[4].translation().isApprox(Vec3(0.3, 0, 0.75), kFkTol));
  }
  {
    // q1 = π/2: l1's x is world y, l2 at (0, .3, .5); q2 = π/2 turns l2's y to world −y, so
    // l3 = l2 − 0.3 y (with q3 = 0.1) and the tool 0.05 m further along −y; the tool's x axis is
    // Rz(π/2) Rx(π/2) Rz(π) x = −y.
    const auto X = LinkPoses(m, {kPi / 2, kPi / 2, 0.1, 0});
    EXPECT_LT((X[m.FindLink("l1")].translation() - Vec3(0, 0, 0.5)).norm(), kFkTol);
    EXPECT_LT((X[m.FindLink("l2")].translation() - Vec3(0, 0.3, 0.5)).norm(), kFkTol);
    EXPECT_LT((X[m.FindLink("l3")].translation() - Vec3(0, 0, 0.5)).norm(), kFkTol);
    EXPECT_LT((X[m.FindLink("tool")].translation() - Vec3(0, -0.05, 0.5)).norm(), kFkTol);
    EXPECT_LT((X[m.FindLink("tool")].linear().col(0) - Vec3(0, -1, 0)).norm(), kFkTol);
  }
  EXPECT_THROW(LinkPoses(m, {0, 0}), std::invalid_argument);
  EXPECT_THROW(LinkPoses(m, {std::nan(""), 0, 0, 0}), std::invalid_argument);
}

TEST(RobotModel, MimicChainResolvedAndAppliedInKinematics) {
  const RobotModel m = LoadRobotModel(UrdfDir() / "mimic.urdf");
  const int master = m.FindJoint("j_master"), slave = m.FindJoint("j_slave"), chain = m.FindJoint("j_chain");
  ASSERT_GE(master, 0);
  ASSERT_GE(slave, 0);
  ASSERT_GE(chain, 0);
  EXPECT_FALSE(m.joints[master].has_mimic);
  EXPECT_TRUE(m.joints[slave].has_mimic);
  EXPECT_EQ(m.joints[slave].mimic_joint, "j_master");
  EXPECT_EQ(m.joints[slave].mimic_master, master);
  EXPECT_DOUBLE_EQ(m.joints[slave].multiplier, -2);
  EXPECT_DOUBLE_EQ(m.joints[slave].offset, 0.1);
  // j_chain mimics j_slave: 0.5 (−2 q + 0.1) + 0.2 = −q + 0.25, resolved to the master.
  EXPECT_EQ(m.joints[chain].mimic_joint, "j_master");
  EXPECT_DOUBLE_EQ(m.joints[chain].multiplier, -1);
  EXPECT_DOUBLE_EQ(m.joints[chain].offset, 0.25);
  std::vector<double> q(m.joints.size(), 99.0);  // mimic entries are ignored
  q[static_cast<std::size_t>(master)] = 0.3;
  EXPECT_NEAR(EffectiveJointPosition(m, q, slave), -0.5, 1e-15);
  EXPECT_NEAR(EffectiveJointPosition(m, q, chain), -0.05, 1e-15);
  const auto X = LinkPoses(m, q);
  // finger_slave at (0, −.05, 0) turned by −0.5 about z; the pad is 0.1 − 0.05 m along its x.
  const Vec3 x_slave(std::cos(-0.5), std::sin(-0.5), 0);
  EXPECT_LT((X[m.FindLink("pad")].translation() - (Vec3(0, -0.05, 0) + 0.05 * x_slave)).norm(), kFkTol);
}

TEST(RobotModel, MeshPathsResolveRelativeAndPackage) {
  const RobotModel m = LoadRobotModel(UrdfDir() / "meshes.urdf");
  const RobotLink& base = m.links[0];
  ASSERT_EQ(base.collisions.size(), 1u);
  ASSERT_EQ(base.visuals.size(), 1u);
  EXPECT_EQ(base.collisions[0].kind, RobotGeometry::kMesh);
  EXPECT_TRUE(fs::equivalent(base.collisions[0].mesh_path, UrdfDir() / "meshes/cube.stl"));
  EXPECT_TRUE(fs::equivalent(base.visuals[0].mesh_path, UrdfDir() / "hapnav_test_pkg/meshes/cube.stl"));
  const RobotLink& arm = m.links[1];
  ASSERT_EQ(arm.collisions.size(), 1u);
  EXPECT_TRUE(arm.collisions[0].mesh_scale.isApprox(Vec3(2, 1, 0.5), 1e-15));
  EXPECT_TRUE(arm.collisions[0].X_LG.translation().isApprox(Vec3(0, 0, 0.02), 1e-15));
  // An explicit search-path entry takes precedence over the fallback beside the URDF.
  const RobotModel m2 = LoadRobotModel(UrdfDir() / "meshes.urdf", {UrdfDir()});
  EXPECT_TRUE(fs::equivalent(m2.links[0].visuals[0].mesh_path, UrdfDir() / "hapnav_test_pkg/meshes/cube.stl"));
}

TEST(RobotModel, ErrorsNameFileAndElement) {
  const std::string floating = LoadError(UrdfDir() / "bad_floating.urdf");
  EXPECT_NE(floating.find("bad_floating.urdf"), std::string::npos) << floating;
  EXPECT_NE(floating.find("joint 'free_flyer' of type floating is not supported"), std::string::npos) << floating;

  const std::string mesh = LoadError(UrdfDir() / "bad_missing_mesh.urdf");
  EXPECT_NE(mesh.find("bad_missing_mesh.urdf"), std::string::npos) << mesh;
  EXPECT_NE(mesh.find("link 'base'"), std::string::npos) << mesh;
  EXPECT_NE(mesh.find("does_not_exist.stl"), std::string::npos) << mesh;
  EXPECT_NE(mesh.find("tried"), std::string::npos) << mesh;

  const std::string xml = LoadError(UrdfDir() / "bad_malformed.urdf");
  EXPECT_NE(xml.find("bad_malformed.urdf"), std::string::npos) << xml;
  EXPECT_NE(xml.find("parse failed"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("(no message)"), std::string::npos) << xml;  // urdfdom's own reason is kept

  const std::string mimic = LoadError(UrdfDir() / "bad_mimic_unknown.urdf");
  EXPECT_NE(mimic.find("joint 'j_follower' <mimic>"), std::string::npos) << mimic;
  EXPECT_NE(mimic.find("j_nobody"), std::string::npos) << mimic;

  const std::string cycle = LoadError(UrdfDir() / "bad_mimic_cycle.urdf");
  EXPECT_NE(cycle.find("cycle"), std::string::npos) << cycle;

  const std::string missing = LoadError(UrdfDir() / "no_such_file.urdf");
  EXPECT_NE(missing.find("no_such_file.urdf"), std::string::npos) << missing;
  EXPECT_NE(missing.find("not found"), std::string::npos) << missing;
}

// A chain of 30 000 links (issue 13): a recursive walk of the link tree, or urdfdom releasing its
// links child by child, would take one stack frame per link and overflow a thread's 8 MiB.
TEST(RobotModel, DeepChainLoadsInOrderWithoutRecursion) {
  constexpr int kLinks = 30001;
  const fs::path file = fs::temp_directory_path() / ("hapnav_chain_" + std::to_string(::getpid()) + ".urdf");
  {
    std::ofstream out(file);
    out << "<robot name=\"chain\">\n";
    for (int i = 0; i < kLinks; ++i) {
      out << "<link name=\"l" << i << "\"><inertial><mass value=\"0.01\"/><inertia ixx=\"1e-6\" ixy=\"0\" "
          << "ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-6\"/></inertial></link>\n";
    }
    for (int i = 0; i + 1 < kLinks; ++i) {
      out << "<joint name=\"j" << i << "\" type=\"prismatic\"><parent link=\"l" << i << "\"/><child link=\"l" << i + 1
          << "\"/><origin xyz=\"0 0 0.001\"/><axis xyz=\"1 0 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
             "velocity=\"1\"/></joint>\n";
    }
    out << "</robot>\n";
  }
  const RobotModel m = LoadRobotModel(file);
  fs::remove(file);
  ASSERT_EQ(m.links.size(), static_cast<std::size_t>(kLinks));
  ASSERT_EQ(m.joints.size(), static_cast<std::size_t>(kLinks - 1));
  // Depth-first order down the chain: link k is l<k>, joint j links j to j + 1.
  EXPECT_EQ(m.links.back().name, "l" + std::to_string(kLinks - 1));
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    ASSERT_EQ(m.joints[j].parent_link, static_cast<int>(j));
    ASSERT_EQ(m.joints[j].child_link, static_cast<int>(j) + 1);
  }
  // Every joint 1 mm up z and slid 1 mm along x: the tip at (n, 0, n) mm, exact to the rounding of
  // 30 000 sums of 1e-3 (each ≤ ½ ulp of 30 m ≈ 1.8e-15 m, ≤ 5.3e-11 m in all; 1e-9 m is ample).
  const std::vector<Pose> X = LinkPoses(m, std::vector<double>(m.joints.size(), 1e-3));
  const double n = kLinks - 1;
  EXPECT_NEAR(X.back().translation().x(), n * 1e-3, 1e-9);
  EXPECT_NEAR(X.back().translation().z(), n * 1e-3, 1e-9);
}

// A two-link arm whose moving link has the diagonal inertia (a, b, c) kg·m² (principal moments).
fs::path WriteInertiaUrdf(const std::string& name, double a, double b, double c) {
  const fs::path path = fs::path(::testing::TempDir()) / (name + ".urdf");
  std::ofstream out(path);
  out.precision(17);
  out << "<robot name=\"" << name << "\"><link name=\"base\"/><link name=\"rod\"><inertial><mass value=\"1\"/>"
      << "<inertia ixx=\"" << a << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << b << "\" iyz=\"0\" izz=\"" << c
      << "\"/></inertial></link><joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"rod\"/>"
      << "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>\n";
  return path;
}

TEST(RobotModel, TriangleInequalityHoldsWithinTheRoundingTolerance) {
  // A rod: 0.5 + 0.5 = 1 exactly. No warning.
  EXPECT_TRUE(LoadRobotModel(WriteInertiaUrdf("exact", 0.5, 0.5, 1.0)).warnings.empty());
  // The stock-robot case: the two smaller moments fall short of the largest by 1e-5 of it
  // (rounding in the file): accepted, one warning naming the link and the shortfall.
  const RobotModel rounded = LoadRobotModel(WriteInertiaUrdf("rounded", 0.5, 0.5 - 1e-5, 1.0));
  ASSERT_EQ(rounded.warnings.size(), 1u);
  EXPECT_NE(rounded.warnings[0].find("link 'rod'"), std::string::npos) << rounded.warnings[0];
  EXPECT_NE(rounded.warnings[0].find("by 1e-05 of the largest"), std::string::npos) << rounded.warnings[0];
  // Both sides of the tolerance kInertiaTriangleTolerance = 1e-3 (a shortfall of 0.9e-3 and 1.1e-3
  // of d2: 1e-4 of d2 away from the edge, far above the eigen solver's 1e-16 rounding).
  EXPECT_EQ(LoadRobotModel(WriteInertiaUrdf("inside", 0.5, 0.5 - 0.9e-3, 1.0)).warnings.size(), 1u);
  const std::string beyond = LoadError(WriteInertiaUrdf("beyond", 0.5, 0.5 - 1.1e-3, 1.0));
  EXPECT_NE(beyond.find("link 'rod' <inertial>: principal moments 0.4989"), std::string::npos) << beyond;
  EXPECT_NE(beyond.find(" 0.5 1 kg·m² violate the triangle inequality"), std::string::npos) << beyond;
  EXPECT_NE(beyond.find("by 0.0011 of it (accepted up to 0.001"), std::string::npos) << beyond;
  // A 10 % miss: a wrong tensor.
  EXPECT_NE(LoadError(WriteInertiaUrdf("wrong", 0.45, 0.45, 1.0)).find("violate the triangle inequality"),
            std::string::npos);
}

// Visual materials: a robot-level material named by a visual, an inline colour, an explicit black,
// a texture alone (no colour), a colour outside [0, 1] and a NaN one (each warned, no colour), a
// name no material defines (warned), no material. The
// file's decimal digits go through urdfdom's float: 1e-7 relative covers the rounding.
TEST(RobotModel, VisualMaterialColoursAreReadAndOutOfRangeOnesWarned) {
  const fs::path path = fs::path(::testing::TempDir()) / "materials.urdf";
  const auto box = [](const std::string& material) {
    return "<visual><geometry><box size=\"0.01 0.01 0.01\"/></geometry>" + material + "</visual>";
  };
  std::ofstream(path) << "<robot name=\"materials\">"
                      << "<material name=\"orange\"><color rgba=\"1 0.423529 0.039216 1\"/></material>"
                      << "<link name=\"named\">" << box("<material name=\"orange\"/>") << "</link>"
                      << "<link name=\"inline\">"
                      << box("<material name=\"steel\"><color rgba=\"0.2 0.3 0.4 0.5\"/></material>") << "</link>"
                      << "<link name=\"black\">" << box("<material name=\"black\"><color rgba=\"0 0 0 1\"/></material>")
                      << "</link>"
                      << "<link name=\"textured\">"
                      << box("<material name=\"skin\"><texture filename=\"skin.png\"/></material>") << "</link>"
                      << "<link name=\"bright\">"
                      << box("<material name=\"bright\"><color rgba=\"1.5 0 0 1\"/></material>") << "</link>"
                      << "<link name=\"nan\">" << box("<material name=\"nan\"><color rgba=\"nan 0 0 1\"/></material>")
                      << "</link>"
                      << "<link name=\"undefined\">" << box("<material name=\"nowhere\"/>") << "</link>"
                      << "<link name=\"plain\">" << box("") << "</link>"
                      << "<joint name=\"j1\" type=\"fixed\"><parent link=\"named\"/><child link=\"inline\"/></joint>"
                      << "<joint name=\"j2\" type=\"fixed\"><parent link=\"named\"/><child link=\"black\"/></joint>"
                      << "<joint name=\"j3\" type=\"fixed\"><parent link=\"named\"/><child link=\"textured\"/></joint>"
                      << "<joint name=\"j4\" type=\"fixed\"><parent link=\"named\"/><child link=\"bright\"/></joint>"
                      << "<joint name=\"j5\" type=\"fixed\"><parent link=\"named\"/><child link=\"plain\"/></joint>"
                      << "<joint name=\"j6\" type=\"fixed\"><parent link=\"named\"/><child link=\"nan\"/></joint>"
                      << "<joint name=\"j7\" type=\"fixed\"><parent link=\"named\"/><child link=\"undefined\"/>"
                      << "</joint>"
                      << "</robot>\n";
  const RobotModel m = LoadRobotModel(path);
  const auto colour = [&](const std::string& link) {
    const RobotLink& l = m.links[static_cast<std::size_t>(m.FindLink(link))];
    EXPECT_EQ(l.visuals.size(), 1u) << link;
    return l.visuals.at(0).colour_rgb;
  };
  ASSERT_TRUE(colour("named").has_value());
  EXPECT_TRUE(colour("named")->isApprox(Vec3(1, 0.423529, 0.039216), 1e-7)) << colour("named")->transpose();
  ASSERT_TRUE(colour("inline").has_value());
  EXPECT_TRUE(colour("inline")->isApprox(Vec3(0.2, 0.3, 0.4), 1e-7)) << colour("inline")->transpose();
  ASSERT_TRUE(colour("black").has_value());
  EXPECT_EQ(*colour("black"), Vec3::Zero());
  EXPECT_FALSE(colour("textured").has_value());
  EXPECT_FALSE(colour("bright").has_value());
  EXPECT_FALSE(colour("plain").has_value());
  EXPECT_FALSE(colour("nan").has_value());
  EXPECT_FALSE(colour("undefined").has_value());
  // One warning for each of bright, nan and undefined, naming the link and the material.
  ASSERT_EQ(m.warnings.size(), 3u);
  for (const std::string name : {"bright", "nan", "undefined"}) {
    bool said = false;
    for (const std::string& w : m.warnings)
      said = said || w.find("link '" + name + "' <visual>: material") != std::string::npos;
    EXPECT_TRUE(said) << name;
  }
  for (const std::string& w : m.warnings) EXPECT_NE(w.find("drawn grey"), std::string::npos) << w;
}

TEST(RobotModel, RealKukaIiwaLoadsWithSevenRevoluteJointsAndMeshes) {
  const fs::path urdf = fs::path(HAPNAV_REAL_DATA_DIR) / "kuka_iiwa/model.urdf";
  if (!fs::exists(urdf)) GTEST_SKIP() << "real data absent: " << urdf << " (../shared/data/real not checked out)";
  const RobotModel m = LoadRobotModel(urdf);
  EXPECT_EQ(m.name, "lbr_iiwa");
  ASSERT_EQ(m.joints.size(), 7u);
  ASSERT_EQ(m.links.size(), 8u);
  EXPECT_EQ(m.links[0].name, "lbr_iiwa_link_0");
  for (std::size_t j = 0; j < 7; ++j) {
    const RobotJoint& joint = m.joints[j];
    EXPECT_EQ(joint.name, "lbr_iiwa_joint_" + std::to_string(j + 1));
    EXPECT_EQ(joint.type, RobotJoint::kRevolute);
    EXPECT_TRUE(joint.axis_J.isApprox(Vec3::UnitZ(), 1e-15));
    EXPECT_DOUBLE_EQ(joint.effort, 300);
    EXPECT_DOUBLE_EQ(joint.velocity, 10);
    EXPECT_LT(joint.lower, 0);
    EXPECT_DOUBLE_EQ(joint.upper, -joint.lower);
  }
  EXPECT_DOUBLE_EQ(m.joints[0].upper, 2.96705972839);  // as in the file
  EXPECT_DOUBLE_EQ(m.joints[6].upper, 3.05432619099);
  EXPECT_DOUBLE_EQ(m.links[1].mass, 4);
  for (const RobotLink& l : m.links) {
    ASSERT_EQ(l.collisions.size(), 1u) << l.name;
    ASSERT_EQ(l.visuals.size(), 1u) << l.name;
    EXPECT_TRUE(fs::is_regular_file(l.collisions[0].mesh_path)) << l.collisions[0].mesh_path;
    EXPECT_EQ(l.collisions[0].mesh_path.extension(), ".stl");
    EXPECT_EQ(l.visuals[0].mesh_path.extension(), ".obj");
  }
  // At q = 0 every joint origin stacks along z: 0.1575 + 0.2025 + 0.2045 + 0.2155 + 0.1845 +
  // 0.2155 + 0.081 = 1.261 m to link 7 (the file's origins; the rpy flips keep the chain on z).
  const auto X = LinkPoses(m, std::vector<double>(7, 0.0));
  EXPECT_LT((X[7].translation() - Vec3(0, 0, 1.261)).norm(), 1e-9);
}

}  // namespace
}  // namespace hapnav::sim
