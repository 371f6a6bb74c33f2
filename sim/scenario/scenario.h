#pragma once
// Scenario files (YAML): the world (robot, tool, anatomy and its registration, tissue motion),
// which tissue is untouchable, the haptics, the tool's trajectory, the run and its output.
// Every key, its unit and default: docs/scenarios.md. SI units throughout (m, s, N, rad).

#include <filesystem>
#include <string>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/voxel_distance_field.h"
#include "perception/pinhole_camera.h"
#include "sim/common/input_error.h"
#include "sim/io/yaml_reader.h"
#include "sim/scenario/scenario_limits.h"

namespace hapnav::sim {

/// A pose written as {xyz: [x, y, z] (m), rpy: [roll, pitch, yaw] (rad, URDF's fixed-axis
/// X-Y-Z convention)}; both optional (zero).
haptics::Pose ReadPose(const YamlMap& map);

struct RobotSpec {
  std::filesystem::path urdf;                       ///< resolved against the scenario's folder
  std::string tool_link;                            ///< the link that carries the tool
  std::vector<std::filesystem::path> package_path;  ///< where package:// URIs are searched
  haptics::Pose X_WB = haptics::Pose::Identity();   ///< robot base in the world
  haptics::Pose X_LT = haptics::Pose::Identity();   ///< tool frame (tip) in the tool link's frame
  InputPlace urdf_at, tool_link_at;                 ///< where the keys stand, for later errors
};

struct AnatomyMeshSpec {
  std::filesystem::path file;
  std::string label;   ///< the tissue's name, as untouchable.labels refers to it
  double scale = 1.0;  ///< the file's unit in metres (1e-3 for a mesh in millimetres)
  /// Voxel size of the distance field built from the mesh (contact monitor, untouchable), m.
  double voxel_m = 0.25e-3;
  InputPlace file_at, voxel_at;  ///< where the keys stand, for errors found when loading
};

struct AnatomyVolumeSpec {
  std::filesystem::path file;                      ///< empty: no volume
  std::filesystem::path label_table;               ///< optional YAML of {id, name, color}
  haptics::Pose X_WV = haptics::Pose::Identity();  ///< registration of the volume in the world
  InputPlace file_at, label_table_at;              ///< where the keys stand
};

/// `tissue_motion.kind`.
enum class TissueMotionKind {
  kNone,       ///< `none`: the tissue stays where the scenario puts it
  kPulsation,  ///< `pulsation`: the listed tissue moves sinusoidally along `direction`
};

struct TissueMotionSpec {
  TissueMotionKind kind = TissueMotionKind::kNone;
  std::vector<std::string> labels;  ///< tissue that moves
  haptics::Vec3 direction = haptics::Vec3::UnitZ();
  double amplitude_m = 0.0;
  double frequency_hz = 1.0;
  std::vector<InputPlace> label_at;  ///< where each of `labels` stands (same order)
};

/// A named pinhole camera of the scene (`cameras:`), for clicks and snapshots.
struct CameraSpec {
  std::string name;
  perception::PinholeCamera camera;  ///< intrinsics (pixels), X_WC (OpenCV frame), near/far (m)
};

/// One click of `untouchable.clicks` on the view of `untouchable.camera`.
struct ClickSpec {
  int u = 0;           ///< column, pixels, in [0, width)
  int v = 0;           ///< row, pixels, in [0, height)
  bool timed = false;  ///< false: before the run; true: at tick `tick` of the run
  double t_s = 0.0;    ///< timed only: the time written in the file, s
  long tick = 0;       ///< timed only: round(t_s / 1 ms) ≥ 1, the first tick that feels it
  std::string where;   ///< "FILE:LINE:COL: untouchable.clicks[i]", for messages
};

/// `view`: how the scenario's cameras draw the tissue (sim/scenario/scenario_view.h ViewStyle). Keys:
/// palette (labels | realistic), light (intensity, [0, 4]), falloff (m, [0, 1], 0 = none: the
/// distance from the lens at which the lamp gives `light`, falling off as the inverse square),
/// sensor_noise (σ in 8-bit levels, [0, 64]), noise_seed (integer ≥ 0).
struct ViewSpec {
  bool realistic = false;  ///< palette: realistic (else the label table's colours)
  double light = 1.0;
  double falloff_m = 0.0;
  double sensor_noise_levels = 0.0;
  unsigned noise_seed = 1;
};

struct UntouchableSpec {
  std::vector<std::string> labels;   ///< by label name
  std::vector<int> objects;          ///< by object id of the label volume
  std::string camera;                ///< the camera `clicks` are made on (empty: no clicks)
  std::vector<ClickSpec> clicks;     ///< file order; each toggles the winning object of its region
  std::vector<InputPlace> label_at;  ///< where each of `labels` stands (same order)
  InputPlace objects_at;             ///< where `objects` stands
};

/// `trajectory.kind`.
enum class TrajectoryKind {
  kApproach,   ///< `approach`: from `from` to `to` at `speed`
  kWaypoints,  ///< `waypoints`: timed tip positions, linear between them
};

struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::kApproach;
  std::vector<haptics::Vec3> points_W;  ///< approach: from, to; waypoints: the tip positions
  std::vector<double> times_s;          ///< waypoints only: when each point is reached
  double speed_m_per_s = 5e-3;          ///< approach only
  haptics::Vec3 tool_axis_W = haptics::Vec3::UnitZ();
  InputPlace at;  ///< the `trajectory` section, for errors about reaching it
  /// Where each of points_W stands (approach: `from`, `to`; waypoints: `points[i].tip`), for
  /// errors and warnings about reaching it.
  std::vector<InputPlace> point_at;
};

