#include "sim/scenario/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;

// A scenario folder with the files a scenario refers to (only their existence is checked here).
class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hapnav_scenario_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "models");
    Touch("models/arm.urdf");
    Touch("models/nerve.stl");
    Touch("models/labels.nrrd");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Touch(const std::string& name) { std::ofstream(dir_ / name) << "x"; }
  fs::path Write(const std::string& text) {
    const fs::path p = dir_ / "scenario.yaml";
    std::ofstream(p) << text;
    return p;
  }
  // Loads and returns the error message (empty when it loads).
  std::string ErrorOf(const std::string& text) {
    try {
      LoadScenario(Write(text));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

const char* kValid = R"(world:
  robot:
    urdf: models/arm.urdf
    tool_link: tool
    base: {xyz: [0, 0, -0.3]}
  tool: {shape: cylinder, radius: 0.001, length: 0.04}
  anatomy:
    meshes:
      - {file: models/nerve.stl, label: facial_nerve, scale: 0.001}
    volume:
      file: models/labels.nrrd
      registration: {xyz: [0.01, 0, 0], rpy: [0, 0, 1.5707963267948966]}
  tissue_motion: {kind: pulsation, labels: [vessel], amplitude: 0.0003, frequency: 1.2}
untouchable:
  labels: [facial_nerve]
haptics:
  layout: fibonacci
  satellites: 98
  aura: 0.0015
  field_smoothing: 2
  mapping: {kind: saturating, stiffness: 350, max_force: 2.0}
  models: [max_normal, sum]
trajectory:
  kind: approach
  from: [0, 0, 0.006]
  to: [0, 0, -0.0005]
  speed: 0.004
run: {duration: 1.5, seed: 7}
)";

TEST_F(ScenarioFiles, ReadsEveryKeyWithUnits) {
  const Scenario s = LoadScenario(Write(kValid));
  EXPECT_EQ(s.robot.urdf, dir_ / "models/arm.urdf");
  EXPECT_EQ(s.robot.tool_link, "tool");
  EXPECT_DOUBLE_EQ(s.robot.X_WB.translation().z(), -0.3);
  EXPECT_DOUBLE_EQ(s.tool.length_m, 0.04);
  EXPECT_DOUBLE_EQ(s.haptics.tool.length_m, 0.04);  // the force models see the scenario's tool
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_DOUBLE_EQ(s.meshes[0].scale, 0.001);
  // rpy yaw of π/2 turns x into y.
  EXPECT_TRUE((s.volume.X_WV.linear() * haptics::Vec3::UnitX()).isApprox(haptics::Vec3::UnitY(), 1e-12));
  EXPECT_EQ(s.tissue_motion.kind, TissueMotionKind::kPulsation);
  EXPECT_EQ(s.haptics.layout.count, 98);
  EXPECT_EQ(s.field_smoothing_passes, 2);
  EXPECT_DOUBLE_EQ(s.haptics.mapping(0.01), 2.0);  // saturated
  ASSERT_EQ(s.models.size(), 2u);
  EXPECT_EQ(s.trajectory.points_W.size(), 2u);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.output_dir, fs::path("out") / "scenario");
}

// Without the key the untouchable fields get one smoothing pass (docs/scenarios.md).
TEST_F(ScenarioFiles, FieldSmoothingDefaultsToOnePass) {
  std::string text = kValid;
  text.replace(text.find("  field_smoothing: 2\n"), std::string("  field_smoothing: 2\n").size(), "");
  EXPECT_EQ(LoadScenario(Write(text)).field_smoothing_passes, 1);
}

TEST_F(ScenarioFiles, UnknownKeyNamesFileLineAndKey) {
  std::string text = kValid;
  text.replace(text.find("  aura: 0.0015"), 14, "  aura: 0.0015\n  aurra: 0.002");
  // The line of the unknown key, counted in the text itself; column 3 after its indentation.
  const auto line = 1 + std::count(text.begin(), text.begin() + text.find("aurra"), '\n');
  const std::string error = ErrorOf(text);
  EXPECT_NE(error.find("scenario.yaml:" + std::to_string(line) + ":3: "), std::string::npos) << error;
  EXPECT_NE(error.find("haptics.aurra: unknown key"), std::string::npos) << error;
}

