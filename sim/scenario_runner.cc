#include "sim/scenario_runner.h"

#include "sim/joint_gains.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "haptics/connected_objects.h"
#include "haptics/moving_field.h"
#include "haptics/surface_extraction.h"
#include "haptics/untouchable_field.h"
#include "haptics/voxel_distance_field.h"
#include "haptics/tool_surface_distance.h"
#include "sim/inverse_kinematics.h"
#include "sim/label_table_file.h"
#include "sim/mesh_loader.h"
#include "sim/robot_model.h"
#include "sim/scenario_clicks.h"
#include "sim/volume_loader.h"

namespace hapnav::sim {
namespace {

using haptics::ForceModelKind;

constexpr double kHoldAfterEndS = 0.1;  // run on after the trajectory ends (duration 0)
constexpr double kFieldExtraPaddingM = 1e-3;
// The contact monitor's fields need φ only near the surface and inside: 4 voxels of padding.
constexpr double kContactFieldPaddingM = 1e-3;
constexpr int kInitialIkIterations = 500;
// Home postures tried in turn for the first target: every movable joint at c × its upper limit.
constexpr double kHomeFractions[] = {0.0, 0.2, 0.4, 0.6, 0.8};

std::string Where(const Scenario& s, const char* key) { return fmt::format("RunScenario: {}: {}", s.file.string(), key); }


// Target pose: z along the tool axis, x = x_hint projected onto the plane ⟂ z (any ⟂ direction
// when x_hint is parallel to z).
Pose TargetPose(const Vec3& p_W, const Vec3& z_W, const Vec3& x_hint_W) {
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

Pose ToolPoseAt(const RobotModel& model, int tool_link, const Pose& X_WB, const Pose& X_LT, const std::vector<double>& q) {
  return X_WB * LinkPoses(model, q)[static_cast<std::size_t>(tool_link)] * X_LT;
}

// The untouchable region and the moving parts of the world, built once before the run.
struct World {
  std::vector<std::string> collider_labels;  // per SlaveWorld tissue id
  haptics::UntouchableField field;
  std::vector<std::pair<std::string, std::shared_ptr<haptics::MovingField>>> fields;  // label, field
};

// Signed distance to a closed mesh, voxelised at voxel_m; errors name `where`.
std::shared_ptr<const haptics::VoxelDistanceField> MeshField(const haptics::TriangleMesh& mesh, double voxel_m,
                                                             double padding_m, const std::string& where) {
  haptics::VoxelFieldOptions fo;
  fo.padding_m = padding_m;
  try {
    return std::make_shared<haptics::VoxelDistanceField>(
        haptics::VoxelDistanceField::FromClosedMesh(mesh, voxel_m, fo));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
  }
}

std::string LabelName(const haptics::LabelTable& table, haptics::Label id) {
  const haptics::LabelInfo* info = table.Find(id);
  return info ? info->name : fmt::format("label_{}", id);
}

}  // namespace

double TrajectoryEnd(const TrajectorySpec& t) {
  if (t.kind == "waypoints") return t.times_s.empty() ? 0.0 : t.times_s.back();
  if (t.points_W.size() < 2 || !(t.speed_m_per_s > 0)) return 0.0;
  return (t.points_W[1] - t.points_W[0]).norm() / t.speed_m_per_s;
}

haptics::Vec3 TrajectoryTarget(const TrajectorySpec& t, double t_s) {
  if (t.points_W.empty()) return Vec3::Zero();
  if (t.kind == "waypoints") {
    if (t_s <= t.times_s.front()) return t.points_W.front();
    for (std::size_t i = 1; i < t.points_W.size(); ++i) {
      if (t_s < t.times_s[i]) {
        const double span = t.times_s[i] - t.times_s[i - 1];
        const double a = span > 0 ? (t_s - t.times_s[i - 1]) / span : 1.0;
        return t.points_W[i - 1] + a * (t.points_W[i] - t.points_W[i - 1]);
      }
    }
    return t.points_W.back();
  }
  const double end = TrajectoryEnd(t);
  if (t.points_W.size() < 2 || end <= 0 || t_s >= end) return t.points_W.back();
  if (t_s <= 0) return t.points_W.front();
  return t.points_W[0] + (t_s / end) * (t.points_W[1] - t.points_W[0]);
}

RunOutput RunScenario(const Scenario& s, const std::function<void(double)>& progress) {
  if (s.rate_hz != 1000.0) {
    throw std::invalid_argument(
        fmt::format("{}: the slave world steps at a fixed 1000 Hz, got {}", Where(s, "run.rate"), s.rate_hz));
  }
  const TrajectorySpec& traj = s.trajectory;
  if (traj.kind == "approach" && traj.points_W.size() != 2) {
    throw std::invalid_argument(Where(s, "trajectory") + ": an approach needs `from` and `to`");
  }
  if (traj.kind == "waypoints" && (traj.points_W.empty() || traj.points_W.size() != traj.times_s.size())) {
    throw std::invalid_argument(Where(s, "trajectory.points") + ": needs timed points");
  }

  RunOutput out;
  out.scenario_name = s.file.stem().string();

  // Robot and world.
  const RobotModel model = LoadRobotModel(s.robot.urdf, s.robot.package_path);
  const int tool_link = model.FindLink(s.robot.tool_link);
  if (tool_link < 0) throw std::invalid_argument(Where(s, "world.robot.tool_link") + ": no link '" + s.robot.tool_link + "'");
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    out.joint_names.push_back(model.joints[j].name);
    if (model.joints[j].type != RobotJoint::kFixed) out.movable_joints.push_back(static_cast<int>(j));
  }
  SlaveWorldConfig wc;
  wc.X_WB = s.robot.X_WB;
  wc.tool_link = s.robot.tool_link;
  wc.X_LT = s.robot.X_LT;
  wc.tool = s.tool;
  const haptics::SatelliteSet slave_layout = haptics::MakeLayout(s.haptics.tool, s.haptics.layout);
  SlaveWorld slave(model, wc, slave_layout);

