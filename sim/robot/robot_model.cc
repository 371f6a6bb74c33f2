#include "sim/robot/robot_model.h"

#include <console_bridge/console.h>
#include <fmt/format.h>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

#include "sim/common/input_file.h"

namespace hapnav::sim {
namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Collects urdfdom's error messages (console_bridge is global: one parse at a time).
class ErrorCapture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::mutex& ParseMutex() {
  static std::mutex m;
  return m;
}

Pose ToPose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return X;
}

Vec3 ToVec3(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

struct Context {
  fs::path urdf;
  std::vector<fs::path> search_path;
  [[noreturn]] void Fail(const std::string& what) const { throw RobotModelError(urdf, what); }
};

// Resolves a URDF mesh filename; returns the candidates tried when nothing exists.
fs::path ResolveMesh(const Context& cx, const std::string& filename, const std::string& where) {
  const fs::path dir = cx.urdf.parent_path();
  std::vector<fs::path> tried;
  const std::string kPackage = "package://", kFile = "file://";
  if (filename.rfind(kPackage, 0) == 0) {
    const std::string rest = filename.substr(kPackage.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos || slash == 0) cx.Fail(fmt::format("{}: malformed URI '{}'", where, filename));
    const std::string package = rest.substr(0, slash), inner = rest.substr(slash + 1);
    for (const auto& entry : cx.search_path) tried.push_back(entry / package / inner);
    for (fs::path p = fs::absolute(dir); !p.empty(); p = p.parent_path()) {
      if (p.filename() == package) tried.push_back(p / inner);
      tried.push_back(p / package / inner);
      if (p == p.parent_path()) break;
    }
  } else if (filename.rfind(kFile, 0) == 0) {
    tried.push_back(fs::path(filename.substr(kFile.size())));
  } else {
    const fs::path p(filename);
    tried.push_back(p.is_absolute() ? p : dir / p);
  }
  for (const auto& p : tried) {
    const auto problem = InputFileProblem(p);
    if (!problem) return p.lexically_normal();
    // Something is there but cannot be read as a mesh (a directory, a FIFO, a link loop): say so.
    if (problem->rfind("no such file", 0) != 0)
      cx.Fail(fmt::format("{}: mesh '{}': {} {}", where, filename, p.string(), *problem));
  }
  std::string list;
  for (const auto& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  cx.Fail(fmt::format("{}: mesh '{}' not found (tried: {})", where, filename, list));
}

RobotGeometry ToGeometry(const Context& cx, const urdf::Geometry& g, const urdf::Pose& origin,
                         const std::string& where) {
  RobotGeometry out;
  out.X_LG = ToPose(origin);
  switch (g.type) {
    case urdf::Geometry::BOX:
      out.kind = RobotGeometry::kBox;
      out.size = ToVec3(static_cast<const urdf::Box&>(g).dim);
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      out.kind = RobotGeometry::kCylinder;
      out.size = Vec3(c.radius, c.length, 0);
      break;
    }
    case urdf::Geometry::SPHERE:
      out.kind = RobotGeometry::kSphere;
      out.size = Vec3(static_cast<const urdf::Sphere&>(g).radius, 0, 0);
      break;
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      out.kind = RobotGeometry::kMesh;
      out.mesh_scale = ToVec3(m.scale);
      out.mesh_path = ResolveMesh(cx, m.filename, where);
      break;
    }
  }
  if (!out.size.allFinite() || (out.size.array() < 0).any() || !out.mesh_scale.allFinite() ||
      (out.mesh_scale.array() <= 0).any())
    cx.Fail(fmt::format("{}: sizes must be finite and non-negative, scales positive", where));
  return out;
}

// Prints each warning once per process (a study loads its robot once per trial).
void PrintOnce(const std::vector<std::string>& warnings) {
  static std::mutex mutex;
  static std::set<std::string> printed;
  const std::lock_guard lock(mutex);
  for (const std::string& w : warnings) {
    if (printed.insert(w).second) std::cerr << "hapnav: warning: " << w << '\n';
  }
}