TEST_F(ScenarioFiles, BadValuesAreNamed) {
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"aura: 0.0015", "aura: two", "haptics.aura: expected a number, got 'two'"},
      {"aura: 0.0015", "aura: .nan", "haptics.aura: must be a finite number"},
      {"aura: 0.0015", "aura: -1", "haptics.aura: must be >= 0"},
      {"satellites: 98", "satellites: 9.5", "haptics.satellites: expected an integer"},
      {"field_smoothing: 2", "field_smoothing: -1", "haptics.field_smoothing: must lie in [0, 8] passes"},
      {"field_smoothing: 2", "field_smoothing: 9", "haptics.field_smoothing: must lie in [0, 8] passes"},
      {"field_smoothing: 2", "field_smoothing: 1.5", "haptics.field_smoothing: expected an integer"},
      {"[max_normal, sum]", "[max_normal, summ]", "unknown force model 'summ'"},
      {"models/nerve.stl", "models/missing.stl", "world.anatomy.meshes[0].file: file not found"},
      {"tool_link: tool", "tool_lnk: tool", "world.robot.tool_link: missing (required)"},
      {"kind: approach", "kind: spiral", "trajectory.kind: unknown trajectory 'spiral'"},
      {"labels: [facial_nerve]\n", "clicks: [[320, 240]]\n", "untouchable.clicks: needs untouchable.camera"},
      {"speed: 0.004", "speed: 0", "trajectory.speed: must lie in ["},
      {"from: [0, 0, 0.006]", "from: [0, 0]", "trajectory.from: expected a list of 3 numbers"},
  };
  for (const Case& c : cases) {
    std::string text = kValid;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const std::string error = ErrorOf(text);
    EXPECT_NE(error.find(c.expect), std::string::npos) << "for '" << c.to << "': " << error;
    EXPECT_EQ(error.rfind((dir_ / "scenario.yaml").string(), 0), 0u) << error;  // starts with the file
  }
}

const char* kCameras = R"(cameras:
  - name: microscope
    width: 320
    height: 240
    fx: 400
    fy: 410
    look_at: {eye: [0, -0.01, 0.05], target: [0, 0, 0], up: [0, 1, 0]}
    near: 0.02
    far: 0.3
  - name: wide
    fov_y: 1.0
    pose: {xyz: [0, 0, 0.1], rpy: [3.141592653589793, 0, 0]}
untouchable:
  camera: microscope
  clicks:
    - [10, 20]
    - {at: [319, 239], t: 0.25}
    - {at: [0, 0], t: 0.0006}
)";

// kValid with the cameras above in place of its untouchable section.
std::string WithCameras(const std::string& clicks_edit_from = "", const std::string& clicks_edit_to = "") {
  std::string text = kValid;
  const auto at = text.find("untouchable:\n  labels: [facial_nerve]\n");
  text.replace(at, std::string("untouchable:\n  labels: [facial_nerve]\n").size(), kCameras);
  if (!clicks_edit_from.empty()) text.replace(text.find(clicks_edit_from), clicks_edit_from.size(), clicks_edit_to);
  return text;
}

