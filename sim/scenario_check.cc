#include "sim/scenario_check.h"

#include <fmt/format.h>

#include <string>
#include <vector>

#include "haptics/connected_objects.h"
#include "sim/scenario_files.h"
#include "sim/scenario_runner.h"
#include "sim/setup_progress.h"

namespace hapnav::sim {
ScenarioReport CheckScenario(const Scenario& s) {
  ScenarioReport report;
  ReportSetupStep("robot " + s.robot.urdf.filename().string() + ": loading with its meshes");
  const RobotModel robot = LoadScenarioRobot(s);
  CheckRobotMeshes(s, robot);
  report.lines.push_back(fmt::format("robot {}: {} links, {} joints, tool link {}", robot.name, robot.links.size(),
                                     robot.joints.size(), s.robot.tool_link));

  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const AnatomyMeshSpec& m = s.meshes[i];
    ReportSetupStep("mesh " + m.label + ": loading", static_cast<int>(i) + 1, static_cast<int>(s.meshes.size()));
    const LoadedMesh mesh = LoadScenarioMesh(s, i);
    CheckMeshFieldSize(s, i, mesh.mesh);  // as the run does before it builds the field
    report.lines.push_back(fmt::format("mesh {} ({}): {} triangles, field voxel {} mm", m.label,
                                       m.file.filename().string(), mesh.mesh.triangles.size(), m.voxel_m * 1e3));
  }

  int object_count = 0;
  std::vector<std::string> labels = ScenarioLabelNames(s, nullptr, nullptr);
  if (!s.volume.file.empty()) {
    ReportSetupStep("volume " + s.volume.file.filename().string() + ": loading");
    const LoadedVolume v = LoadScenarioVolume(s);
    ReportSetupStep("volume " + s.volume.file.filename().string() + ": finding its objects");
    const haptics::ObjectMap objects = haptics::FindObjects(v.volume);
    labels = ScenarioLabelNames(s, &v, &objects);
    object_count = static_cast<int>(objects.objects.size());
    report.lines.push_back(fmt::format("volume {}: {}×{}×{} voxels, {} labels named, {} objects",
                                       s.volume.file.filename().string(), v.volume.dims().x(), v.volume.dims().y(),
                                       v.volume.dims().z(), v.labels.entries().size(), object_count));
  }

  CheckScenarioNames(s, labels, object_count);
  // The run's colliders: one per mesh, or without meshes one per object of the volume.
  CheckRunTableMemory(s, static_cast<int>(robot.joints.size()),
                      s.meshes.empty() ? object_count : static_cast<int>(s.meshes.size()));
  report.lines.push_back(fmt::format("untouchable: {} labels, {} objects, {} clicks", s.untouchable.labels.size(),
                                     s.untouchable.objects.size(), s.untouchable.clicks.size()));
  for (const CameraSpec& c : s.cameras) {
    const perception::CameraIntrinsics& k = c.camera.intrinsics;
    report.lines.push_back(fmt::format("camera {}: {}x{} px, fx {} fy {} px, near {} m, far {} m", c.name, k.width,
                                       k.height, k.fx, k.fy, c.camera.near_m, c.camera.far_m));
  }
  return report;
}

}  // namespace hapnav::sim
