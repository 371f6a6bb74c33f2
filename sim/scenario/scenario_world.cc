#include "sim/scenario/scenario_world.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "haptics/surface_extraction.h"
#include "haptics/voxel_distance_field.h"
#include "sim/common/parallel_builds.h"
#include "sim/common/setup_progress.h"
#include "sim/robot/inverse_kinematics.h"
#include "sim/robot/joint_gains.h"
#include "sim/scenario/arm_reach.h"
#include "sim/scenario/scenario_files.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

// The contact monitor's fields of volume objects need φ only near the surface and inside: 4
// voxels of padding (a volume object's field lies on the volume's lattice whatever the padding).
constexpr double kContactFieldPaddingM = 1e-3;

// The untouchable fields' padding: the largest aura + margin that reads them, and a margin.
double UntouchablePadding(const Scenario& s) { return MeshFieldPadding(s); }

// Signed distance to a closed mesh, voxelised at voxel_m. The mesh and the voxel size are the
// user's (its scale, `voxel`, the padding from the aura): a refusal is a ConfigError at `at`.
std::shared_ptr<const haptics::VoxelDistanceField> MeshField(const haptics::TriangleMesh& mesh, double voxel_m,
                                                             const haptics::VoxelFieldConfig& fo,
                                                             const InputPlace& at) {
  try {
    return std::make_shared<haptics::VoxelDistanceField>(
        haptics::VoxelDistanceField::FromClosedMesh(mesh, voxel_m, fo));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(at, std::string(e.what()) +
                              " (is `scale` the file's unit in metres? a larger `voxel` gives "
                              "fewer samples)");
  }
}

Pose ToolPoseAt(const ScenarioWorld& w, const std::vector<double>& q) {
  const SlaveWorldConfig& c = w.slave->config();
  return c.X_WB * LinkPoses(w.model, q)[static_cast<std::size_t>(w.tool_link)] * c.X_LT;
}

void AddColliders(const Scenario& s, ScenarioWorld& w,
                  std::map<std::string, std::pair<const haptics::TriangleMesh*, double>>& mesh_of_label) {
  const ScenarioAnatomy& anatomy = w.assets->anatomy;
  const int mesh_count = static_cast<int>(s.meshes.size());
  const int threads = SetupBuildThreads();
  // The untouchable field's padding: a mesh's voxel lattice depends on the padding, and the
  // contact monitor must read the same voxels as the untouchable field (docs/force-models.md).
  haptics::VoxelFieldConfig contact;
  contact.padding_m = UntouchablePadding(s);
  if (mesh_count > 0) {
    ReportSetupStep("meshes: " + std::to_string(mesh_count) + " distance fields on " + std::to_string(threads) +
                    (threads == 1 ? " thread" : " threads"));
  }
  std::vector<std::shared_ptr<const haptics::VoxelDistanceField>> fields =
      BuildInParallel<std::shared_ptr<const haptics::VoxelDistanceField>>(
          mesh_count,
          [&](int i) {
            const AnatomyMeshSpec& m = s.meshes[static_cast<std::size_t>(i)];
            ReportSetupStep("mesh " + m.label + ": voxelising at " + fmt::format("{:g}", m.voxel_m * 1e3) +
                                " mm and its distance field",
                            i + 1, mesh_count);
            return MeshField(anatomy.meshes[static_cast<std::size_t>(i)].mesh, m.voxel_m, contact, m.voxel_at);
          },
          threads);
  for (std::size_t i = 0; i < s.meshes.size(); ++i) {
    const AnatomyMeshSpec& m = s.meshes[i];
    const haptics::TriangleMesh& mesh = anatomy.meshes[i].mesh;
    w.slave->AddTissue(m.label, mesh, std::move(fields[i]));
    w.collider_labels.push_back(m.label);
    mesh_of_label.emplace(m.label, std::make_pair(&mesh, m.voxel_m));
  }
  if (!anatomy.volume) return;
  w.volume = &*anatomy.volume;
  w.objects = &anatomy.objects;
  if (!s.meshes.empty()) return;
  // Each object's surface and contact field, built on the machine's cores (sim/common/parallel_builds.h).
  struct Collider {
    haptics::TriangleMesh surface;
    std::shared_ptr<haptics::VoxelDistanceField> field;
  };
  const std::vector<haptics::VolumeObject>& objects = w.objects->objects;
  const int count = static_cast<int>(objects.size());
  ReportSetupStep("volume objects: " + std::to_string(count) + " surfaces and distance fields on " +
                  std::to_string(threads) + (threads == 1 ? " thread" : " threads"));
  std::vector<Collider> colliders = BuildInParallel<Collider>(
      count,
      [&](int i) {
        const int id = objects[static_cast<std::size_t>(i)].id;
        ReportSetupStep(
            "volume object " + anatomy.object_names[static_cast<std::size_t>(id - 1)] + ": surface and distance field",
            i + 1, count);
        haptics::VoxelFieldConfig contact;
        contact.padding_m = kContactFieldPaddingM;
        return Collider{haptics::ExtractObjectSurface(w.volume->volume, *w.objects, id),
                        std::make_shared<haptics::VoxelDistanceField>(
                            haptics::VoxelDistanceField::FromObject(w.volume->volume, *w.objects, id, contact))};
      },
      threads);
  for (int i = 0; i < count; ++i) {
    const int id = objects[static_cast<std::size_t>(i)].id;
    Collider& c = colliders[static_cast<std::size_t>(i)];
    w.slave->AddTissue(anatomy.object_names[static_cast<std::size_t>(id - 1)], c.surface, std::move(c.field));
    w.collider_labels.push_back(anatomy.object_labels[static_cast<std::size_t>(id - 1)]);
  }
}

