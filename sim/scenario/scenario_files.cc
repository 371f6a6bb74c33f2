#include "sim/scenario/scenario_files.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "haptics/voxel_distance_field.h"
#include "haptics/voxelize.h"
#include "sim/common/memory_budget.h"
#include "sim/common/name_hint.h"
#include "sim/common/name_match.h"
#include "sim/common/setup_progress.h"
#include "sim/io/label_table_file.h"

namespace hapnav::sim {

RobotModel LoadScenarioRobot(const Scenario& s) {
  RobotModel robot;
  try {
    robot = LoadRobotModel(s.robot.urdf, s.robot.package_path);
  } catch (const InputError& e) {
    throw ConfigError(s.robot.urdf_at, e.what());
  }
  if (robot.FindLink(s.robot.tool_link) < 0) {
    std::vector<std::string> names;
    for (const RobotLink& l : robot.links) names.push_back(l.name);
    throw ConfigError(s.robot.tool_link_at,
                      "the robot has no link '" + s.robot.tool_link + "'" + NameHint(s.robot.tool_link, names));
  }
  for (const RobotJoint& joint : robot.joints) {
    const RobotLink& child = robot.links[static_cast<std::size_t>(joint.child_link)];
    if (joint.type != RobotJoint::kFixed && !(child.mass > 0.0)) {
      throw ConfigError(s.robot.urdf_at,
                        fmt::format("{}: link '{}' (moved by joint '{}') has mass {}: the physics engine cannot "
                                    "move a massless link; give it an <inertial> with a mass > 0",
                                    s.robot.urdf.string(), child.name, joint.name, child.mass));
    }
  }
  return robot;
}

void CheckRobotMeshes(const Scenario& s, const RobotModel& robot) {
  for (const RobotLink& link : robot.links) {
    for (const RobotGeometry& g : link.collisions) {
      if (g.kind != RobotGeometry::kMesh) continue;
      try {
        LoadGeometryMesh(g);
      } catch (const InputError& e) {
        throw ConfigError(s.robot.urdf_at, fmt::format("link '{}' <collision>: {}", link.name, e.what()));
      }
    }
  }
}

LoadedMesh LoadScenarioMesh(const Scenario& s, std::size_t i) {
  const AnatomyMeshSpec& m = s.meshes.at(i);
  MeshLoadConfig options;
  options.scale = haptics::Vec3::Constant(m.scale);
  LoadedMesh mesh = [&] {
    try {
      return LoadMesh(m.file, options);
    } catch (const InputError& e) {
      throw ConfigError(m.file_at, e.what());
    }
  }();
  if (!mesh.topology.watertight()) {
    throw ConfigError(m.file_at, fmt::format("{}: the mesh is not closed ({} boundary, {} non-manifold, {} "
                                             "misoriented edges); tissue needs a watertight surface to tell "
                                             "inside from outside",
                                             m.file.string(), mesh.topology.boundary_edges,
                                             mesh.topology.nonmanifold_edges, mesh.topology.misoriented_edges));
  }
  return mesh;
}

double MeshFieldPadding(const Scenario& s) {
  constexpr double kFieldExtraPaddingM = 1e-3;
  return s.haptics.layout.aura_m + s.haptics.margin_m + kFieldExtraPaddingM;
}

void CheckMeshFieldSize(const Scenario& s, std::size_t i, const haptics::TriangleMesh& mesh) {
  const AnatomyMeshSpec& m = s.meshes.at(i);
  if (mesh.triangles.empty()) return;  // refused by the field itself, with its reason
  const haptics::Box3 bounds = haptics::MeshBounds(mesh);
  const haptics::Vec3 n = haptics::VoxelizeLatticeDims(bounds, m.voxel_m, MeshFieldPadding(s));
  const double voxels = n.x() * n.y() * n.z();
  const haptics::Vec3 extent = bounds.hi - bounds.lo;
  // What the user can change: the unit (scale) or the voxel size.
  const std::string why = fmt::format(
      "the mesh spans {:.4g} x {:.4g} x {:.4g} m at `scale: {:g}`; {}a coarser `voxel` (now {:g} m) gives fewer voxels",
      extent.x(), extent.y(), extent.z(), m.scale,
      extent.maxCoeff() > 1.0 ? "anatomy spans less than a metre: is `scale` the file's unit in metres (`scale: "
                                "0.001` for a file in millimetres)? Else "
                              : "",
      m.voxel_m);
  const std::string lattice = fmt::format(
      "the distance field of mesh '{}' ({}) would be {:.0f} x {:.0f} x {:.0f} = "
      "{:.0f} voxels",
      m.label, m.file.filename().string(), n.x(), n.y(), n.z(), voxels);
  if (!(voxels <= haptics::kMaxVoxelizeVoxels)) {
    throw ConfigError(m.voxel_at, lattice + ", more than 512^3 = 134217728: " + why);
  }
  // An untouchable mesh gets two fields of this lattice (contact monitor and untouchable field),
  // built one after the other: the peak is one build while the other is held (16 bytes a voxel).
  const double bytes =
      voxels * static_cast<double>(haptics::VoxelDistanceField::kBytesPerSample) + MeshFieldBytes(voxels);
  const std::string field =
      fmt::format("the distance fields of mesh '{}' ({}), {:.0f} x {:.0f} x {:.0f} = {:.0f} voxels,", m.label,
                  m.file.filename().string(), n.x(), n.y(), n.z(), voxels);
  if (const auto over = OverMemoryBudget(bytes, field)) throw ConfigError(m.voxel_at, *over + ": " + why);
}

LoadedVolume LoadScenarioVolume(const Scenario& s) {
  if (s.volume.file.empty()) throw std::invalid_argument("LoadScenarioVolume: " + s.file.string() + " has no volume");
  LoadedVolume v = [&] {
    try {
      return LoadLabelVolume(s.volume.file);
    } catch (const InputError& e) {
      throw ConfigError(s.volume.file_at, e.what());
    }
  }();
  if (!s.volume.label_table.empty()) {
    try {
      v.labels = ReadLabelTable(s.volume.label_table);
    } catch (const InputError& e) {
      throw ConfigError(s.volume.label_table_at, e.what());
    }
  }
  try {
    CheckLabelMap(v, s.volume.file);
  } catch (const InputError& e) {
    throw ConfigError(s.volume.file_at, e.what());
  }
  v.volume.set_X_WV(s.volume.X_WV);
  return v;
}

namespace {

// The mesh labels, then the names of `labels` that mark one of `objects` (both null: none).
std::vector<std::string> LabelNames(const Scenario& s, const haptics::LabelTable* labels,
                                    const haptics::ObjectMap* objects) {
  std::vector<std::string> names;
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  for (const AnatomyMeshSpec& m : s.meshes) add(m.label);
  if (labels && objects) {
    for (const haptics::LabelInfo& l : labels->entries()) {
      const bool marks = std::any_of(objects->objects.begin(), objects->objects.end(),
                                     [&](const haptics::VolumeObject& o) { return o.label == l.id; });
      if (marks) add(l.name);
    }
  }
  return names;
}

}  // namespace

std::vector<std::string> ScenarioLabelNames(const Scenario& s, const haptics::LabelTable& labels,
                                            const haptics::ObjectMap& objects) {
  return LabelNames(s, &labels, &objects);
}

std::vector<std::string> ScenarioLabelNames(const Scenario& s, const LoadedVolume* volume,
                                            const haptics::ObjectMap* objects) {
  return LabelNames(s, volume ? &volume->labels : nullptr, objects);
}

ScenarioNames CheckScenarioNames(const Scenario& s, const std::vector<std::string>& labels, int object_count) {
  ScenarioNames out;
  // Each name by the rule of sim/common/name_match.h; `what` says what was sought in the refusal.
  auto resolve = [&](const std::string& name, const InputPlace& at, const std::string& what) {
    const NameMatch m = MatchName(name, labels);
    if (m.matched()) return labels[m.index];
    if (m.kind == NameMatch::Kind::kAmbiguous) throw ConfigError(at, AmbiguousNameMessage(name, labels, m));
    throw ConfigError(at, what + " '" + name + "'" + NameHint(name, labels));
  };
  const UntouchableSpec& u = s.untouchable;
  for (std::size_t i = 0; i < u.labels.size(); ++i) {
    const InputPlace at = i < u.label_at.size() ? u.label_at[i] : InputPlace{s.file, 0, 0, "untouchable.labels"};
    out.untouchable_labels.push_back(resolve(u.labels[i], at, "no anatomy mesh or volume label is named"));
  }
  for (int id : u.objects) {
    if (id < 1 || id > object_count) {
      throw ConfigError(u.objects_at, fmt::format("object {} does not exist (the volume has {})", id, object_count));
    }
  }
  const TissueMotionSpec& motion = s.tissue_motion;
  for (std::size_t i = 0; i < motion.labels.size(); ++i) {
    const InputPlace at =
        i < motion.label_at.size() ? motion.label_at[i] : InputPlace{s.file, 0, 0, "world.tissue_motion.labels"};
    out.motion_labels.push_back(resolve(motion.labels[i], at, "no tissue is named"));
  }
  return out;
}

std::vector<std::string> ScenarioAnatomy::LabelNames(const Scenario& scenario) const {
  return ScenarioLabelNames(scenario, volume_or_null(), volume ? &objects : nullptr);
}

ScenarioAnatomy LoadScenarioAnatomy(const Scenario& s) {
  ScenarioAnatomy a;
  const int mesh_count = static_cast<int>(s.meshes.size());
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    ReportSetupStep("mesh " + s.meshes[i].label + ": loading", static_cast<int>(i) + 1, mesh_count);
    a.meshes.push_back(LoadScenarioMesh(s, i));
    CheckMeshFieldSize(s, i, a.meshes.back().mesh);  // before a voxel of its field is laid out
  }
  if (s.volume.file.empty()) return a;
  ReportSetupStep("volume " + s.volume.file.filename().string() + ": loading");
  a.volume = LoadScenarioVolume(s);
  ReportSetupStep("volume " + s.volume.file.filename().string() + ": finding its objects");
  a.objects = haptics::FindObjects(a.volume->volume, a.volume->upper_layers);
  std::map<haptics::Label, int> per_label;
  for (const haptics::VolumeObject& o : a.objects.objects) ++per_label[o.label];
  for (const haptics::VolumeObject& o : a.objects.objects) {
    const haptics::LabelInfo* info = a.volume->labels.Find(o.label);
    const std::string label = info ? info->name : fmt::format("label_{}", o.label);
    a.object_labels.push_back(label);
    a.object_names.push_back(per_label[o.label] > 1 ? fmt::format("{}#{}", label, o.id) : label);
  }
  return a;
}

ScenarioAssets LoadScenarioAssets(const Scenario& s) {
  ScenarioAssets assets;
  ReportSetupStep("robot " + s.robot.urdf.filename().string() + ": loading with its meshes");
  assets.robot = LoadScenarioRobot(s);
  CheckRobotMeshes(s, assets.robot);
  assets.anatomy = LoadScenarioAnatomy(s);
  return assets;
}

}  // namespace hapnav::sim
