#pragma once
// The world a scenario describes, built once before a run (docs/design.md §2): the slave arm in a
// SlaveWorld with the scenario's tool and satellites, the tissue colliders, the untouchable field
// and the tissue motion — shared by the scripted runner (sim/scenario/scenario_runner.h: the tool follows
// the trajectory) and the closed loop (sim/study/closed_loop.h: a virtual operator moves it through the
// master device and the teleoperation link).
//
// What is built from a Scenario (docs/scenarios.md):
//  - the robot (LoadRobotModel) in a SlaveWorld at world.robot.base, carrying the scenario's
//    tool at robot.tool_frame in robot.tool_link, with the satellites of the haptics layout;
//  - tissue colliders: one per anatomy mesh (named by its label), or, without meshes, one per
//    object of the label volume (ExtractObjectSurface; named by its label, "label#id" when a label
//    has several objects, "label_N" for a label value the table does not name);
//  - the untouchable field: one object per untouchable region — every volume object carrying an
//    untouchable label and every object listed by id (VoxelDistanceField::FromObject with padding
//    = aura + margin + 1 mm, the volume placed at X_WV = volume.registration); a label the volume
//    does not name (or with no volume) gets the field of its closed mesh at the mesh's `voxel`
//    size (VoxelDistanceField::FromClosedMesh). Each is wrapped in a MovingField and marked;
//  - clicks (untouchable.camera, untouchable.clicks): the camera's view at time 0 linked to the
//    volume's objects and an unmarked field for every clicked object not yet marked
//    (sim/scenario/scenario_clicks.h); the runner applies them;
//  - tissue motion: `pulsation` places every collider and field of the moving labels at the pure
//    translation X_WO(t) = amplitude · sin(2π f t) · direction, so collider and field move as one.
//
// The arm follows tool targets through ArmTracker: SolveIk from the previous solution → joint
// targets q* = q_ik + (2/ω) q̇_ik (the velocity feed-forward that makes the PD law
// τ = kp(q* − q) − kd q̇ equal kp(q_ik − q) + kd(q̇_ik − q̇), since kd/kp = 2/ω; q̇_ik by the
// backward difference of the IK solutions). Gains, fixed for the run from the initial posture q0:
// kp_j = I_j ω², kd_j = 2 I_j ω with ω = kControlOmega and I_j the composite inertia of the
// subtree beyond joint j about its axis (critically damped, time constant 1/ω ≈ 33 ms).
// Initial state: q0 = SolveIk(first target, up to 500 iterations) from the home postures
// q_j = c · upper_j for c = 0, 0.2, 0.4, 0.6, 0.8 in turn (the first that converges).
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "haptics/connected_objects.h"
#include "haptics/moving_field.h"
#include "haptics/satellite_layout.h"
#include "haptics/untouchable_field.h"
#include "sim/io/volume_loader.h"
#include "sim/robot/inverse_kinematics.h"
#include "sim/robot/robot_model.h"
#include "sim/robot/slave_world.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_clicks.h"
#include "sim/scenario/scenario_files.h"

namespace hapnav::sim {

/// Natural frequency of the joint PD loops, rad/s (see the file comment).
inline constexpr double kControlOmega = 30.0;

struct ScenarioWorld {
  RobotModel model;
  int tool_link = -1;
  haptics::SatelliteSet layout;  ///< the haptics layout's satellites, in T
  double reach_m = 0.0;          ///< farthest satellite from the tip, m
  std::unique_ptr<SlaveWorld> slave;
  std::vector<std::string> collider_labels;  ///< per SlaveWorld tissue id: the label it carries
  haptics::UntouchableField field;           ///< the untouchable regions, all marked
  /// Per field object (UntouchableField index order): its label and its placement.
  std::vector<std::pair<std::string, std::shared_ptr<haptics::MovingField>>> fields;
  /// The scenario's files (LoadScenarioAssets), shared: the world reads them, never changes them.
  std::shared_ptr<const ScenarioAssets> assets;
  const LoadedVolume* volume = nullptr;         ///< the label volume in `assets`, null without one
  const haptics::ObjectMap* objects = nullptr;  ///< its connected objects, null without a volume
  TissueMotionSpec motion;
  /// The scenario's clicks (untouchable.camera, untouchable.clicks), ready to apply; null without
  /// them. Every clicked object already has a field (unmarked unless the scenario marks it).
  std::unique_ptr<ScenarioClicks> clicks;
  /// Volume object id → its index in `field`, for every volume object that has a field.
  std::map<int, int> field_of_object;
  /// The finest voxel spacing over the untouchable fields (every object's, marked or not), m.
  double finest_field_spacing_m = haptics::kDefaultPointShellSpacing_m;

