// ScenarioReportJson: `hapnav check --json`, keys in a fixed order (docs/scenarios.md, "check").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/common/number_format.h"
#include "sim/scenario/scenario_check.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

std::string Array(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", JsonNumber(v.x()), JsonNumber(v.y()), JsonNumber(v.z()));
}

std::string Bounds(const ScenarioReport::Bounds& b) {
  return fmt::format("{{\"lo\": {}, \"hi\": {}}}", Array(b.lo_mm), Array(b.hi_mm));
}

template <typename T, typename F>
std::string List(const std::vector<T>& items, F&& item, const std::string& indent) {
  if (items.empty()) return "[]";
  std::string out = "[\n";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += indent;
    out += "  ";
    out += item(items[i]);
    out += i + 1 < items.size() ? ",\n" : "\n";
  }
  out += indent;
  out += "]";
  return out;
}

template <typename T, typename F>
std::string Inline(const std::vector<T>& items, F&& item) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += ", ";
    out += item(items[i]);
  }
  out += "]";
  return out;
}

std::string Strings(const std::vector<std::string>& names) { return Inline(names, JsonString); }

// URDF's fixed-axis roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll), rad.
Vec3 Rpy(const haptics::Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) > 1.0 - 1e-12) return Vec3(std::atan2(-R(1, 2), R(1, 1)), pitch, 0.0);  // gimbal lock
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

std::string Joint(const ScenarioReport::Joint& j) {
  const std::string mimic = j.mimic ? fmt::format("{{\"joint\": {}, \"multiplier\": {}, \"offset\": {}}}",
                                                  JsonString(j.master), JsonNumber(j.multiplier), JsonNumber(j.offset))
                                    : std::string("null");
  return fmt::format("{{\"name\": {}, \"type\": {}, \"lower\": {}, \"upper\": {}, \"mimic\": {}}}", JsonString(j.name),
                     JsonString(j.type), JsonNumber(j.lower), JsonNumber(j.upper), mimic);
}

std::string Robot(const ScenarioReport::Robot& r) {
  const haptics::Pose& X = r.X_WT_home;
  const std::string q = Inline(r.home_q, JsonNumber);
  return fmt::format(
      "{{\n    \"name\": {},\n    \"urdf\": {},\n    \"dof\": {{\"independent\": {}, \"mimic\": {}}},\n"
      "    \"joints\": {},\n    \"links\": {},\n    \"tool_link\": {},\n"
      "    \"tool_home_W\": {{\"q\": {}, \"tip_mm\": {}, \"rpy_rad\": {}, \"axis_x\": {}, \"axis_z\": {}}},\n"
      "    \"warnings\": {}\n  }}",
      JsonString(r.name), JsonString(r.urdf), r.independent_dof, r.mimic_dof, List(r.joints, Joint, "    "),
      Strings(r.links), JsonString(r.tool_link), q, Array(X.translation() * 1e3), Array(Rpy(X.linear())),
      Array(X.linear().col(0)), Array(X.linear().col(2)), Strings(r.warnings));
}

std::string Mesh(const ScenarioReport::Mesh& m) {
  return fmt::format("{{\"label\": {}, \"file\": {}, \"triangles\": {}, \"voxel_mm\": {}, \"bounds_W_mm\": {}}}",
                     JsonString(m.label), JsonString(m.file), m.triangles, JsonNumber(m.voxel_mm), Bounds(m.bounds_W));
}

std::string Label(const ScenarioReport::Label& l) {
  return fmt::format(
      "{{\"id\": {}, \"name\": {}, \"layer\": {}, \"voxels\": {}, \"objects\": {}, \"bounds_W_mm\": {}}}", l.id,
      JsonString(l.name), l.layer, l.voxels, l.objects, Bounds(l.bounds_W));
}

std::string Volume(const ScenarioReport::Volume& v) {
  if (!v.present) return "null";
  return fmt::format(
      "{{\n    \"file\": {},\n    \"format\": {},\n    \"pixel_type\": {},\n    \"dims\": [{}, {}, {}],\n"
      "    \"spacing_mm\": {},\n    \"layers\": {},\n    \"objects\": {},\n    \"bounds_W_mm\": {},\n"
      "    \"labels\": {}\n  }}",
      JsonString(v.file), JsonString(v.format), JsonString(v.pixel_type), v.dims.x(), v.dims.y(), v.dims.z(),
      Array(v.spacing_mm), v.layers, v.object_count, Bounds(v.bounds_W), List(v.labels, Label, "    "));
}

std::string Camera(const CameraSpec& c) {
  const perception::CameraIntrinsics& k = c.camera.intrinsics;
  return fmt::format(
      "{{\"name\": {}, \"width\": {}, \"height\": {}, \"fx\": {}, \"fy\": {}, \"near_m\": {}, \"far_m\": {}}}",
      JsonString(c.name), k.width, k.height, JsonNumber(k.fx), JsonNumber(k.fy), JsonNumber(c.camera.near_m),
      JsonNumber(c.camera.far_m));
}

}  // namespace

std::string ScenarioReportJson(const Scenario& s, const ScenarioReport& r) {
  const std::string objects = Inline(r.untouchable_objects, [](int id) { return std::to_string(id); });
  return fmt::format(
      "{{\n  \"scenario\": {},\n  \"robot\": {},\n  \"meshes\": {},\n  \"volume\": {},\n"
      "  \"untouchable\": {{\"labels\": {}, \"objects\": {}, \"clicks\": {}}},\n  \"cameras\": {},\n"
      "  \"ok\": true\n}}\n",
      JsonString(s.file.string()), Robot(r.robot), List(r.meshes, Mesh, "  "), Volume(r.volume),
      Strings(r.untouchable_labels), objects, r.clicks, List(r.cameras, Camera, "  "));
}

}  // namespace hapnav::sim