TEST_F(ScenarioFiles, ReadsCamerasAndClicks) {
  const Scenario s = LoadScenario(Write(WithCameras()));
  ASSERT_EQ(s.cameras.size(), 2u);
  const perception::PinholeCamera& m = s.cameras[0].camera;
  EXPECT_EQ(m.intrinsics.width, 320);
  EXPECT_DOUBLE_EQ(m.intrinsics.fy, 410.0);
  EXPECT_DOUBLE_EQ(m.intrinsics.cx, 159.5);  // the centre when not given
  EXPECT_DOUBLE_EQ(m.near_m, 0.02);
  // look_at: the optical axis (camera z) points from eye to target.
  const haptics::Vec3 axis = m.X_WC.linear().col(2);
  EXPECT_TRUE(axis.isApprox(haptics::Vec3(0, 0.01, -0.05).normalized(), 1e-12));
  const perception::PinholeCamera& w = s.cameras[1].camera;
  EXPECT_EQ(w.intrinsics.width, 640);  // defaults
  EXPECT_NEAR(w.intrinsics.fy, 240.0 / std::tan(0.5), 1e-9);
  EXPECT_DOUBLE_EQ(w.far_m, 1.0);
  EXPECT_EQ(&FindCamera(s, "wide"), &s.cameras[1]);
  EXPECT_EQ(&FindCamera(s, ""), &s.cameras[0]);
  EXPECT_THROW(FindCamera(s, "endoscope"), ConfigError);
  EXPECT_EQ(s.untouchable.camera, "microscope");
  ASSERT_EQ(s.untouchable.clicks.size(), 3u);
  EXPECT_FALSE(s.untouchable.clicks[0].timed);
  EXPECT_EQ(s.untouchable.clicks[0].u, 10);
  EXPECT_EQ(s.untouchable.clicks[0].v, 20);
  EXPECT_TRUE(s.untouchable.clicks[1].timed);
  EXPECT_EQ(s.untouchable.clicks[1].tick, 250);
  EXPECT_EQ(s.untouchable.clicks[2].tick, 1);  // 0.6 ms rounds to the first tick
  EXPECT_NE(s.untouchable.clicks[1].where.find("untouchable.clicks[1]"), std::string::npos);
}

TEST_F(ScenarioFiles, BadCamerasAndClicksNameLineAndKey) {
  struct Case {
    std::string from, to, key, expect;
  };
  const Case cases[] = {
      {"- [10, 20]", "- [320, 20]", "untouchable.clicks[0].at", "outside the 320x240 image"},
      {"- [10, 20]", "- [10, -1]", "untouchable.clicks[0].at", "outside the 320x240 image"},
      {"- [10, 20]", "- [10.5, 20]", "untouchable.clicks[0].at", "expected an integer"},
      {"- [10, 20]", "- [10]", "untouchable.clicks[0].at", "expected a list of 2 integers"},
      {"- [10, 20]", "- 7", "untouchable.clicks", "must be a map or an [a, b] pair"},
      {"t: 0.25}", "t: 0.25, when: 3}", "untouchable.clicks[1].when", "unknown key"},
      {"t: 0.0006}", "t: 0.0004}", "untouchable.clicks[2].t", "rounds to tick 0"},
      {"t: 0.25}", "t: 2.0}", "untouchable.clicks[1].t", "the run may end at 1.5 s"},
      {"camera: microscope", "camera: endoscope", "untouchable.camera",
       "no camera named 'endoscope' (cameras: microscope, wide)"},
      {"    fx: 400\n", "    fx: 400\n    fov_y: 0.5\n", "cameras[0].fov_y", "either fov_y or fx and fy"},
      {"    fov_y: 1.0\n", "", "cameras[1]", "either fov_y or fx and fy"},
      {"    fov_y: 1.0\n", "    fov_y: 3.5\n", "cameras[1].fov_y", "must lie in (0, pi)"},
      {"    near: 0.02\n", "    near: 0.5\n", "cameras[0].far", "must be greater than near"},
      {"    width: 320\n", "    width: 0\n", "cameras[0].width", "must lie in [1, 16384]"},
      {"    fy: 410\n", "", "cameras[0].fx", "give both fx and fy"},
      {"    fx: 400\n", "    fx: -400\n", "cameras[0].fx", "must be > 0"},
      {"up: [0, 1, 0]", "up: [0, 1, -5]", "cameras[0].look_at", "parallel to the view direction"},
      {"  - name: wide", "  - name: microscope", "cameras[1].name", "comes earlier"},
      {"    pose: {xyz", "    look_at: {eye: [0, 0, 1], target: [0, 0, 0]}\n    pose: {xyz", "cameras[1].pose",
       "either pose"},
  };
  for (const Case& c : cases) {
    const std::string text = WithCameras(c.from, c.to);
    const std::string error = ErrorOf(text);
    EXPECT_NE(error.find(c.key + ": "), std::string::npos) << "for '" << c.to << "': " << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "for '" << c.to << "': " << error;
    EXPECT_EQ(error.rfind((dir_ / "scenario.yaml").string() + ":", 0), 0u) << error;
    // file:LINE: — every such error points into the file.
    const std::string after = error.substr((dir_ / "scenario.yaml").string().size() + 1);
    EXPECT_TRUE(!after.empty() && std::isdigit(static_cast<unsigned char>(after[0]))) << error;
  }
}