haptics::VoxelFieldConfig UntouchableFieldOptions(const Scenario& s) {
  haptics::VoxelFieldConfig options;
  options.padding_m = UntouchablePadding(s);
  options.smoothing_passes = s.field_smoothing_passes;
  return options;
}

// Adds `inner` to the world's untouchable field as a moving object named `label`, marked or not.
int AddField(ScenarioWorld& w, const std::string& label, std::shared_ptr<const haptics::VoxelDistanceField> inner,
             bool mark) {
  const double finest = inner->spacing().minCoeff();
  w.finest_field_spacing_m = w.fields.empty() ? finest : std::min(w.finest_field_spacing_m, finest);
  auto moving = std::make_shared<haptics::MovingField>(std::move(inner));
  const int index = w.field.AddObject(moving, label);
  if (mark) w.field.Mark(index);
  w.fields.emplace_back(label, moving);
  return index;
}

std::shared_ptr<haptics::VoxelDistanceField> BuildObjectField(const Scenario& s, const ScenarioWorld& w, int id) {
  return std::make_shared<haptics::VoxelDistanceField>(
      haptics::VoxelDistanceField::FromObject(w.volume->volume, *w.objects, id, UntouchableFieldOptions(s)));
}

// `labels`: untouchable.labels as the files name them (CheckScenarioNames).
void AddUntouchable(const Scenario& s, ScenarioWorld& w, const std::vector<std::string>& labels,
                    const std::map<std::string, std::pair<const haptics::TriangleMesh*, double>>& mesh_of_label) {
  const haptics::VoxelFieldConfig field_options = UntouchableFieldOptions(s);
  std::map<int, int>& field_of_object = w.field_of_object;
  auto add_field = [&](const std::string& label, std::shared_ptr<const haptics::VoxelDistanceField> inner, bool mark) {
    return AddField(w, label, std::move(inner), mark);
  };
  auto build_object_field = [&](int id) { return BuildObjectField(s, w, id); };
  // The volume objects the labels and ids mark, in the order they are added.
  auto objects_of_label = [&](const std::string& label) {
    std::vector<int> ids;
    const haptics::LabelInfo* info = w.volume ? w.volume->labels.FindByName(label) : nullptr;
    if (!info) return ids;
    for (const haptics::VolumeObject& o : w.objects->objects) {
      if (o.label == info->id) ids.push_back(o.id);
    }
    return ids;
  };
  std::vector<std::vector<int>> label_objects;  // per label, once
  for (const std::string& label : labels) label_objects.push_back(objects_of_label(label));
  std::vector<int> marked_ids;
  for (const std::vector<int>& ids : label_objects) marked_ids.insert(marked_ids.end(), ids.begin(), ids.end());
  for (const int id : s.untouchable.objects) marked_ids.push_back(id);  // ids checked by CheckScenarioNames
  // Each once, in the scenario's order (the order the progress line shows them in).
  std::vector<int> first_seen;
  for (const int id : marked_ids) {
    if (std::find(first_seen.begin(), first_seen.end(), id) == first_seen.end()) first_seen.push_back(id);
  }
  marked_ids = std::move(first_seen);
  // Their fields, built on the machine's cores (sim/common/parallel_builds.h).
  const int threads = SetupBuildThreads();
  if (!marked_ids.empty()) {
    ReportSetupStep("untouchable fields of " + std::to_string(marked_ids.size()) + " volume objects on " +
                    std::to_string(threads) + (threads == 1 ? " thread" : " threads"));
  }
  const int marked_count = static_cast<int>(marked_ids.size());
  std::vector<std::shared_ptr<haptics::VoxelDistanceField>> built =
      BuildInParallel<std::shared_ptr<haptics::VoxelDistanceField>>(
          marked_count,
          [&](int i) {
            const int id = marked_ids[static_cast<std::size_t>(i)];
            ReportSetupStep("untouchable field of " + w.assets->anatomy.object_names[static_cast<std::size_t>(id - 1)],
                            i + 1, marked_count);
            return build_object_field(id);
          },
          threads);
  std::map<int, std::shared_ptr<haptics::VoxelDistanceField>> prebuilt;
  for (std::size_t i = 0; i < marked_ids.size(); ++i) prebuilt.emplace(marked_ids[i], std::move(built[i]));
  auto add_object = [&](int id, bool mark) {
    const auto known = field_of_object.find(id);
    if (known != field_of_object.end()) return known->second;
    const auto ready = prebuilt.find(id);
    const int index = add_field(w.assets->anatomy.object_labels[static_cast<std::size_t>(id - 1)],
                                ready != prebuilt.end() ? ready->second : build_object_field(id), mark);
    field_of_object.emplace(id, index);
    return index;
  };
  // The labels that name meshes, not volume objects: their fields, also built on the cores.
  std::vector<std::size_t> mesh_labels;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!label_objects[i].empty()) continue;
    if (mesh_of_label.find(labels[i]) == mesh_of_label.end()) {
      // Unreachable after CheckScenarioNames (a volume label counts only when it marks an object).
      throw std::logic_error("AddUntouchable: label '" + labels[i] + "' passed CheckScenarioNames but marks nothing");
    }
    mesh_labels.push_back(i);
  }
  const int mesh_count = static_cast<int>(mesh_labels.size());
  std::vector<std::shared_ptr<const haptics::VoxelDistanceField>> mesh_fields =
      BuildInParallel<std::shared_ptr<const haptics::VoxelDistanceField>>(
          mesh_count,
          [&](int k) {
            const std::size_t i = mesh_labels[static_cast<std::size_t>(k)];
            ReportSetupStep("untouchable field of " + labels[i], k + 1, mesh_count);
            const InputPlace at = i < s.untouchable.label_at.size() ? s.untouchable.label_at[i]
                                                                    : InputPlace{s.file, 0, 0, "untouchable.labels"};
            const auto& [mesh, voxel_m] = mesh_of_label.at(labels[i]);
            return MeshField(*mesh, voxel_m, field_options, at);
          },
          threads);
  for (std::size_t i = 0, k = 0; i < labels.size(); ++i) {
    for (const int id : label_objects[i]) add_object(id, true);
    if (label_objects[i].empty()) add_field(labels[i], std::move(mesh_fields[k++]), true);
  }
  for (const int id : s.untouchable.objects) add_object(id, true);
  // Clicks: the camera's view at time 0 and a field (unmarked) for each clicked object; the
  // callback is called only here.
  w.clicks = MakeScenarioClicks(s, w.assets->anatomy, w.field, [&](int id) { return add_object(id, false); });
}

}  // namespace

