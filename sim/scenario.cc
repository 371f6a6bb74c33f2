#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>
#include <sstream>

namespace hapnav::sim {
namespace fs = std::filesystem;
using haptics::Vec3;

namespace {

fs::path ResolveFile(const YamlMap& map, const std::string& key, const fs::path& base) {
  const fs::path p = base / map.String(key);
  if (!fs::is_regular_file(p)) map.Fail(key, "file not found: " + p.string());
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
  robot->tool_link = m.String("tool_link");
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
  tool->radius_m = Positive(m, "radius", tool->radius_m);
  tool->length_m = Positive(m, "length", tool->length_m);
  if (tool->kind == haptics::ToolShapeKind::kCapsule && tool->length_m < 2 * tool->radius_m) {
    m.Fail("length", "a capsule must be at least twice as long as its radius");
  }
  m.Finish();
}

void ReadAnatomy(const YamlMap& m, const fs::path& base, Scenario* s) {
  for (const YamlMap& mesh : m.Maps("meshes")) {
    AnatomyMeshSpec spec;
    spec.file = ResolveFile(mesh, "file", base);
    spec.label = mesh.String("label");
    spec.scale = Positive(mesh, "scale", 1.0);
    spec.voxel_m = Positive(mesh, "voxel", spec.voxel_m);
    mesh.Finish();
    s->meshes.push_back(spec);
  }
  if (m.Has("volume")) {
    const YamlMap v = m.Map("volume");
    s->volume.file = ResolveFile(v, "file", base);
    if (v.Has("label_table")) s->volume.label_table = ResolveFile(v, "label_table", base);
    if (v.Has("registration")) s->volume.X_WV = ReadPose(v.Map("registration"));
    v.Finish();
  }
  if (s->meshes.empty() && s->volume.file.empty()) m.Fail("", "needs meshes, a volume, or both");
  m.Finish();
}

void ReadTissueMotion(const YamlMap& m, TissueMotionSpec* motion) {
  motion->kind = m.String("kind", "none");
  if (motion->kind != "none" && motion->kind != "pulsation") {
    m.Fail("kind", "unknown tissue motion '" + motion->kind + "' (none, pulsation)");
  }
  motion->labels = m.Strings("labels");
  motion->direction = m.Vector3("direction", motion->direction);
  if (motion->direction.norm() == 0.0) m.Fail("direction", "must be a non-zero direction");
  motion->direction.normalize();
  motion->amplitude_m = NonNegative(m, "amplitude", 0.0);
  motion->frequency_hz = Positive(m, "frequency", 1.0);
  m.Finish();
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
  if (m.Has("mapping")) {
    const YamlMap g = m.Map("mapping");
    const std::string mk = g.String("kind", "linear");
    const double k = Positive(g, "stiffness", haptics::MappingFunction::kPaperStiffness_N_per_m);
    try {
      if (mk == "linear") {
        h.mapping = haptics::MappingFunction::Linear(k);
      } else if (mk == "saturating") {
        h.mapping = haptics::MappingFunction::SaturatingLinear(k, Positive(g, "max_force", 1.0));
      } else if (mk == "table") {
        h.mapping = haptics::MappingFunction::Table(g.Pairs("points"));
      } else {
        g.Fail("kind", "unknown mapping '" + mk + "' (linear, saturating, table)");
      }
    } catch (const std::invalid_argument& e) {
      g.Fail("", e.what());
    }
    g.Finish();
  }
  for (const std::string& name : m.Strings("models")) {
    const auto model = haptics::ParseForceModelKind(name);
    if (!model) m.Fail("models", "unknown force model '" + name + "' (" + haptics::ForceModelNames() + ")");
    s->models.push_back(*model);
  }
  m.Finish();
}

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
                       std::to_string(k.width) + "x" + std::to_string(k.height) + " image of camera '" + u.camera + "'");
    }
    if (c.Has("t")) {
      click.timed = true;
      click.t_s = c.Number("t");
      click.tick = std::lround(click.t_s / 1e-3);
      if (click.tick < 1) {
        c.Fail("t", "rounds to tick 0: a timed click needs t >= 0.0005 s (tick 1 is at 1 ms); a click before the run has no t");
      }
      timed->push_back(c);
    }
    click.where = c.Location();
    c.Finish();
    u.clicks.push_back(click);
  }
  if (u.clicks.empty()) m.Fail("camera", "names a camera but no clicks are given");
}

