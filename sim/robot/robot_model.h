#pragma once
// A plain, engine-free description of a robot loaded from URDF (through urdfdom), and its forward
// kinematics. SI units (m, kg, rad); frames as in docs/design.md §3: X_PJ is the pose of frame J in P.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptics/geometry_types.h"
#include "sim/common/input_error.h"
#include "sim/io/mesh_loader.h"

namespace hapnav::sim {

using haptics::Mat3;
using haptics::Pose;
using haptics::Vec3;

/// A URDF that cannot be used: what() is "LoadRobotModel: FILE: element: reason" (link, joint,
/// mesh; bad input: exit status 2).
class RobotModelError : public InputError {
 public:
  RobotModelError(const std::filesystem::path& urdf, const std::string& reason)
      : InputError(InputPlace{urdf, 0, 0, ""}, reason, "LoadRobotModel") {}
};

/// One <collision> or <visual> geometry of a link.
struct RobotGeometry {
  enum Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = kBox;
  /// kBox: full extents (x, y, z); kCylinder: (radius, length, 0), axis along the geometry's z;
  /// kSphere: (radius, 0, 0); kMesh: unused (zero). Metres.
  Vec3 size = Vec3::Zero();
  std::filesystem::path mesh_path;  ///< kMesh: resolved, existing file (absolute or as found)
  Vec3 mesh_scale = Vec3::Ones();   ///< kMesh: per-axis scale from <mesh scale>
  Pose X_LG = Pose::Identity();     ///< the geometry's <origin> in the link frame L
  /// A <visual>'s <material> colour (rgb of its <color rgba>, each in [0, 1] as urdfdom requires;
  /// alpha is not kept), inline or the robot-level material it names; empty without one (no
  /// material, a texture only, or a material urdfdom could not read or find, which
  /// RobotModel::warnings reports). Drawing only.
  std::optional<Vec3> colour_rgb;
};

struct RobotLink {
  std::string name;
  double mass = 0;            ///< kg
  Vec3 com_L = Vec3::Zero();  ///< centre of mass in the link frame, m
  /// Inertia about the centre of mass, expressed in the link frame (the URDF tensor rotated by the
  /// <inertial><origin rpy>), kg·m².
  Mat3 inertia = Mat3::Zero();
  std::vector<RobotGeometry> collisions, visuals;
  int parent_joint = -1;  ///< index into RobotModel::joints; −1 for the root
};

struct RobotJoint {
  enum Type { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;
  Type type = kFixed;
  int parent_link = -1, child_link = -1;  ///< indices into RobotModel::links
  /// Joint frame J in the parent link frame at q = 0. The child link frame coincides with J
  /// displaced by the joint motion (URDF convention).
  Pose X_PJ = Pose::Identity();
  Vec3 axis_J = Vec3::UnitX();  ///< unit axis in J (rotation or translation); unused for kFixed
  /// Limits: position (rad or m), velocity (rad/s or m/s), effort (N·m or N). Continuous joints
  /// have lower = −inf, upper = +inf; velocity/effort are +inf when the URDF gives no <limit>.
  /// Fixed joints have all four zero.
  double lower = 0, upper = 0, velocity = 0, effort = 0;
  /// Mimic: q = multiplier · q[mimic_joint] + offset. Chains (a mimic of a mimic) are resolved on
  /// load, so mimic_joint / mimic_master always name a joint that is not itself a mimic.
  bool has_mimic = false;
  std::string mimic_joint;
  int mimic_master = -1;  ///< index of mimic_joint in RobotModel::joints, −1 without mimic
  double multiplier = 1, offset = 0;
};

/// Links and joints in depth-first order from the root (children in urdfdom's order, i.e. by
/// joint name): links[0] is the root and joints[j].child_link == j + 1, so a parent always comes
/// before its children.
struct RobotModel {
  std::string name;
  std::vector<RobotLink> links;
  std::vector<RobotJoint> joints;
  int root_link = 0;
  /// What the loader accepted but the user should know, one line each without "warning: "
  /// (a link whose moments miss the triangle inequality within kInertiaTriangleTolerance).
  std::vector<std::string> warnings;
  int FindLink(const std::string& link_name) const;    ///< −1 if absent
  int FindJoint(const std::string& joint_name) const;  ///< −1 if absent
};

/// How far, relative to the largest principal moment d2, the two smaller may fall short of it
/// (d0 + d1 ≥ d2 − tol · d2). URDF files print inertias to a few significant digits: rounding each
/// of d0, d1, d2 to 4 digits moves it by up to 5e-4 of itself, so for a rod or a plate (d0 + d1
/// = d2 exactly) the sum can miss by up to 5e-4 · (d0 + d1 + d2) = 1e-3 · d2. A body that really
/// broke the inequality by that much would be 0.1 % "thinner than possible": harmless to the
/// dynamics. A 10 % miss is a wrong tensor, not rounding.
inline constexpr double kInertiaTriangleTolerance = 1e-3;

/// Loads `urdf`. Mesh filenames resolve as: relative → against the URDF's folder; absolute or
/// `file://` → as given; `package://NAME/rest` → `<entry>/NAME/rest` for the first entry of
/// `package_search_path` holding a folder NAME, then the URDF's folder and each of its parents
/// (a folder NAME inside them, or the folder itself when it is named NAME).
/// Checks (throws RobotModelError naming the file and the element): the URDF and every mesh it
/// names are regular files (sim/common/input_file.h), the URDF parses
/// (urdfdom's message is included); joints are fixed, revolute, continuous or prismatic (floating
/// and planar are refused); movable joints have a non-zero axis and lower ≤ upper; every mesh
/// exists; non-root links have finite mass ≥ 0, zero inertia when the mass is zero, and a
/// symmetric positive semi-definite inertia satisfying the triangle inequality within
/// kInertiaTriangleTolerance of the largest principal moment (a link within it but beyond the
/// eigen solver's 1e-9 is accepted with a warning in RobotModel::warnings, printed once per
/// process on stderr as "hapnav: warning: …"; beyond it the message names the link and its three
/// moments; the root's inertial is not checked: a fixed base's inertia never enters, and arms such as the KUKA iiwa
/// file give the base zero mass); a mimic names an existing movable joint and mimic chains have
/// no cycle; a mimic joint is movable. The link tree is walked with an explicit stack: any depth
/// loads (tests/sim/robot/robot_model_test.cc loads a 30 000-link chain).
RobotModel LoadRobotModel(const std::filesystem::path& urdf,
                          const std::vector<std::filesystem::path>& package_search_path = {});

/// The triangles of a kMesh geometry in its frame G, metres: `g.mesh_path` through sim::LoadMesh
/// with `g.mesh_scale` (URDF's <mesh scale>) as MeshLoadConfig::scale and nothing else. URDF
/// meshes are in metres, so the scale is the file's unit: a file in millimetres needs
/// scale="0.001 0.001 0.001". The one reading of a URDF mesh: BulletRobot hulls these vertices,
/// the scenario check loads the collision meshes through it and the live 3D view draws these
/// triangles. Throws MeshLoadError naming the file when it cannot be read (sim/io/mesh_loader.h),
/// std::invalid_argument when `g` is not a kMesh.
LoadedMesh LoadGeometryMesh(const RobotGeometry& g);

/// Forward kinematics: X_WL for every link (indexed like model.links), the root at identity.
/// `q` has one entry per joint (model.joints order): rad for revolute/continuous, m for
/// prismatic. Entries of fixed joints and of mimic joints are ignored (a mimic joint takes
/// multiplier · q[master] + offset). Limits are not enforced. Throws std::invalid_argument when
/// q.size() != model.joints.size() or an entry used is not finite.
std::vector<Pose> LinkPoses(const RobotModel& model, const std::vector<double>& q);
/// LinkPoses into `X_WL` (resized to model.links.size(); no allocation once it has that
/// capacity), for per-tick callers. Same results, bit for bit, and the same throws.
void LinkPoses(const RobotModel& model, const std::vector<double>& q, std::vector<Pose>* X_WL);

/// The joint displacement of joint `j` for the configuration q (mimic rule applied, 0 for fixed).
double EffectiveJointPosition(const RobotModel& model, const std::vector<double>& q, int j);

}  // namespace hapnav::sim