int AddObjectField(const Scenario& scenario, ScenarioWorld& world, int object_id) {
  const auto known = world.field_of_object.find(object_id);
  if (known != world.field_of_object.end()) return known->second;
  if (!world.objects || object_id < 1 || object_id > static_cast<int>(world.objects->objects.size())) {
    throw std::invalid_argument(fmt::format("AddObjectField: {}: no volume object {} (the volume has {})",
                                            scenario.file.string(), object_id,
                                            world.objects ? world.objects->objects.size() : 0));
  }
  const int index = AddField(world, world.assets->anatomy.object_labels[static_cast<std::size_t>(object_id - 1)],
                             BuildObjectField(scenario, world, object_id), false);
  world.field_of_object.emplace(object_id, index);
  return index;
}

haptics::HapticsConfig ModelConfig(const Scenario& scenario, const ScenarioWorld& world) {
  haptics::HapticsConfig config = scenario.haptics;
  if (scenario.pointshell_spacing_m > 0.0) {
    config.pointshell_spacing_m = scenario.pointshell_spacing_m;  // checked against the cap when read
  } else {
    // The fields' spacing, but never finer than the shell's point cap allows on this tool (a mesh
    // voxelised at a few µm would otherwise ask for millions of points).
    const double finest_allowed =
        std::sqrt(haptics::AuraProfile(scenario.tool, 0.0).area() / haptics::kMaxPointShellPoints) * (1.0 + 1e-9);
    config.pointshell_spacing_m = std::max(world.finest_field_spacing_m, finest_allowed);
  }
  return config;
}