void ReadInertial(const Context& cx, const urdf::Link& l, bool is_root, RobotLink& out,
                  std::vector<std::string>& warnings) {
  if (!l.inertial) return;
  const auto& in = *l.inertial;
  const Pose X_LI = ToPose(in.origin);
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  out.mass = in.mass;
  out.com_L = X_LI.translation();
  out.inertia = X_LI.linear() * I * X_LI.linear().transpose();
  if (is_root) return;
  const std::string where = fmt::format("link '{}' <inertial>", l.name);
  if (!std::isfinite(in.mass) || in.mass < 0) cx.Fail(fmt::format("{}: mass {} is not finite and ≥ 0", where, in.mass));
  if (!I.allFinite()) cx.Fail(fmt::format("{}: inertia is not finite", where));
  if (in.mass == 0 && !I.isZero(0)) cx.Fail(fmt::format("{}: zero mass with non-zero inertia", where));
  const Vec3 d = Eigen::SelfAdjointEigenSolver<Mat3>(I).eigenvalues();  // ascending
  const double tol = 1e-9 * std::max(1e-300, d.cwiseAbs().sum());
  if (d(0) < -tol) cx.Fail(fmt::format("{}: inertia is not positive semi-definite (eigenvalue {})", where, d(0)));
  // Triangle inequality d0 + d1 ≥ d2 (ascending), within kInertiaTriangleTolerance · d2 for the
  // rounding of the file's digits; a shortfall beyond the eigen solver's 1e-9 is warned about.
  const double shortfall = d(2) - (d(0) + d(1));
  if (shortfall > kInertiaTriangleTolerance * d(2)) {
    cx.Fail(
        fmt::format("{}: principal moments {} {} {} kg·m² violate the triangle inequality: the two smaller "
                    "fall short of the largest by {:.3g} of it (accepted up to {:g}, rounding)",
                    where, d(0), d(1), d(2), shortfall / d(2), kInertiaTriangleTolerance));
  }
  if (shortfall > tol) {
    warnings.push_back(
        fmt::format("{}: {}: principal moments {} {} {} kg·m² miss the triangle inequality by {:.3g} "
                    "of the largest (accepted up to {:g}: rounding in the file)",
                    cx.urdf.string(), where, d(0), d(1), d(2), shortfall / d(2), kInertiaTriangleTolerance));
  }
}

// A visual's material colour, rgb. urdfdom drops a material whose <color> it cannot read (not four
// numbers in [0, 1]) or whose name no robot-level material defines, keeping only the name; it
// leaves a material without <color> at (0, 0, 0, 1): with a texture that is no colour, without one
// the file gave black (a material needs one or the other).
std::optional<Vec3> VisualColour(const Context& cx, const urdf::Visual& v, const std::string& where,
                                 std::vector<std::string>& warnings) {
  const urdf::Material* material = v.material.get();
  if (material == nullptr) {
    if (!v.material_name.empty()) {
      warnings.push_back(
          fmt::format("{}: {}: material '{}' is undefined or its <color> unreadable (rgba: four "
                      "numbers in [0, 1]): drawn grey",
                      cx.urdf.string(), where, v.material_name));
    }
    return std::nullopt;
  }
  const urdf::Color& c = material->color;
  if (!material->texture_filename.empty() && c.r == 0.0f && c.g == 0.0f && c.b == 0.0f && c.a == 1.0f)
    return std::nullopt;
  return Vec3(c.r, c.g, c.b);
}

RobotJoint ToJoint(const Context& cx, const urdf::Joint& j) {
  RobotJoint out;
  out.name = j.name;
  out.X_PJ = ToPose(j.parent_to_joint_origin_transform);
  const std::string where = fmt::format("joint '{}'", j.name);
  switch (j.type) {
    case urdf::Joint::FIXED:
      out.type = RobotJoint::kFixed;
      break;
    case urdf::Joint::REVOLUTE:
      out.type = RobotJoint::kRevolute;
      break;
    case urdf::Joint::CONTINUOUS:
      out.type = RobotJoint::kContinuous;
      break;
    case urdf::Joint::PRISMATIC:
      out.type = RobotJoint::kPrismatic;
      break;
    case urdf::Joint::FLOATING:
      cx.Fail(where + " of type floating is not supported");
    case urdf::Joint::PLANAR:
      cx.Fail(where + " of type planar is not supported");
    default:
      cx.Fail(where + " has an unknown type");
  }
  if (out.type == RobotJoint::kFixed) return out;
  const Vec3 axis = ToVec3(j.axis);
  if (!axis.allFinite() || axis.norm() < 1e-12) cx.Fail(where + ": <axis> is zero or not finite");
  out.axis_J = axis.normalized();
  out.velocity = out.effort = kInf;
  if (j.limits) {
    out.lower = j.limits->lower;
    out.upper = j.limits->upper;
    // urdfdom leaves velocity/effort 0 when absent; 0 is no limit a simulator can use.
    if (j.limits->velocity > 0) out.velocity = j.limits->velocity;
    if (j.limits->effort > 0) out.effort = j.limits->effort;
  }
  if (out.type == RobotJoint::kContinuous) {
    out.lower = -kInf;
    out.upper = kInf;
  } else if (!(out.lower <= out.upper)) {
    cx.Fail(fmt::format("{}: <limit> lower {} > upper {}", where, out.lower, out.upper));
  }
  if (j.mimic) {
    out.has_mimic = true;
    out.mimic_joint = j.mimic->joint_name;
    out.multiplier = j.mimic->multiplier;
    out.offset = j.mimic->offset;
    if (!std::isfinite(out.multiplier) || !std::isfinite(out.offset))
      cx.Fail(where + ": <mimic> multiplier and offset must be finite");
  }
  return out;
}

