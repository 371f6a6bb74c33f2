#pragma once
// What a scenario's camera sees (docs/design.md §8): the scenario's tissue drawn by the offscreen renderer
// at the pose of time 0, labelled into regions from colour and depth only (never the id image),
// and — when the scenario has a label volume — the 2D–3D voxel map linking each region to the
// volume's objects. Behind `untouchable.clicks` in runs and the `snapshot` and `click` commands.
//
// The tissue drawn: every anatomy mesh (scaled to metres, in the world as loaded: meshes are
// given in world coordinates), or, in a scenario without meshes, the surface of every volume
// object (ExtractObjectSurface, placed by the volume's registration), smoothed for display
// (perception/mesh_smoothing.h: its voxel terraces would shade as stripes). Render object ids are
// 1..N in that order. Colours: the label table's colour of the tissue's label (by name), else a
// fixed palette entry by index — as linear albedo, with the style's texture noise on top.
//
// Why the voxel map needs the volume: its objects are what the untouchable field is built from,
// so the region → object link is the same one a run toggles. A scenario without a volume can be
// rendered and labelled (`snapshot`), but has nothing to link regions to.
//
// Deterministic: the same scenario and camera give the same pixels, regions and links.

#include <optional>
#include <string>
#include <vector>

#include "haptics/connected_objects.h"
#include "haptics/label_table.h"
#include "haptics/label_volume.h"
#include "perception/offscreen_renderer.h"
#include "perception/region_labeler.h"
#include "perception/rendered_view.h"
#include "perception/voxel_map.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_files.h"
#include "sim/scenario/view_report.h"

namespace hapnav::sim {

/// Where tissue colours come from.
enum class Palette {
  /// The label table's display colours (saturated, one hue per tissue), matte.
  kLabelTable,
  /// Surgical colours by label name (RealisticTissueLook): whitish-yellow nerves, pinkish-grey
  /// brainstem, dark red vessel, greyish tumour — close hues, as through the microscope — with a
  /// wet tissue's highlight. Unknown labels fall back to the label table's colour.
  kRealistic,
};

/// How scenario views are drawn.
struct ViewStyle {
  Palette palette = Palette::kLabelTable;
  /// RenderObject::texture_noise of every tissue, ∈ [0, 1]: 0.08 keeps colour from being a
  /// giveaway pixel by pixel while staying far within the labeller's tolerance per neighbour pair
  /// (region_labeler.h: amplitude 0.1 on 8-pixel cells changes colour by ≲ 2.5 % per pixel, a ΔE
  /// of ≲ 1.5, T = 6).
  float texture_noise = 0.08f;
  /// Noise lattice spacing, m: 1 mm is ≈ 8 pixels at the default camera (0.12 mm per pixel).
  float texture_cell_m = 1e-3f;
  perception::LightConfig light;
};

/// The realistic palette's albedo (sRGB-looking values in [0, 1], written linearly by the renderer)
/// and material of a label name; nullopt for names it does not know. Pairwise CIE76 ΔE at full
/// light: nerves vs brainstem ≥ 27, tumour vs brainstem 13.6, vessel vs anything ≥ 59; the nerves
/// differ from each other by only 3.8–11 (they touch no other nerve in the bundled views).
struct TissueLook {
  Eigen::Vector3f albedo;
  perception::Material material;
};
std::optional<TissueLook> RealisticTissueLook(const std::string& label);

/// The scenario's tissue as the renderer draws it.
struct SceneTissue {
  std::vector<perception::RenderObject> objects;  ///< object_id = index + 1
  std::vector<std::string> names;                 ///< per object: the mesh's label or the volume object's name
};

/// The volume of a scenario, placed in the world, with its objects.
struct SceneVolume {
  haptics::LabelVolume volume;            ///< X_WV = world.anatomy.volume.registration
  haptics::LabelTable labels;             ///< the file's, or world.anatomy.volume.label_table
  haptics::ObjectMap objects;             ///< haptics::FindObjects over every layer of the file
  std::vector<std::string> object_names;  ///< per object id − 1: "label", or "label#id" when a label has several
};

/// One camera's view of a scenario.
struct ScenarioView {
  CameraSpec camera;
  SceneTissue tissue;
  perception::RenderedView view;
  perception::RegionMap regions;
  std::optional<SceneVolume> volume;        ///< when the scenario has a volume
  std::optional<perception::VoxelMap> map;  ///< against `volume`, when there is one