Vec3 ScenarioWorld::PulseOffset(double t_s) const {
  if (motion.kind != TissueMotionKind::kPulsation) return Vec3::Zero();
  return motion.amplitude_m * std::sin(2.0 * std::numbers::pi * motion.frequency_hz * t_s) *
         motion.direction.normalized();
}

void ScenarioWorld::PlaceTissue(double t_s) {
  if (motion.kind != TissueMotionKind::kPulsation) return;
  auto moves = [&](const std::string& label) {
    return std::find(motion.labels.begin(), motion.labels.end(), label) != motion.labels.end();
  };
  Pose X_WO = Pose::Identity();
  X_WO.translation() = PulseOffset(t_s);
  for (int id = 0; id < slave->tissue_count(); ++id) {
    if (moves(collider_labels[static_cast<std::size_t>(id)])) slave->SetTissuePose(id, X_WO);
  }
  for (auto& [label, f] : fields) {
    if (moves(label)) f->set_X_WO(X_WO);
  }
}

bool ScenarioWorld::IsUntouchableCollider(int id) const {
  const std::string& label = collider_labels.at(static_cast<std::size_t>(id));
  return std::any_of(fields.begin(), fields.end(), [&](const auto& f) { return f.first == label; });
}

std::unique_ptr<ScenarioWorld> BuildScenarioWorld(const Scenario& s) {
  return BuildScenarioWorld(s, std::make_shared<const ScenarioAssets>(LoadScenarioAssets(s)));
}