// Appends the links and joints of the tree under `root` in depth-first order, children in
// urdfdom's order, each joint just before its child link (so joints[j].child_link == j + 1).
// An explicit stack, not recursion: a URDF's chain may be as deep as its author likes.
void AddTree(const Context& cx, const urdf::Link& root, RobotModel& model) {
  std::vector<std::string>& warnings = model.warnings;
  struct Pending {
    const urdf::Link* link;
    const urdf::Joint* joint;  // the joint to it from its parent; null for the root
    int parent_link;
  };
  std::vector<Pending> stack{{&root, nullptr, -1}};
  while (!stack.empty()) {
    const Pending next = stack.back();
    stack.pop_back();
    const urdf::Link& l = *next.link;
    const int index = static_cast<int>(model.links.size());
    int parent_joint = -1;
    if (next.joint) {
      RobotJoint joint = ToJoint(cx, *next.joint);
      joint.parent_link = next.parent_link;
      joint.child_link = index;
      parent_joint = static_cast<int>(model.joints.size());
      model.joints.push_back(std::move(joint));
    }
    RobotLink& link = model.links.emplace_back();
    link.name = l.name;
    link.parent_joint = parent_joint;
    ReadInertial(cx, l, parent_joint < 0, link, warnings);
    for (const auto& c : l.collision_array)
      if (c && c->geometry)
        link.collisions.push_back(
            ToGeometry(cx, *c->geometry, c->origin, fmt::format("link '{}' <collision>", l.name)));
    for (const auto& v : l.visual_array) {
      if (!v || !v->geometry) continue;
      const std::string where = fmt::format("link '{}' <visual>", l.name);
      RobotGeometry& g = link.visuals.emplace_back(ToGeometry(cx, *v->geometry, v->origin, where));
      g.colour_rgb = VisualColour(cx, *v, where, warnings);
    }
    // Children pushed last-first, so that the first child's subtree comes next.
    for (auto j = l.child_joints.rbegin(); j != l.child_joints.rend(); ++j) {
      const urdf::Link* child = nullptr;
      for (const auto& c : l.child_links)
        if (c->name == (*j)->child_link_name) child = c.get();
      if (!child) cx.Fail(fmt::format("joint '{}': child link '{}' missing", (*j)->name, (*j)->child_link_name));
      stack.push_back({child, j->get(), index});
    }
  }
}

// Resolves mimic masters through chains; refuses unknown joints, cycles and non-movable joints.
void ResolveMimics(const Context& cx, RobotModel& model) {
  for (auto& j : model.joints) {
    if (!j.has_mimic) continue;
    const std::string where = fmt::format("joint '{}' <mimic>", j.name);
    if (j.type == RobotJoint::kFixed) cx.Fail(where + ": a fixed joint cannot mimic");
    double multiplier = j.multiplier, offset = j.offset;
    std::string master = j.mimic_joint;
    for (std::size_t hops = 0;; ++hops) {
      const int m = model.FindJoint(master);
      if (m < 0) cx.Fail(fmt::format("{}: unknown joint '{}'", where, master));
      const RobotJoint& mj = model.joints[m];
      if (mj.type == RobotJoint::kFixed) cx.Fail(fmt::format("{}: joint '{}' is fixed", where, master));
      if (hops > model.joints.size() || mj.name == j.name) cx.Fail(where + ": mimic chain forms a cycle");
      if (!mj.has_mimic) {
        j.mimic_master = m;
        break;
      }
      // q = a (b q_m + c) + d = (a b) q_m + (a c + d)
      offset += multiplier * mj.offset;
      multiplier *= mj.multiplier;
      master = mj.mimic_joint;
    }
    j.mimic_joint = master;
    j.multiplier = multiplier;
    j.offset = offset;
  }
}

}  // namespace

