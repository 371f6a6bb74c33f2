#include "sim/scenario/scenario_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "haptics/connected_objects.h"
#include "sim/common/setup_progress.h"
#include "sim/scenario/arm_reach.h"
#include "sim/scenario/scenario_files.h"
#include "sim/scenario/scenario_runner.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;
using Bounds = ScenarioReport::Bounds;

// At most `max` names, then "… and N more" (the JSON report lists them all).
std::string NameList(const std::vector<std::string>& names, std::size_t max = 40) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > max) out += fmt::format(" … and {} more", names.size() - max);
  return out;
}

std::string MmText(const Vec3& p_mm) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p_mm.x(), p_mm.y(), p_mm.z()); }
std::string BoundsText(const Bounds& b) { return MmText(b.lo_mm) + " .. " + MmText(b.hi_mm) + " mm"; }

// World bounds (mm) of the voxel cubes of the index box lo..hi (inclusive) of `volume`.
Bounds IndexBoxBounds(const haptics::LabelVolume& volume, const haptics::Index3& lo, const haptics::Index3& hi) {
  Bounds b{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 ijk;
    for (int a = 0; a < 3; ++a) ijk[a] = ((corner >> a) & 1) ? hi[a] + 0.5 : lo[a] - 0.5;
    const Vec3 p_mm = volume.IndexToWorld(ijk) * 1e3;
    b.lo_mm = b.lo_mm.cwiseMin(p_mm);
    b.hi_mm = b.hi_mm.cwiseMax(p_mm);
  }
  return b;
}

const char* JointType(RobotJoint::Type t) {
  switch (t) {
    case RobotJoint::kRevolute:
      return "revolute";
    case RobotJoint::kContinuous:
      return "continuous";
    case RobotJoint::kPrismatic:
      return "prismatic";
    case RobotJoint::kFixed:
      return "fixed";
  }
  return "fixed";
}

void ReportRobot(const Scenario& s, const RobotModel& robot, ScenarioReport& report) {
  ScenarioReport::Robot& r = report.robot;
  r.name = robot.name;
  r.urdf = s.robot.urdf.string();
  r.tool_link = s.robot.tool_link;
  r.warnings = robot.warnings;
  for (const RobotLink& l : robot.links) r.links.push_back(l.name);
  r.home_q.assign(robot.joints.size(), 0.0);
  std::vector<std::string> independent, mimics;
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const RobotJoint& joint = robot.joints[j];
    if (joint.type == RobotJoint::kFixed) continue;
    r.home_q[j] = std::clamp(0.0, joint.lower, joint.upper);
    ScenarioReport::Joint out{joint.name,      JointType(joint.type), joint.lower,      joint.upper,
                              joint.has_mimic, joint.mimic_joint,     joint.multiplier, joint.offset};
    if (joint.has_mimic) {
      ++r.mimic_dof;
      mimics.push_back(
          fmt::format("{} = {:g}·{} + {:g}", joint.name, joint.multiplier, joint.mimic_joint, joint.offset));
    } else {
      ++r.independent_dof;
      independent.push_back(joint.name);
    }
    r.joints.push_back(std::move(out));
  }
  const int tool = robot.FindLink(s.robot.tool_link);  // checked by LoadScenarioRobot
  r.X_WT_home = s.robot.X_WB * LinkPoses(robot, r.home_q)[static_cast<std::size_t>(tool)] * s.robot.X_LT;

  report.lines.push_back(fmt::format("robot {}: {} links, {} joints, tool link {}", robot.name, robot.links.size(),
                                     robot.joints.size(), s.robot.tool_link));
  report.lines.push_back(fmt::format("robot degrees of freedom: {} independent ({}), {} mimic{}{}", r.independent_dof,
                                     NameList(independent), r.mimic_dof, mimics.empty() ? "" : " ", NameList(mimics)));
  report.lines.push_back("robot links: " + NameList(r.links));
  const Vec3 tip_mm = r.X_WT_home.translation() * 1e3;
  const Vec3 axis = r.X_WT_home.linear().col(2);
  report.lines.push_back(
      fmt::format("tool home (movable joints at 0 within their limits): tip at {} mm, tool axis z "
                  "({:.6g}, {:.6g}, {:.6g}) in the world",
                  MmText(tip_mm), axis.x(), axis.y(), axis.z()));
}