  /// The name of ObjectMap object `id` ("" for 0 or no volume).
  std::string ObjectName(int id) const;
};

/// Per volume object id (entry 0 unused), whether it is untouchable when a run starts: every
/// object carrying a label of untouchable.labels or listed in untouchable.objects, then — with
/// `apply_clicks` — toggled by the clicks without `t` in file order (as
/// ScenarioClicks::ApplyBeforeRun does). Empty without a voxel map.
std::vector<bool> MarkedAtStart(const Scenario& scenario, const ScenarioView& view, bool apply_clicks = true);

/// Per region (index id − 1) of a view with a voxel map: its clear winner (ClickMarker's rule),
/// the winner's name and the support counts. Empty without a voxel map.
std::vector<RegionObjectColumns> RegionObjects(const ScenarioView& view);

/// The winner of region `id` of a view with a voxel map (ClickMarker's rule), 0 when none.
int RegionWinner(const ScenarioView& view, int region_id);

/// The label volume of `anatomy` (with its label table and registration), its objects and their
/// names, as a view needs them. Precondition: anatomy.volume holds one.
SceneVolume SceneVolumeOf(const ScenarioAnatomy& anatomy);

/// The tissue the camera draws (see the file comment): the meshes of `anatomy`, or without meshes
/// the surfaces of `volume`'s objects. Throws std::invalid_argument for a volume-only scenario
/// without `volume`.
SceneTissue SceneTissueOf(const Scenario& scenario, const ScenarioAnatomy& anatomy, const SceneVolume* volume,
                          const ViewStyle& style);

/// Renders `camera`, labels the view and, with a volume, builds the voxel map. Takes `volume`
/// (moved into the result). Throws std::runtime_error when EGL/OpenGL fails, and what the
/// renderer, labeller and BuildVoxelMap throw.
ScenarioView PerceiveScenario(const CameraSpec& camera, SceneTissue tissue, std::optional<SceneVolume> volume,
                              const ViewStyle& style = {}, const perception::RegionLabelerConfig& labeling = {});

/// The style the scenario's `view` key asks for: Palette::kRealistic with texture noise 0.04
/// (palette: realistic) or the label table's colours with 0.08, the light's intensity, falloff
/// and sensor noise as given.
ViewStyle ScenarioViewStyle(const Scenario& scenario);

/// All of the above for the camera named `camera_name` (empty: the first), in `style`, on the
/// scenario's files `anatomy` (LoadScenarioAnatomy). Throws ConfigError for an unknown camera or a
/// scenario without cameras.
ScenarioView PerceiveScenario(const Scenario& scenario, const ScenarioAnatomy& anatomy, const std::string& camera_name,
                              const ViewStyle& style, const perception::RegionLabelerConfig& labeling = {});
/// The same in the scenario's own style (ScenarioViewStyle): what `snapshot`, `click` and runs see.
ScenarioView PerceiveScenario(const Scenario& scenario, const ScenarioAnatomy& anatomy, const std::string& camera_name);
/// The same after LoadScenarioAnatomy(scenario), which throws what the loaders throw.
ScenarioView PerceiveScenario(const Scenario& scenario, const std::string& camera_name, const ViewStyle& style,
                              const perception::RegionLabelerConfig& labeling = {});
ScenarioView PerceiveScenario(const Scenario& scenario, const std::string& camera_name);

}  // namespace hapnav::sim
