#include "sim/scenario/scenario_view.h"

#include <array>
#include <map>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "haptics/surface_extraction.h"
#include "haptics/untouchable_field.h"
#include "perception/click_marker.h"
#include "perception/mesh_smoothing.h"
#include "sim/common/name_match.h"
#include "sim/scenario/scenario_files.h"

namespace hapnav::sim {
namespace {

// Colours for tissue whose label the table does not name: distinct hues ≥ 30° apart.
constexpr std::array<std::array<std::uint8_t, 3>, 6> kPalette = {
    {{222, 184, 160}, {255, 220, 40}, {90, 160, 220}, {120, 200, 110}, {200, 40, 40}, {150, 110, 170}}};

constexpr int kViewSmoothingPasses = 60;

Eigen::Vector3f Albedo(const std::array<std::uint8_t, 3>& rgb) {
  return Eigen::Vector3f(rgb[0], rgb[1], rgb[2]) / 255.0f;
}

perception::RenderObject Tissue(haptics::TriangleMesh mesh, const haptics::Pose& X_WO,
                                const std::array<std::uint8_t, 3>& rgb, const std::string& label, std::size_t index,
                                const ViewStyle& style) {
  perception::RenderObject o;
  o.mesh = std::move(mesh);
  o.X_WO = X_WO;
  o.albedo = Albedo(rgb);
  if (style.palette == Palette::kRealistic) {
    if (const std::optional<TissueLook> look = RealisticTissueLook(label)) {
      o.albedo = look->albedo;
      o.material = look->material;
    }
  }
  o.object_id = static_cast<std::uint16_t>(index + 1);
  o.texture_noise = style.texture_noise;
  o.texture_cell_m = style.texture_cell_m;
  return o;
}

}  // namespace

std::optional<TissueLook> RealisticTissueLook(const std::string& label) {
  // Wet tissue: a highlight of k_s 0.15, roughness 0.35 (m = 14).
  const perception::Material wet{0.15f, 0.35f};
  struct Entry {
    const char* name;
    Eigen::Vector3f albedo;
    perception::Material material;
  };
  static const Entry kLooks[] = {
      {"brainstem", Eigen::Vector3f(0.80f, 0.67f, 0.65f), wet},
      {"facial_nerve", Eigen::Vector3f(0.95f, 0.92f, 0.78f), wet},
      {"vestibulocochlear_nerve", Eigen::Vector3f(0.90f, 0.84f, 0.64f), wet},
      {"trigeminal_nerve", Eigen::Vector3f(0.92f, 0.88f, 0.68f), wet},
      {"vessel", Eigen::Vector3f(0.55f, 0.10f, 0.12f), wet},
      {"tumour", Eigen::Vector3f(0.64f, 0.63f, 0.61f), wet},
  };
  for (const Entry& e : kLooks) {
    if (label == e.name) return TissueLook{e.albedo, e.material};
  }
  return std::nullopt;
}

ViewStyle ScenarioViewStyle(const Scenario& s) {
  ViewStyle style;
  if (s.view.realistic) {
    style.palette = Palette::kRealistic;
    style.texture_noise = 0.04f;
  }
  style.light.intensity = static_cast<float>(s.view.light);
  style.light.falloff_reference_m = static_cast<float>(s.view.falloff_m);
  style.light.sensor_noise_levels = static_cast<float>(s.view.sensor_noise_levels);
  style.light.sensor_noise_seed = s.view.noise_seed;
  return style;
}

std::string ScenarioView::ObjectName(int id) const {
  if (!volume || id < 1 || id > static_cast<int>(volume->object_names.size())) return "";
  return volume->object_names[static_cast<std::size_t>(id - 1)];
}

int RegionWinner(const ScenarioView& view, int region_id) {
  if (!view.map) return 0;
  haptics::UntouchableField none;
  const perception::ClickMarker probe(*view.map, none, {});
  return probe.winner(region_id);
}

std::vector<bool> MarkedAtStart(const Scenario& s, const ScenarioView& view, bool apply_clicks) {
  if (!view.map || !view.volume) return {};
  const SceneVolume& v = *view.volume;
  std::vector<bool> marked(v.objects.objects.size() + 1, false);
  // The names as run matches them (sim/common/name_match.h); one that matches no label of the volume
  // (a mesh's, or none: run refuses it) marks nothing here.
  const std::vector<std::string> names = ScenarioLabelNames(s, v.labels, v.objects);
  for (const std::string& name : s.untouchable.labels) {
    const NameMatch match = MatchName(name, names);
    const haptics::LabelInfo* info = match.matched() ? v.labels.FindByName(names[match.index]) : nullptr;
    if (!info) continue;
    for (const haptics::VolumeObject& o : v.objects.objects) {
      if (o.label == info->id) marked[static_cast<std::size_t>(o.id)] = true;
    }
  }
  for (int id : s.untouchable.objects) {
    if (id >= 1 && id < static_cast<int>(marked.size())) marked[static_cast<std::size_t>(id)] = true;
  }
  haptics::UntouchableField none;
  const perception::ClickMarker probe(*view.map, none, {});
  for (const ClickSpec& c : s.untouchable.clicks) {
    if (c.timed || !apply_clicks) continue;
    const int region = view.map->regions.RegionAt(c.u, c.v);
    const int winner = region ? probe.winner(region) : 0;
    if (winner) marked[static_cast<std::size_t>(winner)] = !marked[static_cast<std::size_t>(winner)];
  }
  return marked;
}

std::vector<RegionObjectColumns> RegionObjects(const ScenarioView& view) {
  std::vector<RegionObjectColumns> out;
  if (!view.map) return out;
  haptics::UntouchableField none;
  const perception::ClickMarker probe(*view.map, none, {});
  for (const perception::RegionLink& link : view.map->links) {
    RegionObjectColumns c;
    c.object = probe.winner(link.region_id);
    c.object_name = view.ObjectName(c.object);
    c.support_pixels = link.objects.empty() ? 0 : link.objects.front().pixel_count;
    c.object_pixels = link.object_pixels;
    c.empty_space_pixels = link.empty_space_pixels;
    out.push_back(c);
  }
  return out;
}

SceneVolume SceneVolumeOf(const ScenarioAnatomy& anatomy) {
  return SceneVolume{anatomy.volume->volume, anatomy.volume->labels, anatomy.objects, anatomy.object_names};
}

SceneTissue SceneTissueOf(const Scenario& s, const ScenarioAnatomy& anatomy, const SceneVolume* volume,
                          const ViewStyle& style) {
  SceneTissue t;
  auto colour = [&](const std::string& label, haptics::Label value, std::size_t index) {
    const haptics::LabelInfo* info = nullptr;
    if (volume && value) info = volume->labels.Find(value);
    if (volume && !value) {  // a mesh's label: its colour from the label table's name it matches
      std::vector<std::string> table;
      for (const haptics::LabelInfo& l : volume->labels.entries()) table.push_back(l.name);
      const NameMatch match = MatchName(label, table);
      if (match.matched()) info = volume->labels.FindByName(table[match.index]);
    }
    return info ? info->rgb : kPalette[index % kPalette.size()];
  };
  if (!s.meshes.empty()) {
    for (std::size_t i = 0; i < s.meshes.size(); ++i) {
      const AnatomyMeshSpec& m = s.meshes[i];
      const std::size_t index = t.objects.size();
      t.objects.push_back(
          Tissue(anatomy.meshes[i].mesh, haptics::Pose::Identity(), colour(m.label, 0, index), m.label, index, style));
      t.names.push_back(m.label);
    }
    return t;
  }
  if (!volume) throw std::invalid_argument("SceneTissueOf: " + s.file.string() + ": no meshes and no volume given");
  for (const haptics::VolumeObject& o : volume->objects.objects) {
    const std::size_t index = t.objects.size();
    // The surface comes in world coordinates (the volume's X_WV applied).
    const haptics::LabelInfo* info = volume->labels.Find(o.label);
    // Drawn smoothed (perception/mesh_smoothing.h): the voxel surface's terraces would shade as
    // stripes that the CIELAB edge rule separates. 60 passes damp features several voxels long.
    t.objects.push_back(
        Tissue(perception::TaubinSmooth(haptics::ExtractObjectSurface(volume->volume, volume->objects, o.id),
                                        kViewSmoothingPasses),
               haptics::Pose::Identity(), colour("", o.label, index), info ? info->name : "", index, style));
    t.names.push_back(volume->object_names[index]);
  }
  return t;
}

ScenarioView PerceiveScenario(const CameraSpec& camera, SceneTissue tissue, std::optional<SceneVolume> volume,
                              const ViewStyle& style, const perception::RegionLabelerConfig& labeling) {
  ScenarioView out;
  out.camera = camera;
  out.tissue = std::move(tissue);
  out.volume = std::move(volume);
  const perception::CameraIntrinsics& k = camera.camera.intrinsics;
  perception::OffscreenRenderer renderer(k.width, k.height);
  renderer.SetObjects(out.tissue.objects);
  out.view = renderer.Render(camera.camera, style.light);
  perception::RegionLabeler labeler(labeling);
  out.regions = labeler.Label(out.view.colour, out.view.depth);
  if (out.volume) {
    out.map =
        perception::BuildVoxelMap(out.regions, out.view.depth, camera.camera, out.volume->volume, out.volume->objects);
  }
  return out;
}

ScenarioView PerceiveScenario(const Scenario& s, const ScenarioAnatomy& anatomy, const std::string& camera_name,
                              const ViewStyle& style, const perception::RegionLabelerConfig& labeling) {
  const CameraSpec& camera = FindCamera(s, camera_name);
  std::optional<SceneVolume> volume;
  if (anatomy.volume) volume = SceneVolumeOf(anatomy);
  SceneTissue tissue = SceneTissueOf(s, anatomy, volume ? &*volume : nullptr, style);
  return PerceiveScenario(camera, std::move(tissue), std::move(volume), style, labeling);
}

ScenarioView PerceiveScenario(const Scenario& s, const ScenarioAnatomy& anatomy, const std::string& camera_name) {
  return PerceiveScenario(s, anatomy, camera_name, ScenarioViewStyle(s));
}

ScenarioView PerceiveScenario(const Scenario& s, const std::string& camera_name, const ViewStyle& style,
                              const perception::RegionLabelerConfig& labeling) {
  FindCamera(s, camera_name);  // an unknown camera is refused before any file is loaded
  return PerceiveScenario(s, LoadScenarioAnatomy(s), camera_name, style, labeling);
}

ScenarioView PerceiveScenario(const Scenario& s, const std::string& camera_name) {
  return PerceiveScenario(s, camera_name, ScenarioViewStyle(s));
}

}  // namespace hapnav::sim