// kValid with a `view` section before its untouchable section.
std::string WithView(const std::string& view) {
  std::string text = kValid;
  text.insert(text.find("untouchable:\n"), view);
  return text;
}

TEST_F(ScenarioFiles, ReadsTheViewStyle) {
  const Scenario plain = LoadScenario(Write(kValid));
  EXPECT_FALSE(plain.view.realistic);  // defaults: label colours, light 1, no falloff, no noise
  EXPECT_EQ(plain.view.light, 1.0);
  EXPECT_EQ(plain.view.falloff_m, 0.0);
  EXPECT_EQ(plain.view.sensor_noise_levels, 0.0);
  const Scenario s = LoadScenario(
      Write(WithView("view: {palette: realistic, light: 0.8, falloff: 0.035, sensor_noise: 2, noise_seed: 7}\n")));
  EXPECT_TRUE(s.view.realistic);
  EXPECT_EQ(s.view.light, 0.8);
  EXPECT_EQ(s.view.falloff_m, 0.035);
  EXPECT_EQ(s.view.sensor_noise_levels, 2.0);
  EXPECT_EQ(s.view.noise_seed, 7u);
}

TEST_F(ScenarioFiles, BadViewNamesLineAndKey) {
  struct Case {
    std::string view, key, expect;
  };
  const Case cases[] = {
      {"view: {palette: glossy}\n", "view.palette", "unknown palette 'glossy' (labels, realistic)"},
      {"view: {light: -1}\n", "view.light", "must lie in [0, 4]"},
      {"view: {falloff: 2}\n", "view.falloff", "must lie in [0, 1] m"},
      {"view: {sensor_noise: 65}\n", "view.sensor_noise", "must lie in [0, 64] levels"},
      {"view: {noise_seed: -3}\n", "view.noise_seed", "must be >= 0"},
      {"view: {glare: 1}\n", "view.glare", "unknown key"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(WithView(c.view));
    EXPECT_NE(error.find(c.key + ": "), std::string::npos) << "for '" << c.view << "': " << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "for '" << c.view << "': " << error;
    EXPECT_EQ(error.rfind((dir_ / "scenario.yaml").string() + ":", 0), 0u) << error;
    const std::string after = error.substr((dir_ / "scenario.yaml").string().size() + 1);
    EXPECT_TRUE(!after.empty() && std::isdigit(static_cast<unsigned char>(after[0]))) << error;
  }
}

TEST_F(ScenarioFiles, ClicksNeedAVolume) {
  std::string text = WithCameras();
  const std::string volume =
      "    volume:\n      file: models/labels.nrrd\n      registration: {xyz: [0.01, 0, 0], rpy: [0, 0, "
      "1.5707963267948966]}\n";
  text.erase(text.find(volume), volume.size());
  const std::string error = ErrorOf(text);
  EXPECT_NE(error.find("untouchable.camera: clicks need world.anatomy.volume"), std::string::npos) << error;
}

TEST_F(ScenarioFiles, SyntaxErrorsAndMissingFiles) {
  EXPECT_NE(ErrorOf("world: [unclosed\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(ErrorOf("- a list\n").find("map of sections"), std::string::npos);
  try {
    LoadScenario(dir_ / "nope.yaml");
    FAIL() << "no error for a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yaml: no such file"), std::string::npos) << e.what();
  }
}

// A second section is not merged or ignored: yaml-cpp would read the first and drop the second.
TEST_F(ScenarioFiles, ASectionGivenTwiceIsRefusedAtTheSecond) {
  const std::string text = std::string(kValid) + "haptics:\n  aura: 0.005\n";
  const auto first = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("haptics:")), '\n');
  const auto second = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.rfind("haptics:")), '\n');
  const std::string error = ErrorOf(text);
  EXPECT_NE(error.find("scenario.yaml:" + std::to_string(second) + ":1: haptics: duplicate key (first given at line " +
                       std::to_string(first) + ":1)"),
            std::string::npos)
      << error;
}