  // Anatomy: colliders and the untouchable field.
  World w;
  std::map<std::string, std::pair<haptics::TriangleMesh, double>> mesh_of_label;  // label → mesh, voxel
  for (const AnatomyMeshSpec& m : s.meshes) {
    MeshLoadOptions options;
    options.scale = Vec3::Constant(m.scale);
    haptics::TriangleMesh mesh = LoadMesh(m.file, options).mesh;
    slave.AddTissue(m.label, mesh,
                    MeshField(mesh, m.voxel_m, kContactFieldPaddingM,
                              fmt::format("{}: {}", Where(s, "world.anatomy.meshes"), m.file.string())));
    w.collider_labels.push_back(m.label);
    mesh_of_label.emplace(m.label, std::make_pair(std::move(mesh), m.voxel_m));
  }
  std::unique_ptr<LoadedVolume> volume;
  haptics::ObjectMap objects;
  if (!s.volume.file.empty()) {
    volume = std::make_unique<LoadedVolume>(LoadLabelVolume(s.volume.file));
    volume->volume.set_X_WV(s.volume.X_WV);
    if (!s.volume.label_table.empty()) volume->labels = ReadLabelTable(s.volume.label_table);
    objects = haptics::FindObjects(volume->volume);
    if (s.meshes.empty()) {
      std::map<haptics::Label, int> per_label;
      for (const haptics::VolumeObject& o : objects.objects) ++per_label[o.label];
      for (const haptics::VolumeObject& o : objects.objects) {
        const std::string label = LabelName(volume->labels, o.label);
        const std::string name = per_label[o.label] > 1 ? fmt::format("{}#{}", label, o.id) : label;
        haptics::VoxelFieldOptions contact;
        contact.padding_m = kContactFieldPaddingM;
        slave.AddTissue(name, haptics::ExtractObjectSurface(volume->volume, objects, o.id),
                        std::make_shared<haptics::VoxelDistanceField>(
                            haptics::VoxelDistanceField::FromObject(volume->volume, objects, o.id, contact)));
        w.collider_labels.push_back(label);
      }
    }
  }
  for (int id = 0; id < slave.tissue_count(); ++id) out.tissue_names.push_back(slave.tissue_name(id));