void ReportVolume(const Scenario& s, const LoadedVolume& v, const haptics::ObjectMap& objects, ScenarioReport& report) {
  ScenarioReport::Volume& out = report.volume;
  const haptics::LabelVolume& volume = v.volume;
  out.present = true;
  out.file = s.volume.file.string();
  out.format = v.format;
  out.pixel_type = v.pixel_type;
  out.dims = volume.dims();
  out.spacing_mm = volume.spacing() * 1e3;
  out.layers = v.layer_count();
  out.object_count = static_cast<int>(objects.objects.size());
  out.bounds_W = IndexBoxBounds(volume, haptics::Index3::Zero(), volume.dims() - haptics::Index3::Ones());
  std::map<haptics::Label, ScenarioReport::Label> by_id;
  std::map<haptics::Label, std::pair<haptics::Index3, haptics::Index3>> index_box;
  for (const haptics::VolumeObject& o : objects.objects) {
    ScenarioReport::Label& l = by_id[o.label];
    auto [box, fresh] = index_box.try_emplace(o.label, o.min_index, o.max_index);
    if (!fresh) {
      box->second.first = box->second.first.cwiseMin(o.min_index);
      box->second.second = box->second.second.cwiseMax(o.max_index);
    }
    l.id = o.label;
    l.layer = o.layer;
    l.voxels += o.voxel_count;
    ++l.objects;
  }
  for (auto& [id, l] : by_id) {
    const haptics::LabelInfo* info = v.labels.Find(id);
    l.name = info ? info->name : fmt::format("label_{}", id);
    l.bounds_W = IndexBoxBounds(volume, index_box[id].first, index_box[id].second);
    out.labels.push_back(l);
  }
  report.lines.push_back(fmt::format("volume {}: {}×{}×{} voxels, {} labels named, {} objects",
                                     s.volume.file.filename().string(), out.dims.x(), out.dims.y(), out.dims.z(),
                                     v.labels.entries().size(), out.object_count));
  report.lines.push_back(fmt::format("volume spacing {:.6g} × {:.6g} × {:.6g} mm, {} layer{}, world bounds {}",
                                     out.spacing_mm.x(), out.spacing_mm.y(), out.spacing_mm.z(), out.layers,
                                     out.layers == 1 ? "" : "s", BoundsText(out.bounds_W)));
  for (const ScenarioReport::Label& l : out.labels) {
    report.lines.push_back(fmt::format("  label {} '{}'{}: {} voxel{}, {} object{}, world bounds {}", l.id, l.name,
                                       out.layers > 1 ? fmt::format(" (layer {})", l.layer) : "", l.voxels,
                                       l.voxels == 1 ? "" : "s", l.objects, l.objects == 1 ? "" : "s",
                                       BoundsText(l.bounds_W)));
  }
}

// The first waypoint must be reached (as `run` places it: sim/scenario/scenario_world.h ArmTracker);
// a later one the arm cannot reach is a warning (`run` would not follow it).
void CheckWaypointsReached(const Scenario& s, const RobotModel& robot, ScenarioReport* report) {
  const TrajectorySpec& t = s.trajectory;
  if (t.points_W.empty()) return;
  const ArmGeometry arm{&robot, robot.FindLink(s.robot.tool_link), s.robot.X_LT, s.robot.X_WB};
  auto place = [&](std::size_t i) { return i < t.point_at.size() ? t.point_at[i] : t.at; };
  ReachResult previous = ReachTarget(arm, t.points_W.front(), t.tool_axis_W);
  if (!previous.reached) {
    throw ConfigError(place(0), UnreachableReason("first", t.points_W.front(), t.tool_axis_W, previous));
  }
  std::size_t reached = 1;
  for (std::size_t i = 1; i < t.points_W.size(); ++i) {
    ReachResult r = ReachTarget(arm, t.points_W[i], t.tool_axis_W, &previous.ik.q);
    if (!r.reached) {
      report->warnings.push_back("warning: " + place(i).ToString() + ": " +
                                 UnreachableReason("later", t.points_W[i], t.tool_axis_W, r) +
                                 " (run would not follow the trajectory there)");
      continue;
    }
    ++reached;
    previous = std::move(r);
  }
  report->lines.push_back(
      fmt::format("trajectory: {} of {} waypoints within the arm's reach, tool along [{:.4g}, {:.4g}, "
                  "{:.4g}]",
                  reached, t.points_W.size(), t.tool_axis_W.x(), t.tool_axis_W.y(), t.tool_axis_W.z()));
}

}  // namespace

ScenarioReport CheckScenario(const Scenario& s) {
  ScenarioReport report;
  const ScenarioAssets assets = LoadScenarioAssets(s);  // the files as run loads them
  const RobotModel& robot = assets.robot;
  ReportRobot(s, robot, report);

  const ScenarioAnatomy& anatomy = assets.anatomy;
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const AnatomyMeshSpec& m = s.meshes[i];
    const LoadedMesh& mesh = anatomy.meshes[i];
    const haptics::Box3 box = haptics::MeshBounds(mesh.mesh);
    const ScenarioReport::Mesh& out = report.meshes.emplace_back(ScenarioReport::Mesh{
        m.label, m.file.string(), mesh.mesh.triangles.size(), m.voxel_m * 1e3, Bounds{box.lo * 1e3, box.hi * 1e3}});
    report.lines.push_back(fmt::format("mesh {} ({}): {} triangles, field voxel {} mm, world bounds {}", m.label,
                                       m.file.filename().string(), out.triangles, out.voxel_mm,
                                       BoundsText(out.bounds_W)));
  }

  const std::vector<std::string> labels = anatomy.LabelNames(s);
  const int object_count = anatomy.volume ? static_cast<int>(anatomy.objects.objects.size()) : 0;
  if (anatomy.volume) ReportVolume(s, *anatomy.volume, anatomy.objects, report);

  // As the files name them: a name matched ignoring case is reported as it is (sim/common/name_match.h).
  report.untouchable_labels = CheckScenarioNames(s, labels, object_count).untouchable_labels;
  report.untouchable_objects = s.untouchable.objects;
  report.clicks = s.untouchable.clicks.size();
  // No per-tick table to check: `run` and `compare` stream theirs to disk (sim/scenario/scenario_runner.h).
  report.lines.push_back(fmt::format("untouchable: {} labels, {} objects, {} clicks", s.untouchable.labels.size(),
                                     s.untouchable.objects.size(), s.untouchable.clicks.size()));
  CheckWaypointsReached(s, robot, &report);
  report.cameras = s.cameras;
  for (const CameraSpec& c : s.cameras) {
    const perception::CameraIntrinsics& k = c.camera.intrinsics;
    report.lines.push_back(fmt::format("camera {}: {}x{} px, fx {} fy {} px, near {} m, far {} m", c.name, k.width,
                                       k.height, k.fx, k.fy, c.camera.near_m, c.camera.far_m));
  }
  return report;
}

}  // namespace hapnav::sim
