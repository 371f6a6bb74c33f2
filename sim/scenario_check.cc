#include "sim/scenario_check.h"

#include <fmt/format.h>

#include <set>

#include "haptics/connected_objects.h"
#include "sim/label_table_file.h"
#include "sim/mesh_loader.h"
#include "sim/robot_model.h"
#include "sim/volume_loader.h"

namespace hapnav::sim {
namespace {

[[noreturn]] void Bad(const Scenario& s, const std::string& key, const std::string& reason) {
  throw ConfigError(s.file.string() + ": " + key + ": " + reason);
}

}  // namespace

ScenarioReport CheckScenario(const Scenario& s) {
  ScenarioReport report;
  try {
    const RobotModel robot = LoadRobotModel(s.robot.urdf, s.robot.package_path);
    if (robot.FindLink(s.robot.tool_link) < 0) {
      Bad(s, "world.robot.tool_link", "the robot has no link '" + s.robot.tool_link + "'");
    }
    report.lines.push_back(fmt::format("robot {}: {} links, {} joints, tool link {}", robot.name, robot.links.size(),
                                       robot.joints.size(), s.robot.tool_link));
  } catch (const RobotModelError& e) {
    Bad(s, "world.robot.urdf", e.what());
  }

  std::set<std::string> known_labels;
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const AnatomyMeshSpec& m = s.meshes[i];
    try {
      MeshLoadOptions options;
      options.scale = haptics::Vec3::Constant(m.scale);
      const LoadedMesh mesh = LoadMesh(m.file, options);
      if (!mesh.topology.watertight()) {
        Bad(s, fmt::format("world.anatomy.meshes[{}].file", i),
            fmt::format("{}: the mesh is not closed ({} boundary, {} non-manifold, {} misoriented edges); tissue "
                        "needs a watertight surface to tell inside from outside",
                        m.file.string(), mesh.topology.boundary_edges, mesh.topology.nonmanifold_edges,
                        mesh.topology.misoriented_edges));
      }
      report.lines.push_back(fmt::format("mesh {} ({}): {} triangles, field voxel {} mm", m.label,
                                         m.file.filename().string(), mesh.mesh.triangles.size(), m.voxel_m * 1e3));
    } catch (const MeshLoadError& e) {
      Bad(s, fmt::format("world.anatomy.meshes[{}].file", i), e.what());
    }
    known_labels.insert(m.label);
  }

  int object_count = 0;
  if (!s.volume.file.empty()) {
    try {
      LoadedVolume v = LoadLabelVolume(s.volume.file);
      if (!s.volume.label_table.empty()) v.labels = ReadLabelTable(s.volume.label_table);
      for (const haptics::LabelInfo& l : v.labels.entries()) known_labels.insert(l.name);
      object_count = static_cast<int>(haptics::FindObjects(v.volume).objects.size());
      report.lines.push_back(fmt::format("volume {}: {}×{}×{} voxels, {} labels named, {} objects",
                                         s.volume.file.filename().string(), v.volume.dims().x(), v.volume.dims().y(),
                                         v.volume.dims().z(), v.labels.entries().size(), object_count));
    } catch (const VolumeLoadError& e) {
      Bad(s, "world.anatomy.volume.file", e.what());
    }
  }

  for (const std::string& name : s.untouchable.labels) {
    if (!known_labels.count(name)) Bad(s, "untouchable.labels", "no anatomy mesh or volume label is named '" + name + "'");
  }
  for (int id : s.untouchable.objects) {
    if (id < 1 || id > object_count) {
      Bad(s, "untouchable.objects", fmt::format("object {} does not exist (the volume has {})", id, object_count));
    }
  }
  for (const std::string& name : s.tissue_motion.labels) {
    if (!known_labels.count(name)) Bad(s, "world.tissue_motion.labels", "no tissue is named '" + name + "'");
  }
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