struct Scenario {
  std::filesystem::path file;
  RobotSpec robot;
  haptics::ToolShape tool;
  std::vector<AnatomyMeshSpec> meshes;
  std::vector<CameraSpec> cameras;  ///< file order
  ViewSpec view;
  AnatomyVolumeSpec volume;
  TissueMotionSpec tissue_motion;
  UntouchableSpec untouchable;
  haptics::HapticsConfig haptics;
  std::vector<haptics::ForceModelKind> models;  ///< all eight when the file lists none
  /// Passes of the [1 2 1]/4 filter over each untouchable field's φ before its gradient is taken
  /// (haptics::VoxelFieldConfig::smoothing_passes; `haptics.field_smoothing`). 0 keeps the exact
  /// distance transform of the voxel mask, staircase and all.
  int field_smoothing_passes = haptics::kDefaultFieldSmoothingPasses;
  /// haptics.pointshell_spacing (m): the surface models' point-shell spacing; 0 (the default) uses
  /// the finest voxel spacing of the untouchable fields (ScenarioWorld::ModelConfig).
  double pointshell_spacing_m = 0.0;
  TrajectorySpec trajectory;
  double duration_s = 0.0;  ///< 0 = until the trajectory ends and the arm has settled
  /// Where the run's length is set: run.duration, or the trajectory section without it.
  InputPlace duration_at;
  /// run.tracking_tolerance, m: the largest |tip − target| of a run that follows its trajectory
  /// (sim/scenario/scenario_limits.h).
  double tracking_tolerance_m = kDefaultTrackingToleranceM;
  /// run.settle_tolerance, m: with duration 0 the run holds the last waypoint until the tip has
  /// stayed this close to it for kSettleWindowS, at most max_hold_s (sim/scenario/scenario_limits.h).
  double settle_tolerance_m = kDefaultSettleToleranceM;
  double max_hold_s = kDefaultMaxHoldS;  ///< run.max_hold, s
  unsigned seed = 1;
  std::filesystem::path output_dir;
  bool plots = true;
};

/// The camera named `name` (empty: the first). Throws ConfigError "FILE: cameras: …" naming the
/// cameras there are when none has that name or the scenario has none.
const CameraSpec& FindCamera(const Scenario& scenario, const std::string& name);

/// Reads and checks a scenario: keys (each once per map), types, ranges (sim/scenario/scenario_limits.h),
/// names and that every referenced file is a regular file (sim/common/input_file.h). Throws ConfigError
/// "FILE:LINE:COL: KEY: reason". What the files hold is checked by sim/scenario/scenario_files.h.
Scenario LoadScenario(const std::filesystem::path& file);

}  // namespace hapnav::sim