void ReadTrajectory(const YamlMap& m, TrajectorySpec* t) {
  t->kind = m.String("kind", "approach");
  t->tool_axis_W = m.Vector3("tool_axis", t->tool_axis_W);
  if (t->tool_axis_W.norm() == 0.0) m.Fail("tool_axis", "must be a non-zero direction");
  t->tool_axis_W.normalize();
  if (t->kind == "approach") {
    t->points_W = {m.Vector3("from"), m.Vector3("to")};
    if ((t->points_W[0] - t->points_W[1]).norm() == 0.0) m.Fail("to", "must differ from 'from'");
    t->speed_m_per_s = Positive(m, "speed", t->speed_m_per_s);
  } else if (t->kind == "waypoints") {
    for (const YamlMap& w : m.Maps("points")) {
      t->times_s.push_back(w.Number("t"));
      t->points_W.push_back(w.Vector3("tip"));
      w.Finish();
      if (t->times_s.size() > 1 && !(t->times_s.back() > t->times_s[t->times_s.size() - 2])) {
        w.Fail("t", "times must increase");
      }
    }
    if (t->points_W.size() < 2) m.Fail("points", "needs at least 2 waypoints");
  } else {
    m.Fail("kind", "unknown trajectory '" + t->kind + "' (approach, waypoints)");
  }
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
  if (s.cameras.empty()) throw ConfigError(s.file.string() + ": cameras: the scenario has no camera");
  throw ConfigError(s.file.string() + ": cameras: no camera named '" + name + "' (cameras: " + names + ")");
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
      if (s.cameras[i].name == s.cameras.back().name) c.Fail("name", "a camera named '" + s.cameras[i].name + "' comes earlier");
    }
  }

  const YamlMap untouchable = root.Map("untouchable");
  s.untouchable.labels = untouchable.Strings("labels");
  s.untouchable.objects = untouchable.Integers("objects");
  std::vector<YamlMap> timed_clicks;
  ReadClicks(untouchable, &s, &timed_clicks);
  if (s.untouchable.labels.empty() && s.untouchable.objects.empty() && s.untouchable.clicks.empty()) {
    untouchable.Fail("", "name at least one label, object or click");
  }
  untouchable.Finish();

  if (root.Has("haptics")) ReadHaptics(root.Map("haptics"), &s);
  s.haptics.tool = s.tool;
  ReadTrajectory(root.Map("trajectory"), &s.trajectory);
  if (root.Has("run")) {
    const YamlMap run = root.Map("run");
    s.duration_s = NonNegative(run, "duration", 0.0);
    const int seed = run.Integer("seed", 1);
    if (seed < 0) run.Fail("seed", "must be >= 0");
    s.seed = static_cast<unsigned>(seed);
    s.rate_hz = Positive(run, "rate", 1000.0);
    run.Finish();
  }
  // A timed click must fall within the run (RunScenario's duration rule).
  {
    const TrajectorySpec& t = s.trajectory;
    const double end = t.kind == "waypoints" ? t.times_s.back() : (t.points_W[1] - t.points_W[0]).norm() / t.speed_m_per_s;
    const double duration = s.duration_s > 0 ? s.duration_s : end + 0.1;
    const long ticks = std::max(1L, std::lround(duration / 1e-3));
    for (std::size_t i = 0, j = 0; i < s.untouchable.clicks.size(); ++i) {
      const ClickSpec& c = s.untouchable.clicks[i];
      if (!c.timed) continue;
      if (c.tick > ticks) {
        timed_clicks[j].Fail("t", fmt::format("the run ends at {:g} s", ticks * 1e-3) + " (run.duration, or the trajectory's end + 0.1 s)");
      }
      ++j;
    }
  }
  // The output directory is relative to the working directory, like a command-line --out.
  s.output_dir = fs::path("out") / file.stem();
  if (root.Has("output")) {
    const YamlMap out = root.Map("output");
    s.output_dir = out.String("dir", s.output_dir.string());
    s.plots = out.Boolean("plots", true);
    out.Finish();
  }
  root.Finish();
  return s;
}

}  // namespace hapnav::sim
