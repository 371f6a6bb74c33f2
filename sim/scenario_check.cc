#include "sim/scenario_check.h"

#include <fmt/format.h>

#include <string>
#include <vector>

#include "haptics/connected_objects.h"
#include "sim/arm_reach.h"
#include "sim/scenario_files.h"

namespace hapnav::sim {
namespace {

// The first waypoint must be reached (as `run` places it: sim/scenario_world.h ArmTracker);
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
  report->lines.push_back(fmt::format("trajectory: {} of {} waypoints within the arm's reach, tool along [{:.4g}, {:.4g}, "
                                      "{:.4g}]",
                                      reached, t.points_W.size(), t.tool_axis_W.x(), t.tool_axis_W.y(),
                                      t.tool_axis_W.z()));
}

}  // namespace

ScenarioReport CheckScenario(const Scenario& s) {
  ScenarioReport report;
  const RobotModel robot = LoadScenarioRobot(s);
  CheckRobotMeshes(s, robot);
  report.lines.push_back(fmt::format("robot {}: {} links, {} joints, tool link {}", robot.name, robot.links.size(),
                                     robot.joints.size(), s.robot.tool_link));

  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const AnatomyMeshSpec& m = s.meshes[i];
    const LoadedMesh mesh = LoadScenarioMesh(s, i);
    report.lines.push_back(fmt::format("mesh {} ({}): {} triangles, field voxel {} mm", m.label,
                                       m.file.filename().string(), mesh.mesh.triangles.size(), m.voxel_m * 1e3));
  }

  int object_count = 0;
  std::vector<std::string> labels = ScenarioLabelNames(s, nullptr, nullptr);
  if (!s.volume.file.empty()) {
    const LoadedVolume v = LoadScenarioVolume(s);
    const haptics::ObjectMap objects = haptics::FindObjects(v.volume);
    labels = ScenarioLabelNames(s, &v, &objects);
    object_count = static_cast<int>(objects.objects.size());
    report.lines.push_back(fmt::format("volume {}: {}×{}×{} voxels, {} labels named, {} objects",
                                       s.volume.file.filename().string(), v.volume.dims().x(), v.volume.dims().y(),
                                       v.volume.dims().z(), v.labels.entries().size(), object_count));
  }

  CheckScenarioNames(s, labels, object_count);
  report.lines.push_back(fmt::format("untouchable: {} labels, {} objects, {} clicks", s.untouchable.labels.size(),
                                     s.untouchable.objects.size(), s.untouchable.clicks.size()));
  CheckWaypointsReached(s, robot, &report);
  for (const CameraSpec& c : s.cameras) {
    const perception::CameraIntrinsics& k = c.camera.intrinsics;
    report.lines.push_back(fmt::format("camera {}: {}x{} px, fx {} fy {} px, near {} m, far {} m", c.name, k.width,
                                       k.height, k.fx, k.fy, c.camera.near_m, c.camera.far_m));
  }
  return report;
}

}  // namespace hapnav::sim
