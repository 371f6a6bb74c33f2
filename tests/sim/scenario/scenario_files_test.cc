// The files a scenario names, loaded for every command alike: a file that fails to load and a
// name that matches nothing are ConfigErrors at the scenario key, with the loader's reason after.
#include "sim/scenario/scenario_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <unistd.h>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;

const char* kScenario = R"(world:
  robot: {urdf: arm.urdf, tool_link: tool}
  anatomy:
    meshes:
      - {file: nerve.stl, label: facial_nerve}
      - {file: nerve.stl, label: vessel}
    volume: {file: labels.nrrd}
  tissue_motion: {kind: pulsation, labels: [vessel, vesel], amplitude: 0.0003}
untouchable:
  labels: [facial_nerve, Vessel]
  objects: [1, 4]
trajectory: {from: [0, 0, 0.006], to: [0, 0, 0]}
)";

class ScenarioFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hapnav_scenario_files_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // Files that exist (LoadScenario checks that much) but hold no robot, mesh or volume.
    for (const char* name : {"arm.urdf", "nerve.stl", "labels.nrrd"}) std::ofstream(dir_ / name) << "not a model\n";
    std::ofstream(dir_ / "s.yaml") << kScenario;
    scenario_ = LoadScenario(dir_ / "s.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }
  // "LINE:COL" where `what` first stands in kScenario.
  static std::string At(const std::string& what) {
    const std::string text = kScenario;
    const std::size_t at = text.find(what);
    const std::size_t start = text.rfind('\n', at) + 1;
    return std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n')) + ":" +
           std::to_string(at - start + 1);
  }
  std::string ErrorOf(const std::function<void()>& call) {
    try {
      call();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
  Scenario scenario_;
};

TEST_F(ScenarioFilesTest, AFileThatFailsToLoadIsReportedAtItsKey) {
  const std::string file = (dir_ / "s.yaml").string();
  const std::string robot = ErrorOf([&] { LoadScenarioRobot(scenario_); });
  EXPECT_EQ(robot.rfind(file + ":" + At("arm.urdf") + ": world.robot.urdf: LoadRobotModel: ", 0), 0u) << robot;
  const std::string mesh = ErrorOf([&] { LoadScenarioMesh(scenario_, 1); });
  EXPECT_EQ(mesh.rfind(file + ":" + At("nerve.stl, label: vessel") +
                           ": world.anatomy.meshes[1].file: LoadMesh: " + (dir_ / "nerve.stl").string() + ": ",
                       0),
            0u)
      << mesh;
  const std::string volume = ErrorOf([&] { LoadScenarioVolume(scenario_); });
  EXPECT_EQ(volume.rfind(file + ":" + At("labels.nrrd") + ": world.anatomy.volume.file: LoadLabelVolume: ", 0), 0u)
      << volume;
}

// The run reads every collision mesh before it starts (the physics hulls them) and refuses one
// it cannot read at the robot's key; a visual mesh only has to exist (the live 3D view leaves out
// one it cannot read, apps/live/scene_view.h).
TEST_F(ScenarioFilesTest, AnUnreadableCollisionMeshIsRefusedAndAnUnreadableVisualMeshIsNot) {
  const std::string file = (dir_ / "s.yaml").string();
  const auto write_arm = [&](const std::string& geometry) {
    std::ofstream(dir_ / "arm.urdf")
        << "<robot name=\"arm\"><link name=\"base\"/><joint name=\"j\" type=\"fixed\"><parent link=\"base\"/>"
           "<child link=\"tool\"/></joint><link name=\"tool\">"
        << geometry << "</link></robot>\n";
  };
  // nerve.stl holds "not a model": an existing file that is no mesh.
  write_arm("<collision><geometry><mesh filename=\"nerve.stl\"/></geometry></collision>");
  const RobotModel collision = LoadScenarioRobot(scenario_);
  const std::string refused = ErrorOf([&] { CheckRobotMeshes(scenario_, collision); });
  EXPECT_EQ(refused.rfind(file + ":" + At("arm.urdf") + ": world.robot.urdf: link 'tool' <collision>: LoadMesh: " +
                              (dir_ / "nerve.stl").string() + ": ",
                          0),
            0u)
      << refused;
  write_arm("<visual><geometry><mesh filename=\"nerve.stl\"/></geometry></visual>");
  const RobotModel visual = LoadScenarioRobot(scenario_);
  EXPECT_EQ(ErrorOf([&] { CheckRobotMeshes(scenario_, visual); }), "(no error)");
}

TEST_F(ScenarioFilesTest, NamesMatchByTheRuleAndThoseThatMatchNothingAreReportedAtTheirEntry) {
  const std::string file = (dir_ / "s.yaml").string();
  const std::vector<std::string> labels = ScenarioLabelNames(scenario_, nullptr, nullptr);
  ASSERT_EQ(labels, (std::vector<std::string>{"facial_nerve", "vessel"}));
  // 'Vessel' is the one name equal to 'vessel' ignoring case: it is that name (sim/common/name_match.h);
  // the motion's 'vesel' matches nothing.
  scenario_.tissue_motion.labels = {"VESSEL"};
  const ScenarioNames names = CheckScenarioNames(scenario_, labels, 4);
  EXPECT_EQ(names.untouchable_labels, (std::vector<std::string>{"facial_nerve", "vessel"}));
  EXPECT_EQ(names.motion_labels, (std::vector<std::string>{"vessel"}));
  scenario_.untouchable.labels[1] = "Vesselx";  // at the place of 'Vessel' in the file
  const std::string untouchable = ErrorOf([&] { CheckScenarioNames(scenario_, labels, 4); });
  EXPECT_EQ(untouchable, file + ":" + At("Vessel") +
                             ": untouchable.labels[1]: no anatomy mesh or volume label is named 'Vesselx'; did you "
                             "mean 'vessel'? (the 2 names: facial_nerve, vessel)");
  // Two names equal ignoring case, neither exactly: refused, naming both.
  const std::vector<std::string> two = {"facial_nerve", "vessel", "Vessel"};
  scenario_.untouchable.labels[1] = "VESSEL";
  const std::string ambiguous = ErrorOf([&] { CheckScenarioNames(scenario_, two, 4); });
  EXPECT_EQ(ambiguous, file + ":" + At("Vessel") +
                           ": untouchable.labels[1]: 'VESSEL' matches 2 names when letter case is ignored and none "
                           "exactly: 'vessel', 'Vessel'; write one of them as it is");
  scenario_.tissue_motion.labels = {"vessel", "vesel"};
  scenario_.untouchable.labels = {"facial_nerve"};
  const std::string objects = ErrorOf([&] { CheckScenarioNames(scenario_, labels, 3); });
  EXPECT_EQ(objects, file + ":" + At("[1, 4]") + ": untouchable.objects: object 4 does not exist (the volume has 3)");
  const std::string motion = ErrorOf([&] { CheckScenarioNames(scenario_, labels, 4); });
  EXPECT_EQ(motion, file + ":" + At("vesel]") +
                        ": world.tissue_motion.labels[1]: no tissue is named 'vesel'; did you mean 'vessel'? (the 2 "
                        "names: facial_nerve, vessel)");
}

}  // namespace
}  // namespace hapnav::sim