  /// The pulsation's translation at time t (zero without pulsation), m.
  haptics::Vec3 PulseOffset(double t_s) const;
  /// Places the moving colliders and fields at time t (nothing without pulsation).
  void PlaceTissue(double t_s);
  /// Whether collider `id` carries an untouchable label (its contacts are the paper's errors).
  bool IsUntouchableCollider(int id) const;
};

/// Builds the world of `scenario` from its files `assets` (see the file comment). Throws
/// std::invalid_argument naming the scenario file and key (an untouchable label nothing carries,
/// an object id the volume lacks, a field that cannot be built) and what SlaveWorld throws. Several
/// worlds may be built from one `assets` at once (the study's threads).
std::unique_ptr<ScenarioWorld> BuildScenarioWorld(const Scenario& scenario,
                                                  std::shared_ptr<const ScenarioAssets> assets);
/// The same after LoadScenarioAssets(scenario), which throws what the loaders throw.
std::unique_ptr<ScenarioWorld> BuildScenarioWorld(const Scenario& scenario);

/// The untouchable field index of volume object `object_id`, adding an unmarked field for it (built
/// as the scenario's untouchable objects are, aura + margin + 1 mm of padding) when it has none.
/// Not for the hot path: it builds a distance field. Throws std::invalid_argument for a world
/// without a volume or an id outside [1, object count], and what VoxelDistanceField::FromObject throws.
int AddObjectField(const Scenario& scenario, ScenarioWorld& world, int object_id);

/// The scenario's haptics with the surface models' point-shell spacing resolved: the scenario's
/// haptics.pointshell_spacing, else the world's finest field spacing (a point per surface voxel,
/// as Voxmap-PointShell samples its tool), coarsened where needed to stay within
/// haptics::kMaxPointShellPoints on the tool.
haptics::HapticsConfig ModelConfig(const Scenario& scenario, const ScenarioWorld& world);

/// Target pose: z along `z_W`, x = x_hint projected onto the plane ⟂ z (any ⟂ direction when
/// x_hint is parallel to z), at p_W.
haptics::Pose ToolTargetPose(const haptics::Vec3& p_W, const haptics::Vec3& z_W, const haptics::Vec3& x_hint_W);

/// Drives the arm of a ScenarioWorld toward tool targets, one tick at a time (see the file comment).
/// Track allocates nothing once warmed up (its IK solver and joint vectors keep their buffers;
/// tests/sim/scenario/slave_tick_alloc_test.cc).
class ArmTracker {
 public:
  /// Finds q0 for the tool tip at `first_tip_W` with the tool along `tool_axis_W`, sets the arm
  /// there at rest (and the tissue at time 0) and fixes the gains. Throws ConfigError at `at`
  /// (the input that placed the target) when IK does not converge from any home posture, with
  /// the cause of sim/scenario/arm_reach.h (`axis_key`: the key that set the tool axis).
  ArmTracker(ScenarioWorld& world, const haptics::Vec3& first_tip_W, const haptics::Vec3& tool_axis_W,
             const InputPlace& at, const char* axis_key = "trajectory.tool_axis");
  /// IK toward a tip at p_W with the tool along z_W (roll continued from the last solution) and
  /// the joint targets for the next SlaveWorld::Step. Returns the IK's position error, m.
  double Track(const haptics::Vec3& p_W, const haptics::Vec3& z_W);
  /// The tool pose of the last IK solution (forward kinematics, not Bullet's state).
  const haptics::Pose& SolutionToolPose() const { return X_solution_; }
  const std::vector<double>& solution() const { return q_ik_; }

 private:
  ScenarioWorld& world_;
  IkSolver ik_;
  IkResult solution_;  // the last IK solution (q and its tool pose)
  haptics::Pose X_solution_ = haptics::Pose::Identity();
  std::vector<double> q_ik_, q_cmd_, kp_, kd_;
};

/// The slave half of tick `tick` (≥ 1), as both runners — the scripted run and the closed loop —
/// step it: the clicks due at this tick applied (before the step and the force reading, so this
/// tick is the first to feel them), the arm driven toward the tool tip `target_W` with the tool
/// along `axis_W`, the moving tissue placed at the tick's end, tick·1 ms, and the world stepped.
/// Returns ArmTracker::Track's IK position error, m. Allocates nothing.
double StepSlaveTick(ScenarioWorld& world, ArmTracker& arm, long tick, const haptics::Vec3& target_W,
                     const haptics::Vec3& axis_W);

}  // namespace hapnav::sim