  haptics::VoxelFieldOptions field_options;
  field_options.padding_m = s.haptics.layout.aura_m + s.haptics.margin_m + kFieldExtraPaddingM;
  std::map<int, int> field_of_object;  // volume object id → field index
  auto add_field = [&](const std::string& label, std::shared_ptr<const haptics::DistanceField> inner, bool mark = true) {
    auto moving = std::make_shared<haptics::MovingField>(std::move(inner));
    const int index = w.field.AddObject(moving, label);
    if (mark) w.field.Mark(index);
    w.fields.emplace_back(label, moving);
    return index;
  };
  auto add_object = [&](int id, bool mark = true) {
    const auto known = field_of_object.find(id);
    if (known != field_of_object.end()) return known->second;
    const int index = add_field(LabelName(volume->labels, objects.object(id).label),
                                std::make_shared<haptics::VoxelDistanceField>(
                                    haptics::VoxelDistanceField::FromObject(volume->volume, objects, id, field_options)),
                                mark);
    field_of_object.emplace(id, index);
    return index;
  };
  for (const std::string& label : s.untouchable.labels) {
    const haptics::LabelInfo* info = volume ? volume->labels.FindByName(label) : nullptr;
    bool found = false;
    if (info) {
      for (const haptics::VolumeObject& o : objects.objects) {
        if (o.label == info->id) {
          add_object(o.id);
          found = true;
        }
      }
    }
    if (found) continue;
    const auto mesh = mesh_of_label.find(label);
    if (mesh == mesh_of_label.end()) {
      throw std::invalid_argument(Where(s, "untouchable.labels") + ": no volume object or mesh is labelled '" + label + "'");
    }
    add_field(label, MeshField(mesh->second.first, mesh->second.second, field_options.padding_m,
                               Where(s, "untouchable.labels") + ": " + label));
  }
  for (int id : s.untouchable.objects) {
    if (!volume || id < 1 || id > static_cast<int>(objects.objects.size())) {
      throw std::invalid_argument(fmt::format("{}: no volume object {}", Where(s, "untouchable.objects"), id));
    }
    add_object(id);
  }
  // Clicks: the camera's view at time 0 and a field (unmarked) for each clicked object.
  std::unique_ptr<ScenarioClicks> clicks = MakeScenarioClicks(s, w.field, [&](int id) { return add_object(id, false); });

  // Tissue motion: which colliders and fields move.
  const bool pulsation = s.tissue_motion.kind == "pulsation";
  auto moves = [&](const std::string& label) {
    return pulsation && std::find(s.tissue_motion.labels.begin(), s.tissue_motion.labels.end(), label) !=
                            s.tissue_motion.labels.end();
  };
  auto pulse_offset = [&](double t) -> Vec3 {
    if (!pulsation) return Vec3::Zero();
    return s.tissue_motion.amplitude_m * std::sin(2.0 * std::numbers::pi * s.tissue_motion.frequency_hz * t) *
           s.tissue_motion.direction.normalized();
  };
  auto place_tissue = [&](double t) {
    if (!pulsation) return;
    Pose X_WO = Pose::Identity();
    X_WO.translation() = pulse_offset(t);
    for (int id = 0; id < slave.tissue_count(); ++id) {
      if (moves(w.collider_labels[static_cast<std::size_t>(id)])) slave.SetTissuePose(id, X_WO);
    }
    for (auto& [label, field] : w.fields) {
      if (moves(label)) field->set_X_WO(X_WO);
    }
  };

  // Force models and the tool-surface distance.
  std::vector<haptics::ForceModel> models;
  // An empty list means all seven (Scenario::models).
  const std::vector<ForceModelKind> kinds =
      s.models.empty() ? std::vector<ForceModelKind>(haptics::AllForceModels().begin(), haptics::AllForceModels().end())
                       : s.models;
  for (ForceModelKind kind : kinds) {
    models.push_back(haptics::MakeForceModel(kind, s.haptics));
    out.models.push_back(ModelRun{kind, {}, {}});
  }
  const haptics::ToolSurfaceDistance tool_distance(s.tool);

  // Initial posture: IK for the first target from the home postures (see the header), set at rest.
  const Vec3& axis = traj.tool_axis_W;
  std::vector<double> q_ik(model.joints.size(), 0.0);
  {
    IkOptions first;
    first.max_iterations = kInitialIkIterations;
    IkResult best;
    bool have = false;
    for (double c : kHomeFractions) {
      std::vector<double> home(model.joints.size(), 0.0);
      for (std::size_t j = 0; j < home.size(); ++j) {
        const RobotJoint& joint = model.joints[j];
        if (joint.type == RobotJoint::kFixed) continue;
        const double upper = std::isfinite(joint.upper) ? joint.upper : 1.0;
        home[j] = std::clamp(c * upper, joint.lower, joint.upper);
      }
      const Pose X_home = ToolPoseAt(model, tool_link, s.robot.X_WB, s.robot.X_LT, home);
      IkResult r = SolveIk(model, tool_link, s.robot.X_LT, s.robot.X_WB,
                           TargetPose(TrajectoryTarget(traj, 0.0), axis, X_home.linear().col(0)), home, first);
      const bool better = !have || r.position_error_m + 0.02 * r.orientation_error_rad <
                                       best.position_error_m + 0.02 * best.orientation_error_rad;
      if (better) {
        best = std::move(r);
        have = true;
      }
      if (best.converged) break;
    }
    if (!best.converged) {
      throw std::runtime_error(fmt::format(
          "{}: the arm cannot reach the first target from its home postures (IK: {:.3g} mm, {:.3g} rad off); "
          "move world.robot.base",
          Where(s, "trajectory"), best.position_error_m * 1e3, best.orientation_error_rad));
    }
    q_ik = best.q;
  }
  slave.robot().SetJointPositions(q_ik);
  if (clicks) clicks->ApplyBeforeRun();
  place_tissue(0.0);
  slave.Refresh();
  std::vector<double> kp, kd;
  CriticallyDampedGains(model, q_ik, kControlOmega, &kp, &kd);