std::unique_ptr<ScenarioWorld> BuildScenarioWorld(const Scenario& s, std::shared_ptr<const ScenarioAssets> assets) {
  auto w = std::make_unique<ScenarioWorld>();
  w->assets = std::move(assets);
  w->model = w->assets->robot;  // LoadScenarioRobot refused an unknown tool link and massless moving links
  w->tool_link = w->model.FindLink(s.robot.tool_link);
  SlaveWorldConfig wc;
  wc.X_WB = s.robot.X_WB;
  wc.tool_link = s.robot.tool_link;
  wc.X_LT = s.robot.X_LT;
  wc.tool = s.tool;
  w->layout = haptics::MakeLayout(s.haptics.tool, s.haptics.layout);
  for (const haptics::Satellite& sat : w->layout.points) w->reach_m = std::max(w->reach_m, sat.p_T.norm());
  try {
    w->slave = std::make_unique<SlaveWorld>(w->model, wc, w->layout);
  } catch (const MeshLoadError& e) {  // a link's collision mesh (CheckRobotMeshes says the same)
    throw ConfigError(s.robot.urdf_at, e.what());
  }
  w->motion = s.tissue_motion;
  std::map<std::string, std::pair<const haptics::TriangleMesh*, double>> mesh_of_label;  // label → mesh, voxel
  AddColliders(s, *w, mesh_of_label);
  // The scenario's label names matched to the files' (sim/common/name_match.h), used from here on.
  const ScenarioNames names = CheckScenarioNames(s, w->assets->anatomy.LabelNames(s),
                                                 w->objects ? static_cast<int>(w->objects->objects.size()) : 0);
  w->motion.labels = names.motion_labels;
  AddUntouchable(s, *w, names.untouchable_labels, mesh_of_label);
  return w;
}

Pose ToolTargetPose(const Vec3& p_W, const Vec3& z_W, const Vec3& x_hint_W) {
  const Vec3 z = z_W.normalized();
  Vec3 x = x_hint_W - x_hint_W.dot(z) * z;
  if (x.norm() < 1e-9) {
    x = Vec3::UnitX() - z.x() * z;
    if (x.norm() < 1e-9) x = Vec3::UnitY() - z.y() * z;
  }
  x.normalize();
  Pose X = Pose::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = p_W;
  return X;
}

ArmTracker::ArmTracker(ScenarioWorld& world, const Vec3& first_tip_W, const Vec3& tool_axis_W, const InputPlace& at,
                       const char* axis_key)
    : world_(world), ik_(world.model, world.tool_link, world.slave->config().X_LT, world.slave->config().X_WB) {
  const SlaveWorldConfig& c = world.slave->config();
  const ArmGeometry geometry{&world.model, world.tool_link, c.X_LT, c.X_WB};
  ReachResult first = ReachTarget(geometry, first_tip_W, tool_axis_W, nullptr, axis_key);
  if (!first.reached) throw ConfigError(at, UnreachableReason("first", first_tip_W, tool_axis_W, first));
  const IkResult& best = first.ik;
  q_ik_ = best.q;
  X_solution_ = ToolPoseAt(world, q_ik_);
  solution_.q.reserve(q_ik_.size());
  q_cmd_.resize(q_ik_.size());
  world.slave->robot().SetJointPositions(q_ik_);
  world.PlaceTissue(0.0);
  world.slave->Refresh();
  CriticallyDampedGains(world.model, q_ik_, kControlOmega, &kp_, &kd_);
}

double ArmTracker::Track(const Vec3& p_W, const Vec3& z_W) {
  const IkResult& ik = ik_.Solve(ToolTargetPose(p_W, z_W, X_solution_.linear().col(0)), q_ik_, IkConfig{}, &solution_);
  for (std::size_t j = 0; j < q_cmd_.size(); ++j) {
    const double qdot = (ik.q[j] - q_ik_[j]) / SlaveWorld::kStepS;
    q_cmd_[j] = ik.q[j] + (kp_[j] > 0 ? kd_[j] / kp_[j] * qdot : 0.0);
  }
  q_ik_ = ik.q;
  X_solution_ = ik.X_WT;
  world_.slave->robot().SetJointTargets(q_cmd_, kp_, kd_);
  return ik.position_error_m;
}

double StepSlaveTick(ScenarioWorld& w, ArmTracker& arm, long tick, const Vec3& target_W, const Vec3& axis_W) {
  if (w.clicks) w.clicks->ApplyAtTick(tick);
  const double ik_error_m = arm.Track(target_W, axis_W);
  w.PlaceTissue(static_cast<double>(tick) * SlaveWorld::kStepS);
  w.slave->Step();
  return ik_error_m;
}

}  // namespace hapnav::sim