// Each number outside its physical range (sim/scenario/scenario_limits.h) is refused when the file is read,
// naming the key at its line and column and the range it must lie in.
TEST_F(ScenarioFiles, NumbersOutsideTheirPhysicalRangeAreRefused) {
  struct Case {
    std::string from, to, key, expect;
  };
  const std::string saturating = "mapping: {kind: saturating, stiffness: 350, max_force: 2.0}";
  const Case cases[] = {
      {"duration: 1.5", "duration: 1e300", "run.duration",
       "must be 0 (until the trajectory ends) or lie in [0.001, 3600] s"},
      {"duration: 1.5", "duration: 0.0004", "run.duration", "lie in [0.001, 3600] s"},
      {"duration: 1.5", "duration: -1", "run.duration", "lie in [0.001, 3600] s"},
      {"seed: 7}", "seed: 7, rate: 999}", "run.rate", "must be 1000 Hz, got 999"},
      // Following and settling: 1 µm (how still the arm holds) to 10 mm (the anatomy's size).
      {"seed: 7}", "seed: 7, tracking_tolerance: 1}", "run.tracking_tolerance", "must lie in [1e-06, 0.01] m"},
      {"seed: 7}", "seed: 7, tracking_tolerance: 0}", "run.tracking_tolerance", "got 0"},
      {"seed: 7}", "seed: 7, settle_tolerance: 0.002}", "run.settle_tolerance", "must lie in [1e-06, 0.001] m"},
      {"seed: 7}", "seed: 7, max_hold: 100}", "run.max_hold", "must lie in [0, 10] s"},
      // 6.5 mm in at most 3600 s, and at most the 1 mm tool radius per 1 ms tick.
      {"speed: 0.004", "speed: 1e-300", "trajectory.speed", "must lie in [1.81e-06, 1] m/s, got 1e-300"},
      {"speed: 0.004", "speed: 2", "trajectory.speed", "tool (radius 1 mm) would move more than its radius"},
      {"stiffness: 350", "stiffness: 1.7e308", "haptics.mapping.stiffness", "must lie in (0, 1000] N/m"},
      {"stiffness: 350", "stiffness: 1e12", "haptics.mapping.stiffness", "got 1e+12"},
      {"max_force: 2.0", "max_force: 100", "haptics.mapping.max_force", "must lie in (0, 8.5] N"},
      {saturating, "mapping: {kind: table, points: [[0, 0], [1e-300, 1e308]]}", "haptics.mapping.points[1]",
       "force 1e+308 N must lie in [0, 8.5] N"},
      {saturating, "mapping: {kind: table, points: [[0.000001, 1]]}", "haptics.mapping.points[0]",
       "is 1e+06 N/m; it must be at most 1000 N/m"},
      {saturating, "mapping: {kind: table, stiffness: 350, points: [[0.001, 0.35]]}", "haptics.mapping.stiffness",
       "a table mapping takes its forces from `points` only"},
  };
  for (const Case& c : cases) {
    std::string text = kValid;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const std::string error = ErrorOf(text);
    EXPECT_NE(error.find(c.key + ": "), std::string::npos) << "for '" << c.to << "': " << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << "for '" << c.to << "': " << error;
    const std::string after = error.substr(std::min(error.size(), (dir_ / "scenario.yaml").string().size() + 1));
    EXPECT_TRUE(!after.empty() && std::isdigit(static_cast<unsigned char>(after[0]))) << "no line: " << error;
  }
  // What lies inside the ranges loads.
  std::string table = kValid;
  table.replace(table.find(saturating), saturating.size(),
                "mapping: {kind: table, points: [[0.001, 0.35], [0.003, 2]]}");
  EXPECT_DOUBLE_EQ(LoadScenario(Write(table)).haptics.mapping(0.002), 0.35 + 0.5 * 1.65);
}

