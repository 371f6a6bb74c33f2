#include "sim/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>
#include <sstream>

#include "sim/common/input_file.h"
#include "sim/common/memory_budget.h"
#include "sim/scenario/run_timing.h"
#include "sim/scenario/scenario_limits.h"

namespace hapnav::sim {
namespace fs = std::filesystem;
using haptics::Vec3;

namespace {

// A file the scenario names: relative to the scenario's folder, and a regular file (a FIFO, a
// directory or a link loop is refused here, before any loader opens it).
fs::path ResolveFile(const YamlMap& map, const std::string& key, const fs::path& base) {
  const fs::path p = base / map.String(key);
  if (const auto problem = InputFileProblem(p)) {
    map.Fail(key, (*problem == "no such file" ? std::string("file not found") : *problem) + ": " + p.string());
  }
  return p;
}

double Positive(const YamlMap& m, const std::string& key, double fallback) {
  const double v = m.Number(key, fallback);
  if (!(v > 0.0)) m.Fail(key, "must be > 0");
  return v;
}

double NonNegative(const YamlMap& m, const std::string& key, double fallback) {
  const double v = m.Number(key, fallback);
  if (v < 0.0) m.Fail(key, "must be >= 0");
  return v;
}

void ReadRobot(const YamlMap& m, const fs::path& base, RobotSpec* robot) {
  robot->urdf = ResolveFile(m, "urdf", base);
  robot->urdf_at = m.Place("urdf");
  robot->tool_link = m.String("tool_link");
  robot->tool_link_at = m.Place("tool_link");
  for (const std::string& p : m.Strings("package_path")) robot->package_path.push_back(base / p);
  if (m.Has("base")) robot->X_WB = ReadPose(m.Map("base"));
  if (m.Has("tool_frame")) robot->X_LT = ReadPose(m.Map("tool_frame"));
  m.Finish();
}

void ReadTool(const YamlMap& m, haptics::ToolShape* tool) {
  const std::string shape = m.String("shape", "cylinder");
  if (shape == "cylinder") {
    tool->kind = haptics::ToolShapeKind::kCylinder;
  } else if (shape == "capsule") {
    tool->kind = haptics::ToolShapeKind::kCapsule;
  } else {
    m.Fail("shape", "unknown tool shape '" + shape + "' (cylinder, capsule)");
  }
  tool->radius_m = m.Number("radius", tool->radius_m);
  if (!(tool->radius_m >= kMinToolRadiusM && tool->radius_m <= kMaxToolRadiusM)) {
    m.Fail("radius",
           fmt::format("must lie in [{:g}, {:g}] m, from a microsurgical needle to past the largest laparoscopic "
                       "instrument; got {:g}",
                       kMinToolRadiusM, kMaxToolRadiusM, tool->radius_m));
  }
  tool->length_m = m.Number("length", tool->length_m);
  if (!(tool->length_m >= kMinToolLengthM && tool->length_m <= kMaxToolLengthM)) {
    m.Fail("length",
           fmt::format("must lie in [{:g}, {:g}] m, from a tip to past the longest laparoscopic shaft; got {:g}",
                       kMinToolLengthM, kMaxToolLengthM, tool->length_m));
  }
  if (tool->kind == haptics::ToolShapeKind::kCapsule && tool->length_m < 2 * tool->radius_m) {
    m.Fail("length", "a capsule must be at least twice as long as its radius");
  }
  m.Finish();
}

void ReadAnatomy(const YamlMap& m, const fs::path& base, Scenario* s) {
  for (const YamlMap& mesh : m.Maps("meshes")) {
    AnatomyMeshSpec spec;
    spec.file = ResolveFile(mesh, "file", base);
    spec.file_at = mesh.Place("file");
    spec.label = mesh.String("label");
    for (std::size_t j = 0; j < s->meshes.size(); ++j) {
      if (s->meshes[j].label == spec.label) {
        mesh.Fail("label", "'" + spec.label + "' is already the label of meshes[" + std::to_string(j) +
                               "]: each mesh is a tissue of its own and needs a label of its own");
      }
    }
    spec.scale = Positive(mesh, "scale", 1.0);
    spec.voxel_m = Positive(mesh, "voxel", spec.voxel_m);
    spec.voxel_at = mesh.Place(mesh.Has("voxel") ? "voxel" : "file");
    mesh.Finish();
    s->meshes.push_back(spec);
  }
  if (m.Has("volume")) {
    const YamlMap v = m.Map("volume");
    s->volume.file = ResolveFile(v, "file", base);
    s->volume.file_at = v.Place("file");
    if (v.Has("label_table")) {
      s->volume.label_table = ResolveFile(v, "label_table", base);
      s->volume.label_table_at = v.Place("label_table");
    }
    if (v.Has("registration")) s->volume.X_WV = ReadPose(v.Map("registration"));
    v.Finish();
  }
  if (s->meshes.empty() && s->volume.file.empty()) m.Fail("", "needs meshes, a volume, or both");
  m.Finish();
}

void ReadTissueMotion(const YamlMap& m, TissueMotionSpec* motion) {
  const std::string kind = m.String("kind", "none");
  motion->kind = kind == "pulsation" ? TissueMotionKind::kPulsation : TissueMotionKind::kNone;
  if (kind != "none" && kind != "pulsation") {
    m.Fail("kind", "unknown tissue motion '" + kind + "' (none, pulsation)");
  }
  motion->labels = m.Strings("labels");
  motion->label_at = m.ItemPlaces("labels");
  motion->direction = m.Vector3("direction", motion->direction);
  if (motion->direction.norm() == 0.0) m.Fail("direction", "must be a non-zero direction");
  motion->direction.normalize();
  motion->amplitude_m = NonNegative(m, "amplitude", 0.0);
  motion->frequency_hz = Positive(m, "frequency", 1.0);
  m.Finish();
}

// haptics.mapping: linear and saturating take a stiffness (and a max_force), a table its points
// and nothing else (a stiffness beside a table would be ignored: refused). Ranges:
// sim/scenario/scenario_limits.h.
void ReadMapping(const YamlMap& g, haptics::MappingFunction* mapping) {
  const std::string kind = g.String("kind", "linear");
  const double k_max = MaxMappingStiffness_N_per_m();
  const double f_max = MaxSatelliteForce_N();
  const std::string k_range = fmt::format("(0, {:g}] N/m, the stiffest simulated master device's limit", k_max);
  const std::string f_range = fmt::format("(0, {:g}] N, the strongest simulated master device's peak force", f_max);
  auto stiffness = [&] {
    const double k = g.Number("stiffness", haptics::MappingFunction::kPaperStiffness_N_per_m);
    if (!(k > 0.0 && k <= k_max)) g.Fail("stiffness", fmt::format("must lie in {}; got {:g}", k_range, k));
    return k;
  };
  if (kind == "linear") {
    *mapping = haptics::MappingFunction::Linear(stiffness());
  } else if (kind == "saturating") {
    const double k = stiffness();
    const double f = g.Number("max_force", 1.0);
    if (!(f > 0.0 && f <= f_max)) g.Fail("max_force", fmt::format("must lie in {}; got {:g}", f_range, f));
    *mapping = haptics::MappingFunction::SaturatingLinear(k, f);
  } else if (kind == "table") {
    for (const char* key : {"stiffness", "max_force"}) {
      if (g.Has(key)) {
        g.Fail(key, std::string("a table mapping takes its forces from `points` only; this ") + key +
                        " would be ignored: remove it, or use kind linear or saturating");
      }
    }
    const std::vector<std::pair<double, double>> points = g.Pairs("points");
    const std::vector<InputPlace> at = g.ItemPlaces("points");
    std::pair<double, double> previous{0.0, 0.0};
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto [x, f] = points[i];
      if (f > f_max) {
        throw ConfigError(at[i], fmt::format("force {:g} N must lie in [0, {:g}] N, the strongest simulated master "
                                             "device's peak force",
                                             f, f_max));
      }
      // The slope from the previous point ((0, 0) before the first): what a device must render.
      const double dx = x - previous.first, df = f - previous.second;
      if (dx > 0.0 && df > k_max * dx) {
        throw ConfigError(at[i], fmt::format("the slope from ({:g}, {:g}) to ({:g}, {:g}) is {:.3g} N/m; it must be at "
                                             "most {:g} N/m, the stiffest simulated master device's limit",
                                             previous.first, previous.second, x, f, df / dx, k_max));
      }
      previous = points[i];
    }
    try {
      *mapping = haptics::MappingFunction::Table(points);
    } catch (const std::invalid_argument& e) {
      g.Fail("points", e.what());
    }
  } else {
    g.Fail("kind", "unknown mapping '" + kind + "' (linear, saturating, table)");
  }
  g.Finish();
}

// More passes than this blur a 0.25 mm nerve's field into a different shape.

void ReadHaptics(const YamlMap& m, Scenario* s) {
  haptics::HapticsConfig& h = s->haptics;
  const std::string layout = m.String("layout", "cube26");
  const auto kind = haptics::ParseLayoutKind(layout);
  if (!kind) m.Fail("layout", "unknown layout '" + layout + "' (cube26, rings, fibonacci, surface, tip)");
  h.layout.kind = *kind;
  if (m.Has("satellites")) {
    if (*kind != haptics::LayoutKind::kFibonacci && *kind != haptics::LayoutKind::kSurface) {
      m.Fail("satellites", "only the fibonacci and surface layouts take a number of satellites");
    }
    h.layout.count = m.Integer("satellites");
    if (h.layout.count < 1) m.Fail("satellites", "must be >= 1");
  }
  h.layout.rings = m.Integer("rings", h.layout.rings);
  h.layout.per_ring = m.Integer("per_ring", h.layout.per_ring);
  if (h.layout.rings < 1) m.Fail("rings", "must be >= 1");
  if (h.layout.per_ring < 1) m.Fail("per_ring", "must be >= 1");
  h.layout.aura_m = NonNegative(m, "aura", h.layout.aura_m);
  h.margin_m = NonNegative(m, "margin", h.margin_m);
  s->field_smoothing_passes = m.Integer("field_smoothing", s->field_smoothing_passes);
  if (s->field_smoothing_passes < 0 || s->field_smoothing_passes > haptics::kMaxFieldSmoothingPasses) {
    m.Fail("field_smoothing", "must lie in [0, " + std::to_string(haptics::kMaxFieldSmoothingPasses) + "] passes");
  }
  s->pointshell_spacing_m = NonNegative(m, "pointshell_spacing", 0.0);
  if (s->pointshell_spacing_m > 0.0) {
    const double points =
        std::ceil(haptics::AuraProfile(s->tool, 0.0).area() / (s->pointshell_spacing_m * s->pointshell_spacing_m));
    if (!(points <= haptics::kMaxPointShellPoints)) {
      m.Fail("pointshell_spacing",
             "gives " + std::to_string(static_cast<long long>(points)) + " points on this tool, more than the " +
                 std::to_string(haptics::kMaxPointShellPoints) + " hapnav accepts; use a coarser spacing");
    }
  }
  if (m.Has("mapping")) ReadMapping(m.Map("mapping"), &h.mapping);
  for (const std::string& name : m.Strings("models")) {
    const auto model = haptics::ParseForceModelKind(name);
    if (!model) m.Fail("models", "unknown force model '" + name + "' (" + haptics::ForceModelNames() + ")");
    s->models.push_back(*model);
  }
  // The satellites, counted before a layout is made: each force model keeps per-satellite state.
  const double satellites = LayoutSatelliteCount(h.layout);
  const double models =
      s->models.empty() ? static_cast<double>(haptics::AllForceModels().size()) : static_cast<double>(s->models.size());
  if (const auto over =
          OverMemoryBudget(SatelliteBytes(satellites, models),
                           fmt::format("{:.0f} satellites for {:.0f} force models", satellites, models))) {
    const bool counted =
        h.layout.kind == haptics::LayoutKind::kFibonacci || h.layout.kind == haptics::LayoutKind::kSurface;
    m.Fail(counted                                        ? "satellites"
           : h.layout.kind == haptics::LayoutKind::kRings ? (m.Has("per_ring") ? "per_ring" : "rings")
                                                          : (m.Has("models") ? "models" : "layout"),
           *over);
  }
  m.Finish();
}

// The slave world's fixed rate (SlaveWorld::kStepS = 1 ms): the only run.rate accepted.
constexpr double kWorldRateHz = 1000.0;

// Largest image side a camera may have (the renderer's limit).
constexpr int kMaxImageSide = 16384;

CameraSpec ReadCamera(const YamlMap& m) {
  CameraSpec c;
  c.name = m.String("name");
  perception::CameraIntrinsics& k = c.camera.intrinsics;
  const int width = m.Integer("width", 640);
  const int height = m.Integer("height", 480);
  if (width < 1 || width > kMaxImageSide) m.Fail("width", "must lie in [1, 16384] pixels");
  if (height < 1 || height > kMaxImageSide) m.Fail("height", "must lie in [1, 16384] pixels");
  // A view of the camera (snapshot, click, the clicks of a run) holds colour, depth, labels, the
  // 2D-3D voxel map and the images written from them: 32 bytes a pixel (measured: `hapnav
  // snapshot` of a 4096 x 4096 view peaks at 631 MB resident, ~31 bytes a pixel above the world).
  if (const auto over = OverMemoryBudget(DecodedImageBytes(width, height, 16),
                                         fmt::format("a view of {} x {} pixels", width, height))) {
    m.Fail("width", *over);
  }
  const bool fov = m.Has("fov_y");
  const bool focal = m.Has("fx") || m.Has("fy");
  if (fov == focal) m.Fail(fov ? "fov_y" : "", "give either fov_y or fx and fy (pixels), not both or neither");
  if (fov) {
    const double fov_y = m.Number("fov_y");
    if (!(fov_y > 0.0 && fov_y < 3.141592653589793)) m.Fail("fov_y", "must lie in (0, pi) rad");
    k = perception::IntrinsicsFromFieldOfView(width, height, fov_y);
    if (m.Has("cx") || m.Has("cy")) m.Fail(m.Has("cx") ? "cx" : "cy", "fov_y puts the principal point at the centre");
  } else {
    k.width = width;
    k.height = height;
    if (!m.Has("fx") || !m.Has("fy")) m.Fail(m.Has("fx") ? "fx" : "fy", "give both fx and fy (pixels)");
    k.fx = Positive(m, "fx", 0.0);
    k.fy = Positive(m, "fy", 0.0);
    k.cx = m.Number("cx", 0.5 * (width - 1));
    k.cy = m.Number("cy", 0.5 * (height - 1));
  }
  const bool pose = m.Has("pose");
  if (pose == m.Has("look_at")) m.Fail(pose ? "pose" : "", "give either pose {xyz, rpy} or look_at {eye, target, up}");
  if (pose) {
    c.camera.X_WC = ReadPose(m.Map("pose"));
  } else {
    const YamlMap l = m.Map("look_at");
    const Vec3 eye = l.Vector3("eye");
    const Vec3 target = l.Vector3("target");
    const Vec3 up = l.Vector3("up", Vec3::UnitZ());
    l.Finish();
    try {
      c.camera.X_WC = perception::LookAt(eye, target, up);
    } catch (const std::invalid_argument& e) {
      l.Fail("", e.what());
    }
  }
  c.camera.near_m = Positive(m, "near", 0.01);
  c.camera.far_m = Positive(m, "far", 1.0);
  if (!(c.camera.far_m > c.camera.near_m)) m.Fail("far", "must be greater than near");
  m.Finish();
  return c;
}

// untouchable.camera and untouchable.clicks; the camera must be one of s->cameras.
void ReadClicks(const YamlMap& m, Scenario* s, std::vector<YamlMap>* timed) {
  UntouchableSpec& u = s->untouchable;
  if (m.Has("clicks") && !m.Has("camera")) m.Fail("clicks", "needs untouchable.camera, the view they are made on");
  if (!m.Has("camera")) return;
  u.camera = m.String("camera");
  const CameraSpec* camera = nullptr;
  std::string names;
  for (const CameraSpec& c : s->cameras) {
    if (c.name == u.camera) camera = &c;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  if (!camera) {
    m.Fail("camera", "no camera named '" + u.camera + "' (cameras: " + (names.empty() ? "none" : names) + ")");
  }
  if (s->volume.file.empty()) {
    m.Fail("camera", "clicks need world.anatomy.volume: the 2D-3D map links regions to its objects");
  }
  const perception::CameraIntrinsics& k = camera->camera.intrinsics;
  for (const YamlMap& c : m.MapsOrPairs("clicks", "at")) {
    ClickSpec click;
    std::tie(click.u, click.v) = c.IntegerPair("at");
    if (click.u < 0 || click.u >= k.width || click.v < 0 || click.v >= k.height) {
      c.Fail("at", "pixel (" + std::to_string(click.u) + ", " + std::to_string(click.v) + ") lies outside the " +
                       std::to_string(k.width) + "x" + std::to_string(k.height) + " image of camera '" + u.camera +
                       "'");
    }
    if (c.Has("t")) {
      click.timed = true;
      click.t_s = c.Number("t");
      click.tick = std::lround(click.t_s / kTickS);
      if (click.tick < 1) {
        c.Fail(
            "t",
            "rounds to tick 0: a timed click needs t >= 0.0005 s (tick 1 is at 1 ms); a click before the run has no t");
      }
      timed->push_back(c);
    }
    click.where = c.Location();
    c.Finish();
    u.clicks.push_back(click);
  }
  if (u.clicks.empty()) m.Fail("camera", "names a camera but no clicks are given");
}

// Ranges (sim/scenario/scenario_limits.h): the tip moves at most the tool's radius per tick, and the
// trajectory ends within kMaxRunDurationS; waypoint times start at 0 or later and increase.
void ReadTrajectory(const YamlMap& m, const haptics::ToolShape& tool, TrajectorySpec* t) {
  t->at = m.Place("");
  const std::string kind = m.String("kind", "approach");
  t->kind = kind == "waypoints" ? TrajectoryKind::kWaypoints : TrajectoryKind::kApproach;
  t->tool_axis_W = m.Vector3("tool_axis", t->tool_axis_W);
  if (t->tool_axis_W.norm() == 0.0) m.Fail("tool_axis", "must be a non-zero direction");
  t->tool_axis_W.normalize();
  const double v_max = MaxToolSpeed_m_per_s(tool);
  const std::string why_fast = fmt::format(
      "the tool (radius {:g} mm) would move more than its radius in one {:g} ms "
      "tick and could pass through tissue thinner than itself unseen",
      tool.radius_m * 1e3, kTickS * 1e3);
  if (kind == "approach") {
    t->points_W = {m.Vector3("from"), m.Vector3("to")};
    t->point_at = {m.Place("from"), m.Place("to")};
    const double length = (t->points_W[0] - t->points_W[1]).norm();
    if (length == 0.0) m.Fail("to", "must differ from 'from'");
    t->speed_m_per_s = m.Number("speed", t->speed_m_per_s);
    const double v_min = length / kMaxRunDurationS;
    if (!(t->speed_m_per_s >= v_min && t->speed_m_per_s <= v_max)) {
      m.Fail("speed", fmt::format("must lie in [{:.3g}, {:g}] m/s, got {:g}: at least the {:g} mm from `from` to "
                                  "`to` in {:g} s (the longest run), at most {:g} m/s, else {}",
                                  v_min, v_max, t->speed_m_per_s, length * 1e3, kMaxRunDurationS, v_max, why_fast));
    }
  } else if (kind == "waypoints") {
    for (const YamlMap& w : m.Maps("points")) {
      const double time = w.Number("t");
      const Vec3 tip = w.Vector3("tip");
      w.Finish();
      if (t->times_s.empty() && !(time >= 0.0))
        w.Fail("t", fmt::format("must be >= 0 s (the run starts at 0), got {:g}", time));
      if (!t->times_s.empty() && !(time > t->times_s.back())) {
        w.Fail("t", fmt::format("times must increase: {:g} s follows {:g} s", time, t->times_s.back()));
      }
      if (time > kMaxRunDurationS) {
        w.Fail("t", fmt::format("must be at most {:g} s (the longest run), got {:g}", kMaxRunDurationS, time));
      }
      if (!t->times_s.empty()) {
        const double v = (tip - t->points_W.back()).norm() / (time - t->times_s.back());
        if (v > v_max) {
          w.Fail("t",
                 fmt::format("the tip would move at {:.3g} m/s from the previous waypoint; at most {:g} m/s, else {}",
                             v, v_max, why_fast));
        }
      }
      t->times_s.push_back(time);
      t->points_W.push_back(tip);
      t->point_at.push_back(w.Place("tip"));
    }
    if (t->points_W.size() < 2) m.Fail("points", "needs at least 2 waypoints");
  } else {
    m.Fail("kind", "unknown trajectory '" + kind + "' (approach, waypoints)");
  }
  m.Finish();
}

void ReadView(const YamlMap& m, ViewSpec* v) {
  const std::string palette = m.String("palette", "labels");
  if (palette != "labels" && palette != "realistic") {
    m.Fail("palette", "unknown palette '" + palette + "' (labels, realistic)");
  }
  v->realistic = palette == "realistic";
  v->light = m.Number("light", v->light);
  if (!(v->light >= 0.0 && v->light <= 4.0)) m.Fail("light", fmt::format("must lie in [0, 4], got {:g}", v->light));
  v->falloff_m = m.Number("falloff", v->falloff_m);
  if (!(v->falloff_m >= 0.0 && v->falloff_m <= 1.0)) {
    m.Fail("falloff", fmt::format("must lie in [0, 1] m (0 = no falloff), got {:g}", v->falloff_m));
  }
  v->sensor_noise_levels = m.Number("sensor_noise", v->sensor_noise_levels);
  if (!(v->sensor_noise_levels >= 0.0 && v->sensor_noise_levels <= 64.0)) {
    m.Fail("sensor_noise", fmt::format("must lie in [0, 64] levels, got {:g}", v->sensor_noise_levels));
  }
  const int seed = m.Integer("noise_seed", 1);
  if (seed < 0) m.Fail("noise_seed", "must be >= 0");
  v->noise_seed = static_cast<unsigned>(seed);
  m.Finish();
}

}  // namespace

haptics::Pose ReadPose(const YamlMap& map) {
  const Vec3 xyz = map.Vector3("xyz", Vec3::Zero());
  const Vec3 rpy = map.Vector3("rpy", Vec3::Zero());
  map.Finish();
  haptics::Pose X = haptics::Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

const CameraSpec& FindCamera(const Scenario& s, const std::string& name) {
  std::string names;
  for (const CameraSpec& c : s.cameras) {
    if (name.empty() || c.name == name) return c;
    names += (names.empty() ? "" : ", ") + c.name;
  }
  const InputPlace at{s.file, 0, 0, "cameras"};
  if (s.cameras.empty()) throw ConfigError(at, "the scenario has no camera");
  throw ConfigError(at, "no camera named '" + name + "' (cameras: " + names + ")");
}

Scenario LoadScenario(const fs::path& file) {
  const YamlMap root = YamlMap::LoadFile(file);
  const fs::path base = file.parent_path();
  Scenario s;
  s.file = file;
  const YamlMap world = root.Map("world");
  ReadRobot(world.Map("robot"), base, &s.robot);
  if (world.Has("tool")) ReadTool(world.Map("tool"), &s.tool);
  s.haptics.tool = s.tool;
  ReadAnatomy(world.Map("anatomy"), base, &s);
  if (world.Has("tissue_motion")) ReadTissueMotion(world.Map("tissue_motion"), &s.tissue_motion);
  world.Finish();

  for (const YamlMap& c : root.Maps("cameras")) {
    s.cameras.push_back(ReadCamera(c));
    for (std::size_t i = 0; i + 1 < s.cameras.size(); ++i) {
      if (s.cameras[i].name == s.cameras.back().name)
        c.Fail("name", "a camera named '" + s.cameras[i].name + "' comes earlier");
    }
  }

  if (root.Has("view")) ReadView(root.Map("view"), &s.view);

  const YamlMap untouchable = root.Map("untouchable");
  s.untouchable.labels = untouchable.Strings("labels");
  s.untouchable.label_at = untouchable.ItemPlaces("labels");
  s.untouchable.objects = untouchable.Integers("objects");
  s.untouchable.objects_at = untouchable.Place("objects");
  std::vector<YamlMap> timed_clicks;
  ReadClicks(untouchable, &s, &timed_clicks);
  if (s.untouchable.labels.empty() && s.untouchable.objects.empty() && s.untouchable.clicks.empty()) {
    untouchable.Fail("", "name at least one label, object or click");
  }
  untouchable.Finish();

  if (root.Has("haptics")) ReadHaptics(root.Map("haptics"), &s);
  s.haptics.tool = s.tool;
  ReadTrajectory(root.Map("trajectory"), s.tool, &s.trajectory);
  s.duration_at = s.trajectory.at;
  if (root.Has("run")) {
    const YamlMap run = root.Map("run");
    if (run.Has("duration")) s.duration_at = run.Place("duration");
    s.duration_s = run.Number("duration", 0.0);
    if (s.duration_s != 0.0 && !(s.duration_s >= kTickS && s.duration_s <= kMaxRunDurationS)) {
      run.Fail("duration", fmt::format("must be 0 (until the trajectory ends) or lie in [{:g}, {:g}] s (one tick to "
                                       "the longest run), got {:g}",
                                       kTickS, kMaxRunDurationS, s.duration_s));
    }
    const int seed = run.Integer("seed", 1);
    if (seed < 0) run.Fail("seed", "must be >= 0");
    s.seed = static_cast<unsigned>(seed);
    // Following and settling (sim/scenario/scenario_limits.h).
    s.tracking_tolerance_m = run.Number("tracking_tolerance", s.tracking_tolerance_m);
    if (!(s.tracking_tolerance_m >= kMinTrackingToleranceM && s.tracking_tolerance_m <= kMaxTrackingToleranceM)) {
      run.Fail("tracking_tolerance",
               fmt::format("must lie in [{:g}, {:g}] m (1 µm, how still the arm holds at rest, to 10 mm, the size of "
                           "the anatomy), got {:g}",
                           kMinTrackingToleranceM, kMaxTrackingToleranceM, s.tracking_tolerance_m));
    }
    s.settle_tolerance_m = run.Number("settle_tolerance", s.settle_tolerance_m);
    if (!(s.settle_tolerance_m >= kMinTrackingToleranceM && s.settle_tolerance_m <= s.tracking_tolerance_m)) {
      run.Fail("settle_tolerance", fmt::format("must lie in [{:g}, {:g}] m (1 µm to run.tracking_tolerance), got {:g}",
                                               kMinTrackingToleranceM, s.tracking_tolerance_m, s.settle_tolerance_m));
    }
    s.max_hold_s = run.Number("max_hold", s.max_hold_s);
    if (!(s.max_hold_s >= 0.0 && s.max_hold_s <= kMaxHoldS)) {
      run.Fail("max_hold", fmt::format("must lie in [0, {:g}] s (300 time constants of the joint loops), got {:g}",
                                       kMaxHoldS, s.max_hold_s));
    }
    const double rate_hz = run.Number("rate", kWorldRateHz);
    if (rate_hz != kWorldRateHz) {
      run.Fail("rate", fmt::format("must be 1000 Hz, got {:g}: the slave world steps at a fixed 1 ms (the key may "
                                   "be left out)",
                                   rate_hz));
    }
    run.Finish();
  }
  // A timed click must fall within the run, however soon the arm settles (RunLengthOf).
  {
    const long ticks = RunLengthOf(s).shortest;
    for (std::size_t i = 0, j = 0; i < s.untouchable.clicks.size(); ++i) {
      const ClickSpec& c = s.untouchable.clicks[i];
      if (!c.timed) continue;
      if (c.tick > ticks) {
        timed_clicks[j].Fail("t", fmt::format("the run may end at {:g} s (run.duration, or at the soonest the "
                                              "trajectory's end, and no sooner than the {:g} s settle window)",
                                              static_cast<double>(ticks) * kTickS, kSettleWindowS));
      }
      ++j;
    }
  }
  // The output directory is relative to the working directory, like a command-line --out.
  s.output_dir = fs::path("out") / file.stem();
  if (root.Has("output")) {
    const YamlMap out = root.Map("output");
    s.output_dir = out.String("dir", s.output_dir.string());
    // What the run would refuse when it creates the folder: a file (or a link to one) in its place
    // or in the place of a folder above it.
    for (fs::path p = s.output_dir; !p.empty(); p = p.parent_path()) {
      std::error_code ec;
      if (!fs::exists(p, ec)) {
        if (p == p.parent_path()) break;
        continue;
      }
      if (!fs::is_directory(p, ec)) out.Fail("dir", "'" + p.string() + "' exists and is not a directory");
      break;
    }
    s.plots = out.Boolean("plots", true);
    out.Finish();
  }
  root.Finish();
  return s;
}

}  // namespace hapnav::sim
