#pragma once
// Loading what a scenario names (the robot, the anatomy meshes, the label volume and its table),
// the same way for `check`, `run`, `compare`, `snapshot`, `click` and `study`: a file that fails
// to load, or loads but cannot serve the scenario, is a ConfigError at the scenario key that
// names it ("SCENARIO:LINE:COL: world.anatomy.meshes[2].file: LoadMesh: 'x.stl': reason"), so
// every command refuses it with the same one-line message and exit status 2.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "haptics/connected_objects.h"
#include "sim/io/mesh_loader.h"
#include "sim/io/volume_loader.h"
#include "sim/robot/robot_model.h"
#include "sim/scenario/scenario.h"

namespace hapnav::sim {

/// world.robot: LoadRobotModel(urdf, package_path). Also refuses what the Bullet world cannot
/// build: a tool link the robot does not have (at world.robot.tool_link, with the nearest link
/// names and the list of them, sim/common/name_hint.h) and a massless child
/// link of a movable joint (at world.robot.urdf: Bullet cannot accelerate a link without mass).
/// Throws ConfigError; the URDF loader's own message (file, element) follows the key.
RobotModel LoadScenarioRobot(const Scenario& scenario);

/// Loads every collision mesh of `robot`'s links (as the Bullet world will), so that a corrupt
/// link mesh is refused before a run. Throws ConfigError at world.robot.urdf naming the link.
void CheckRobotMeshes(const Scenario& scenario, const RobotModel& robot);

/// world.anatomy.meshes[i], scaled by its `scale`, which must be closed (watertight: depth into
/// an open surface has no meaning). Throws ConfigError at meshes[i].file. Precondition: i <
/// scenario.meshes.size().
LoadedMesh LoadScenarioMesh(const Scenario& scenario, std::size_t i);

/// The padding of every mesh's distance field (contact monitor and untouchable field alike), m:
/// the largest aura + margin that reads it, plus 1 mm.
double MeshFieldPadding(const Scenario& scenario);

/// Refuses a mesh whose distance field (its `voxel` size over its bounds grown by
/// MeshFieldPadding, haptics::VoxelizeLatticeDims) would exceed 512³ voxels or the memory budget
/// (sim/common/memory_budget.h, two fields per untouchable mesh), before any is built: ConfigError at
/// meshes[i].voxel giving the lattice, the mesh's extent in metres and the way out (`scale:
/// 0.001` for a mesh in millimetres read as metres, else a coarser `voxel`). `mesh` is
/// LoadScenarioMesh(scenario, i).mesh. `check` and `run` call it alike.
void CheckMeshFieldSize(const Scenario& scenario, std::size_t i, const haptics::TriangleMesh& mesh);

/// world.anatomy.volume: the label volume, its labels replaced by label_table's when the
/// scenario gives one, placed at volume.registration (X_WV). Throws ConfigError at volume.file or
/// volume.label_table. Precondition: the scenario has a volume.
LoadedVolume LoadScenarioVolume(const Scenario& scenario);

/// What untouchable.labels and world.tissue_motion.labels may name: the mesh labels in file
/// order, then the names in `volume`'s label table (null: no volume) of the labels that mark at
/// least one of its `objects` (a name without voxels marks nothing), not already listed byte for
/// byte (names differing in case are listed each: sim/common/name_match.h).
std::vector<std::string> ScenarioLabelNames(const Scenario& scenario, const LoadedVolume* volume,
                                            const haptics::ObjectMap* objects);
/// The same with the volume's label table `labels` and its `objects`.
std::vector<std::string> ScenarioLabelNames(const Scenario& scenario, const haptics::LabelTable& labels,
                                            const haptics::ObjectMap& objects);

/// The scenario's names as its files give them (CheckScenarioNames): each untouchable.labels and
/// world.tissue_motion.labels entry, in order, replaced by the name of `labels` it matched.
struct ScenarioNames {
  std::vector<std::string> untouchable_labels;
  std::vector<std::string> motion_labels;
};

/// Checks the names the scenario uses against what its files hold: every untouchable.labels and
/// world.tissue_motion.labels entry must match one of `labels` (ScenarioLabelNames) by the rule
/// of sim/common/name_match.h (exactly; else ignoring ASCII case when only one name does), every
/// untouchable.objects id must lie in [1, object_count] (the volume's objects). Returns the names
/// matched. Throws ConfigError at the entry: for a name matching nothing with the nearest names
/// and the list of them (sim/common/name_hint.h), for one matching several ignoring case listing them.
ScenarioNames CheckScenarioNames(const Scenario& scenario, const std::vector<std::string>& labels, int object_count);

/// The anatomy a scenario's files hold, loaded once: what the world, the camera views and the
/// clicks are made of.
struct ScenarioAnatomy {
  /// world.anatomy.meshes in file order (LoadScenarioMesh: scaled, closed), each within its field
  /// size (CheckMeshFieldSize).
  std::vector<LoadedMesh> meshes;
  /// world.anatomy.volume (LoadScenarioVolume: its label table and registration applied).
  std::optional<LoadedVolume> volume;
  /// The volume's connected objects over every layer (haptics::FindObjects); empty without one.
  haptics::ObjectMap objects;
  /// Per object id − 1: its label's name (`label_N` when the table has none), or "name#id" when
  /// the label has several objects — the names colliders, fields and views carry.
  std::vector<std::string> object_names;
  /// Per object id − 1: its label's name alone.
  std::vector<std::string> object_labels;

  const LoadedVolume* volume_or_null() const { return volume ? &*volume : nullptr; }
  /// The names untouchable.labels may use (ScenarioLabelNames over these files).
  std::vector<std::string> LabelNames(const Scenario& scenario) const;
};

/// Loads the meshes and the volume of `scenario` and finds the volume's objects, telling each step
/// to the setup listener (sim/common/setup_progress.h). Throws ConfigError at the key of the file
/// that fails (what LoadScenarioMesh, CheckMeshFieldSize and LoadScenarioVolume throw).
ScenarioAnatomy LoadScenarioAnatomy(const Scenario& scenario);

/// Everything a scenario's files hold, loaded once: `check`, the world (BuildScenarioWorld), the
/// camera views (PerceiveScenario) and the clicks take it, so that a run reads each file once and
/// every command refuses a bad file with the same message at its key.
struct ScenarioAssets {
  RobotModel robot;         ///< world.robot (LoadScenarioRobot), its link meshes checked (CheckRobotMeshes)
  ScenarioAnatomy anatomy;  ///< world.anatomy (LoadScenarioAnatomy)
};

/// LoadScenarioRobot and CheckRobotMeshes, then LoadScenarioAnatomy. Throws what they throw.
ScenarioAssets LoadScenarioAssets(const Scenario& scenario);

}  // namespace hapnav::sim
