#pragma once
// Deep validation of a scenario: everything it refers to is loaded and cross-checked (the robot
// and its tool link, every anatomy mesh, the label volume and its table, the untouchable names),
// and what a user needs to place a trajectory is reported: the robot's degrees of freedom, its
// links, the tool's home pose, and where each mesh, the volume and each label lie in the world.

#include <string>
#include <vector>

#include "haptics/geometry_types.h"
#include "sim/scenario/scenario.h"

namespace hapnav::sim {

/// What `check` found. Frames: W is the world; lengths in the report are millimetres.
struct ScenarioReport {
  std::vector<std::string> lines;  ///< what was loaded, one line each, for the user
  /// "warning: FILE:LINE:COL: KEY: reason", one line each: what `run` would warn of (a later
  /// waypoint the arm cannot reach, which `run` would not follow).
  std::vector<std::string> warnings;

  struct Joint {
    std::string name;
    std::string type;             ///< "revolute", "continuous" or "prismatic" (fixed joints are not listed)
    double lower = 0, upper = 0;  ///< limits: rad or m (±inf for a continuous joint)
    bool mimic = false;           ///< driven by `master`: q = multiplier · q_master + offset
    std::string master;
    double multiplier = 1, offset = 0;
  };
  struct Robot {
    std::string name;
    std::string urdf;
    std::vector<std::string> links;  ///< depth-first from the root (RobotModel order)
    std::vector<Joint> joints;       ///< the movable joints, in RobotModel order
    int independent_dof = 0;         ///< movable joints that are not mimics
    int mimic_dof = 0;               ///< movable joints that mimic another
    std::string tool_link;
    /// The home posture: every movable joint at 0 clamped into its limits, one entry per
    /// RobotModel joint (0 for fixed ones) — the first posture a run starts its IK from.
    std::vector<double> home_q;
    haptics::Pose X_WT_home = haptics::Pose::Identity();  ///< the tool frame (tip) at home, in W (m)
    std::vector<std::string> warnings;                    ///< RobotModel::warnings
  } robot;

  struct Bounds {
    haptics::Vec3 lo_mm = haptics::Vec3::Zero(), hi_mm = haptics::Vec3::Zero();  ///< axis-aligned in W
  };
  struct Mesh {
    std::string label, file;
    std::size_t triangles = 0;
    double voxel_mm = 0;
    Bounds bounds_W;  ///< of its vertices (mesh files are in the world frame, scaled by `scale`)
  };
  std::vector<Mesh> meshes;

  struct Label {
    int id = 0;
    std::string name;  ///< the table's name, or "label_<id>" for a value it does not name
    int layer = 0;     ///< the layer of a layered segmentation its voxels are in
    std::size_t voxels = 0;
    int objects = 0;  ///< connected components (6-connectivity)
    Bounds bounds_W;  ///< of its voxel cubes (centres ± half a spacing)
  };
  struct Volume {
    bool present = false;
    std::string file, format, pixel_type;
    haptics::Index3 dims = haptics::Index3::Zero();
    haptics::Vec3 spacing_mm = haptics::Vec3::Zero();
    int layers = 1;
    int object_count = 0;
    Bounds bounds_W;            ///< of all its voxel cubes, placed by volume.registration
    std::vector<Label> labels;  ///< every label that marks a voxel, by id
  } volume;

  std::vector<std::string> untouchable_labels;
  std::vector<int> untouchable_objects;
  std::size_t clicks = 0;
  std::vector<CameraSpec> cameras;
};

/// Loads what `scenario` refers to. Throws ConfigError naming the scenario file and the key whose
/// file or name is bad (with the loader's own reason: file, element, line), and at the first
/// waypoint when the arm cannot reach it, with the message `run` gives (sim/scenario/arm_reach.h). Every
/// later waypoint is solved for too, from the previous one's posture and then from the home
/// postures; one the arm cannot reach is a warning.
ScenarioReport CheckScenario(const Scenario& scenario);

/// The report as one JSON object (keys in a fixed order, numbers as sim/common/number_format.h writes
/// them: equal reports give equal bytes), ending in a newline. Keys: docs/scenarios.md, "check".
std::string ScenarioReportJson(const Scenario& scenario, const ScenarioReport& report);

}  // namespace hapnav::sim