TEST_F(ScenarioFiles, WaypointTimesStartAtZeroIncreaseAndKeepTheToolSlow) {
  const std::string approach = "  kind: approach\n  from: [0, 0, 0.006]\n  to: [0, 0, -0.0005]\n  speed: 0.004\n";
  auto with_times = [&](const std::string& points) {
    std::string text = kValid;
    text.replace(text.find(approach), approach.size(), "  kind: waypoints\n  points:\n" + points);
    return text;
  };
  struct Case {
    std::string points, key, expect;
  };
  const Case cases[] = {
      {"    - {t: -1, tip: [0, 0, 0.006]}\n    - {t: 1, tip: [0, 0, 0]}\n", "trajectory.points[0].t",
       "must be >= 0 s (the run starts at 0), got -1"},
      {"    - {t: 0, tip: [0, 0, 0.006]}\n    - {t: 1, tip: [0, 0, 0]}\n    - {t: 0.5, tip: [0, 0, 0.001]}\n",
       "trajectory.points[2].t", "times must increase: 0.5 s follows 1 s"},
      {"    - {t: 0, tip: [0, 0, 0.006]}\n    - {t: 0.001, tip: [0, 0, -0.004]}\n", "trajectory.points[1].t",
       "the tip would move at 10 m/s from the previous waypoint; at most 1 m/s"},
      {"    - {t: 0, tip: [0, 0, 0.006]}\n    - {t: 4000, tip: [0, 0, 0]}\n", "trajectory.points[1].t",
       "must be at most 3600 s"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(with_times(c.points));
    EXPECT_NE(error.find(c.key + ": " + c.expect), std::string::npos) << c.points << "→ " << error;
  }
  const Scenario ok =
      LoadScenario(Write(with_times("    - {t: 0, tip: [0, 0, 0.006]}\n    - {t: 2, tip: [0, 0, 0]}\n")));
  EXPECT_EQ(ok.trajectory.times_s.size(), 2u);
}

TEST_F(ScenarioFiles, KeysThatNameFilesKeepTheirPlace) {
  const Scenario s = LoadScenario(Write(kValid));
  const std::string text = kValid;
  auto line_of = [&](const std::string& what) {
    return static_cast<int>(1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find(what)), '\n'));
  };
  EXPECT_EQ(s.robot.urdf_at.line, line_of("urdf: models/arm.urdf"));
  EXPECT_EQ(s.robot.urdf_at.key, "world.robot.urdf");
  EXPECT_EQ(s.robot.tool_link_at.line, line_of("tool_link: tool"));
  EXPECT_EQ(s.meshes[0].file_at.key, "world.anatomy.meshes[0].file");
  EXPECT_EQ(s.meshes[0].file_at.line, line_of("{file: models/nerve.stl"));
  EXPECT_EQ(s.volume.file_at.line, line_of("file: models/labels.nrrd"));
  ASSERT_EQ(s.untouchable.label_at.size(), 1u);
  EXPECT_EQ(s.untouchable.label_at[0].key, "untouchable.labels[0]");
  EXPECT_EQ(s.untouchable.label_at[0].line, line_of("labels: [facial_nerve]"));
}

TEST_F(ScenarioFiles, AFileKeyNamingAFifoOrAFolderIsRefusedAtTheKey) {
  fs::remove(dir_ / "models/nerve.stl");
  ASSERT_EQ(::mkfifo((dir_ / "models/nerve.stl").c_str(), 0600), 0);
  std::string error = ErrorOf(kValid);
  EXPECT_NE(error.find("world.anatomy.meshes[0].file: is a FIFO (named pipe), not a regular file: "), std::string::npos)
      << error;
  fs::remove(dir_ / "models/labels.nrrd");
  fs::create_directory(dir_ / "models/labels.nrrd");
  fs::remove(dir_ / "models/nerve.stl");
  Touch("models/nerve.stl");
  error = ErrorOf(kValid);
  EXPECT_NE(error.find("world.anatomy.volume.file: is a directory, not a file: "), std::string::npos) << error;
}

}  // namespace
}  // namespace hapnav::sim
