#include "sim/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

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
  EXPECT_EQ(s.tissue_motion.kind, "pulsation");
  EXPECT_EQ(s.haptics.layout.count, 98);
  EXPECT_DOUBLE_EQ(s.haptics.mapping(0.01), 2.0);  // saturated
  ASSERT_EQ(s.models.size(), 2u);
  EXPECT_EQ(s.trajectory.points_W.size(), 2u);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.output_dir, fs::path("out") / "scenario");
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
      {"[max_normal, sum]", "[max_normal, summ]", "unknown force model 'summ'"},
      {"models/nerve.stl", "models/missing.stl", "world.anatomy.meshes[0].file: file not found"},
      {"tool_link: tool", "tool_lnk: tool", "world.robot.tool_link: missing (required)"},
      {"kind: approach", "kind: spiral", "trajectory.kind: unknown trajectory 'spiral'"},
      {"labels: [facial_nerve]\n", "clicks: [[320, 240]]\n", "not available yet"},
      {"speed: 0.004", "speed: 0", "trajectory.speed: must be > 0"},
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

TEST_F(ScenarioFiles, SyntaxErrorsAndMissingFiles) {
  EXPECT_NE(ErrorOf("world: [unclosed\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(ErrorOf("- a list\n").find("map of sections"), std::string::npos);
  try {
    LoadScenario(dir_ / "nope.yaml");
    FAIL() << "no error for a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yaml: cannot open file"), std::string::npos);
  }
}

}  // namespace
}  // namespace hapnav::sim