  const double end_s = TrajectoryEnd(traj);
  const double duration = s.duration_s > 0 ? s.duration_s : end_s + kHoldAfterEndS;
  const long n = std::max(1L, std::lround(duration / SlaveWorld::kStepS));
  const long progress_every = std::max(1L, n / 100);
  out.ticks.reserve(static_cast<std::size_t>(n));
  for (ModelRun& m : out.models) m.results.reserve(static_cast<std::size_t>(n));

  std::vector<double> q_cmd(q_ik.size());
  double sum_sq = 0.0;
  for (long k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) * SlaveWorld::kStepS;
    if (clicks) clicks->ApplyAtTick(k);
    const Vec3 target = TrajectoryTarget(traj, t);
    const Pose X_prev = ToolPoseAt(model, tool_link, s.robot.X_WB, s.robot.X_LT, q_ik);
    const IkResult ik =
        SolveIk(model, tool_link, s.robot.X_LT, s.robot.X_WB, TargetPose(target, axis, X_prev.linear().col(0)), q_ik);
    for (std::size_t j = 0; j < q_cmd.size(); ++j) {
      const double qdot = (ik.q[j] - q_ik[j]) / SlaveWorld::kStepS;
      q_cmd[j] = ik.q[j] + (kp[j] > 0 ? kd[j] / kp[j] * qdot : 0.0);
    }
    q_ik = ik.q;
    slave.robot().SetJointTargets(q_cmd, kp, kd);
    place_tissue(t);
    slave.Step();

    const Pose X_WT = slave.ToolPose();
    TickRecord rec;
    rec.t_s = slave.time_s();
    rec.q = slave.robot().JointPositions();
    rec.target_W = target;
    rec.tip_W = X_WT.translation();
    rec.R_WT = X_WT.linear();
    rec.tracking_error_m = (rec.tip_W - target).norm();
    rec.tool_distance_m = tool_distance(X_WT, w.field);
    rec.penetration_m.resize(static_cast<std::size_t>(slave.tissue_count()));
    for (int id = 0; id < slave.tissue_count(); ++id) rec.penetration_m[static_cast<std::size_t>(id)] = slave.CurrentPenetration(id);
    for (std::size_t i = 0; i < models.size(); ++i) out.models[i].results.push_back(models[i].Evaluate(X_WT, w.field));
    out.tracking.max_m = std::max(out.tracking.max_m, rec.tracking_error_m);
    sum_sq += rec.tracking_error_m * rec.tracking_error_m;
    out.ticks.push_back(std::move(rec));
    if (progress && (k % progress_every == 0 || k == n)) progress(static_cast<double>(k) / static_cast<double>(n));
  }
  slave.Finish();
  out.contacts = slave.contacts();
  out.tracking.rms_m = std::sqrt(sum_sq / static_cast<double>(n));
  out.duration_s = slave.time_s();
  out.untouchable_lipschitz = w.field.lipschitz_bound();
  if (clicks) out.clicks = clicks->Finish();

  double reach_m = 0.0;
  for (const haptics::Satellite& sat : slave_layout.points) reach_m = std::max(reach_m, sat.p_T.norm());
  for (ModelRun& m : out.models) {
    std::vector<haptics::RunSample> samples(out.ticks.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
      samples[i].t_s = out.ticks[i].t_s;
      // With pulsating tissue the step is the tool's motion relative to the tissue it feels.
      samples[i].p_WTo = out.ticks[i].tip_W - pulse_offset(out.ticks[i].t_s);
      samples[i].R_WT = out.ticks[i].R_WT;
      samples[i].force_W = m.results[i].force_W;
      samples[i].tool_distance_m = out.ticks[i].tool_distance_m;
    }
    m.metrics = haptics::ComputeRunMetrics(samples, reach_m);
  }
  return out;
}

}  // namespace hapnav::sim