int RobotModel::FindLink(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int RobotModel::FindJoint(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

LoadedMesh LoadGeometryMesh(const RobotGeometry& g) {
  if (g.kind != RobotGeometry::kMesh)
    throw std::invalid_argument(fmt::format("LoadGeometryMesh: the geometry is not a mesh (kind {})", int(g.kind)));
  MeshLoadConfig options;
  options.scale = g.mesh_scale;
  return LoadMesh(g.mesh_path, options);
}

RobotModel LoadRobotModel(const fs::path& urdf, const std::vector<fs::path>& package_search_path) {
  const Context cx{urdf, package_search_path};
  if (const auto problem = InputFileProblem(urdf)) cx.Fail(*problem == "no such file" ? "file not found" : *problem);
  std::ifstream in(urdf, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) cx.Fail("cannot read file");

  urdf::ModelInterfaceSharedPtr parsed;
  ErrorCapture capture;
  {
    const std::lock_guard lock(ParseMutex());
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    try {
      parsed = urdf::parseURDF(text.str());
    } catch (const std::exception& e) {
      capture.messages += e.what();
    }
    console_bridge::useOutputHandler(previous);
  }
  if (!parsed)
    cx.Fail(fmt::format("URDF parse failed: {}", capture.messages.empty() ? "(no message)" : capture.messages));
  if (!parsed->getRoot()) cx.Fail("no root link");

  // urdfdom's links own their children (shared_ptr): releasing a long chain would recurse down
  // it, one destructor per link. The model's map owns every link too, so cut the child lists
  // first, whatever happens below.
  struct CutTree {
    urdf::ModelInterface& m;
    ~CutTree() {
      for (auto& [name, link] : m.links_) {
        if (link) link->child_links.clear();
      }
    }
  } cut{*parsed};
  RobotModel model;
  model.name = parsed->getName();
  AddTree(cx, *parsed->getRoot(), model);
  ResolveMimics(cx, model);
  PrintOnce(model.warnings);
  return model;
}

double EffectiveJointPosition(const RobotModel& model, const std::vector<double>& q, int j) {
  const RobotJoint& joint = model.joints[static_cast<std::size_t>(j)];
  if (joint.type == RobotJoint::kFixed) return 0;
  const int source = joint.has_mimic ? joint.mimic_master : j;
  const double value = q[static_cast<std::size_t>(source)];
  if (!std::isfinite(value))
    throw std::invalid_argument(fmt::format("LinkPoses: q[{}] (joint '{}') is not finite", source,
                                            model.joints[static_cast<std::size_t>(source)].name));
  return joint.has_mimic ? joint.multiplier * value + joint.offset : value;
}

std::vector<Pose> LinkPoses(const RobotModel& model, const std::vector<double>& q) {
  std::vector<Pose> X_WL;
  LinkPoses(model, q, &X_WL);
  return X_WL;
}

void LinkPoses(const RobotModel& model, const std::vector<double>& q, std::vector<Pose>* X_WL_out) {
  if (q.size() != model.joints.size())
    throw std::invalid_argument(fmt::format("LinkPoses: q has {} entries, model '{}' has {} joints", q.size(),
                                            model.name, model.joints.size()));
  std::vector<Pose>& X_WL = *X_WL_out;
  X_WL.resize(model.links.size());
  X_WL[0] = Pose::Identity();  // the root; every other link is written below (depth-first order)
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const RobotJoint& joint = model.joints[j];
    const double qj = EffectiveJointPosition(model, q, static_cast<int>(j));
    Pose X_JC = Pose::Identity();
    if (joint.type == RobotJoint::kPrismatic)
      X_JC.translation() = qj * joint.axis_J;
    else if (joint.type != RobotJoint::kFixed)
      X_JC.linear() = Eigen::AngleAxisd(qj, joint.axis_J).toRotationMatrix();
    X_WL[static_cast<std::size_t>(joint.child_link)] =
        X_WL[static_cast<std::size_t>(joint.parent_link)] * joint.X_PJ * X_JC;
  }
}

}  // namespace hapnav::sim
