// Study files and the Table 1 protocol (sim/study/study_spec.h, sim/study/study_runner.h, sim/study/study_report.h).

#include "sim/study/study_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include "sim/io/yaml_reader.h"
#include "sim/study/study_report.h"
#include "sim/study/study_spec.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kStudies = fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / "studies";
const fs::path kBundled = kStudies / "cpa_tumour_study.yaml";

// A study file in the temporary folder, its scenario the bundled study's world; removed afterwards.
class StudyFile {
 public:
  explicit StudyFile(std::string text)
      : path_(fs::temp_directory_path() / ("hapnav_study_test_" + std::to_string(::getpid()) + ".yaml")) {
    const std::string key = "scenario: cpa_tumour_world.yaml";
    const std::size_t at = text.find(key);
    if (at != std::string::npos)
      text.replace(at, key.size(), "scenario: " + (kStudies / "cpa_tumour_world.yaml").string());
    std::ofstream(path_) << text;
  }
  ~StudyFile() { fs::remove(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const char* kMinimal = R"(scenario: cpa_tumour_world.yaml
operators: 2
practice: false
task:
  start: [0.024, -0.003, 0.012]
  targets: [[0.0225, -0.0027, 0.00388]]
  dwell: 0.1
)";

std::string Error(const std::string& text) {
  StudyFile f(text);
  try {
    LoadStudy(f.path());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(StudySpecTest, TheBundledStudyLoads) {
  const StudySpec s = LoadStudy(kBundled);
  EXPECT_EQ(s.operators, 16);
  EXPECT_TRUE(s.practice);
  ASSERT_EQ(s.models.size(), 3u);
  EXPECT_EQ(s.models[0], haptics::ForceModelKind::kMaxNormal);
  EXPECT_EQ(s.task.task.targets_W.size(), 7u);  // six on the tumour, then back to the start
  EXPECT_EQ(s.task.task.targets_W.back(), s.task.task.start_W);
  EXPECT_DOUBLE_EQ(s.loop.link.mapping.motion_scale, 0.2);
  EXPECT_DOUBLE_EQ(s.population.reaction_threshold_N.mean, 0.25);
}

TEST(StudySpecTest, BadFilesNameTheFileLineAndKey) {
  const std::string base = kMinimal;
  struct Case {
    std::string text, expected;
  } cases[] = {
      {base + "operators_typo: 3\n", "operators_typo"},
      {std::string(kMinimal).replace(base.find("operators: 2"), 12, "operators: 3"), "operators: must be even"},
      {base + "models: [max_normal, bogus]\n", "unknown force model 'bogus'"},
      {base + "models: [sum, sum]\n", "listed twice"},
      {std::string(kMinimal).replace(0, 30, "scenario: missing.yaml"), "scenario: file not found"},
      {base + "teleop: {motion_scale: -1}\n", "teleop.motion_scale: must lie in [0.01, 1], got -1"},
      {base + "population: {reaction_delay: {mean: 0.5, sd: 0.1, min: 0.6, max: 1}}\n", "population.reaction_delay"},
      // Ranges (sim/study/study_spec.h): what a link, a master and a study can be.
      {base + "teleop: {loss: 1.0}\n", "teleop.loss: must lie in [0, 0.5], got 1"},
      {base + "teleop: {latency: 10}\n", "teleop.latency: must lie in [0, 1] s, got 10"},
      {base + "teleop: {jitter: 2}\n", "teleop.jitter: must lie in [0, 1] s, got 2"},
      {base + "teleop: {motion_scale: 1e6}\n", "teleop.motion_scale: must lie in [0.01, 1], got 1e+06"},
      // The target is 8.3 mm from the start: 0.83 m at the master at 1:100, beyond the touch's 75 mm.
      {base + "teleop: {motion_scale: 0.01}\n", "beyond the touch device's 75 mm workspace radius"},
      {std::string(kMinimal).replace(base.find("operators: 2"), 12, "operators: 2000"),
       "operators: must be even, between 2 and 1000"},
      {base + "device: {profile: phantom9000}\n", "device.profile"},
      // A second section would be ignored by yaml-cpp (the first wins): refused at the second.
      {base + "task:\n  dwell: 5\n", ":8:1: task: duplicate key (first given at line 4:1)"},
      {std::string(kMinimal).replace(base.find("operators: 2"), 12, "operators: 2\noperators: 4"),
       ":3:1: operators: duplicate key (first given at line 2:1)"},
  };
  for (const Case& c : cases) {
    const std::string e = Error(c.text);
    EXPECT_NE(e.find(c.expected), std::string::npos) << e;
    EXPECT_NE(e.find(".yaml:"), std::string::npos) << e;  // FILE:LINE:COL
  }
}

TEST(StudySpecTest, TheOperatorsFlagHasTheFilesLimit) {
  EXPECT_EQ(OperatorsProblem(2), "");
  EXPECT_EQ(OperatorsProblem(kMaxOperators), "");
  EXPECT_NE(OperatorsProblem(kMaxOperators + 2), "");
  EXPECT_NE(OperatorsProblem(3), "");
  EXPECT_NE(OperatorsProblem(0), "");
}

TEST(StudyReportTest, TrialsThatReachNoTargetAreNotCompared) {
  // Two operators, task trials that reached no target with support: Table 2 is marked, its p-values
  // are not given, the CSV and the warning say so.
  ModelComparison m;
  m.targets_owed = 14;
  m.reached_without = 14;
  m.reached_with = 0;
  m.errors.t_test.n = 2;
  EXPECT_FALSE(m.comparable());
  const std::string table = FormatTable2({m});
  EXPECT_NE(table.find("NOT MEANINGFUL"), std::string::npos) << table;
  EXPECT_NE(table.find("n/a"), std::string::npos) << table;
  EXPECT_NE(table.find("Targets reached: 14 of 14 without support, 0 of 14 with"), std::string::npos) << table;
  EXPECT_NE(UnreachedTargetsWarning(m).find("not meaningful"), std::string::npos);
  std::ostringstream csv;
  WriteTable2Csv({m}, csv);
  EXPECT_NE(csv.str().find(",comparable\n"), std::string::npos);
  EXPECT_NE(csv.str().find(",false\n"), std::string::npos);
  // Every target reached: no mark, no warning.
  m.reached_with = 14;
  EXPECT_TRUE(m.comparable());
  EXPECT_EQ(FormatTable2({m}).find("NOT MEANINGFUL"), std::string::npos);
  EXPECT_EQ(UnreachedTargetsWarning(m), "");
}

TEST(StudyPlanTest, FollowsTable1WithCounterbalancedGroups) {
  StudySpec s = LoadStudy(kBundled);
  s.operators = 4;
  s.models = {haptics::ForceModelKind::kMaxNormal, haptics::ForceModelKind::kSum};
  const std::vector<StudyTrial> plan = PlanStudy(s);
  // Per operator: 2 trials without support, and 2 with support per model.
  ASSERT_EQ(plan.size(), 4u * (2 + 2 * 2));
  std::map<std::pair<int, int>, std::vector<const StudyTrial*>> by;  // (operator, procedure)
  for (const StudyTrial& t : plan) by[{t.operator_index, t.procedure}].push_back(&t);
  for (int op = 0; op < 4; ++op) {
    const int group = op < 2 ? 1 : 2;
    // Table 1: group 1 has support at Proc. 2 and 4, group 2 at Proc. 1 and 3.
    for (int proc = 1; proc <= 4; ++proc) {
      const auto& trials = by[{op, proc}];
      const bool support = group == 1 ? proc % 2 == 0 : proc % 2 == 1;
      ASSERT_EQ(trials.size(), support ? 2u : 1u) << op << " " << proc;
      for (const StudyTrial* t : trials) {
        EXPECT_EQ(t->group, group);
        EXPECT_EQ(t->support.has_value(), support);
        EXPECT_EQ(t->phase, proc <= 2 ? StudyPhase::kPractice : StudyPhase::kTask);
        EXPECT_EQ(t->order, (proc - 1) % 2 + 1);
      }
    }
  }
}

TEST(StudyPlanTest, AimErrorsDependOnlyOnTheOperatorAndTheProcedure) {
  StudySpec s = LoadStudy(kBundled);
  const TrialTask a = TrialTaskFor(s, 3, 2), b = TrialTaskFor(s, 3, 2), other = TrialTaskFor(s, 3, 3);
  EXPECT_EQ(a.targets_W, b.targets_W);
  EXPECT_NE(a.targets_W, other.targets_W);
  // Learning 0: from the second procedure on the operator aims exactly.
  s.task.learning = 0.0;
  EXPECT_EQ(TrialTaskFor(s, 3, 2).targets_W, s.task.task.targets_W);
  EXPECT_NE(TrialTaskFor(s, 3, 1).targets_W, s.task.task.targets_W);
  // The spread is the configured SD: over 7 targets × 3 axes × 200 operators the sample SD of
  // N(0, σ²) has a relative standard error of 1/√(2·4200) ≈ 1.1 %; 5 % is over 4 standard errors.
  s = LoadStudy(kBundled);
  double sum_sq = 0.0;
  int count = 0;
  for (int op = 0; op < 200; ++op) {
    const TrialTask t = TrialTaskFor(s, op, 1);
    for (std::size_t i = 0; i < t.targets_W.size(); ++i) {
      sum_sq += (t.targets_W[i] - s.task.task.targets_W[i]).squaredNorm();
      count += 3;
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / count), s.task.aim_error_m, 0.05 * s.task.aim_error_m);
}

TEST(StudyRunTest, TheSameStudyGivesTheSameTablesOnOneOrTwoThreads) {
  StudyFile f(kMinimal);
  const StudySpec s = LoadStudy(f.path());
  const StudyOutput one = RunStudy(s, 1), two = RunStudy(s, 2);
  std::ostringstream a, b;
  WriteTrialsCsv(one, a);
  WriteTrialsCsv(two, b);
  EXPECT_EQ(a.str(), b.str());
  ASSERT_EQ(one.trials.size(), 4u);
  for (const StudyTrial& t : one.trials) EXPECT_TRUE(t.result.completed);
  const std::vector<ModelComparison> table = CompareConditions(s, one);
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table[0].errors.t_test.n, 2);
  std::ostringstream json;
  WriteStudySummaryJson(s, one, table, json);
  EXPECT_NE(json.str().find("\"t_test_p\""), std::string::npos);
}

}  // namespace
}  // namespace hapnav::sim
