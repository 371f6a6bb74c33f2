// Names from the user's files in hapnav's CSV tables (sim/common/csv_text.h) and the master device's
// columns of a study's tables (sim/study/study_report.h).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "sim/common/csv_text.h"
#include "sim/study/study_report.h"
#include "sim/study/study_spec.h"

namespace hapnav::sim {
namespace {

TEST(ColumnNameTest, EveryByteOutsideLettersDigitsAndUnderscoreBecomesAnUnderscore) {
  EXPECT_EQ(ColumnName("depth_", "nerve, left\n#2"), "depth_nerve__left__2");
  EXPECT_EQ(ColumnName("q_", "shoulder_yaw"), "q_shoulder_yaw");  // identifiers stay as they are
  EXPECT_EQ(ColumnName("depth_", "a\"b\r;c"), "depth_a_b__c");
  // "ü" is two bytes in UTF-8: two underscores, so the name keeps its length in bytes.
  EXPECT_EQ(ColumnName("depth_", "n\xc3\xbc"), "depth_n__");
}

TEST(ColumnNameTest, CollidingNamesGetTheFirstFreeSuffix) {
  std::vector<std::string> columns = {"a", "a", "a_2", "a", "b"};
  MakeColumnsUnique(columns);
  // "a_2" is a name of its own, so the second "a" skips it.
  EXPECT_EQ(columns, (std::vector<std::string>{"a", "a_3", "a_2", "a_4", "b"}));
}

TEST(CsvFieldTest, QuotesOnlyWhatRfc4180Requires) {
  EXPECT_EQ(CsvField("facial_nerve"), "facial_nerve");
  EXPECT_EQ(CsvField("nerve #2 left"), "nerve #2 left");  // no comma, quote or line break
  EXPECT_EQ(CsvField("nerve, left\n#2"), "\"nerve, left\n#2\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("a\rb"), "\"a\rb\"");
}

// Three trials: one whose device saturated and faulted, one below the limit, one a hair short of it.
StudyOutput DeviceTrials(double max_force_N) {
  StudyOutput study;
  StudyTrial saturated;
  saturated.support = haptics::ForceModelKind::kMaxNormal;
  saturated.result.max_applied_force_N = max_force_N;
  saturated.result.device_faults = 1;
  StudyTrial light;
  light.operator_index = 1;
  light.result.max_applied_force_N = 1.25;
  StudyTrial short_of_limit;
  short_of_limit.operator_index = 2;
  short_of_limit.support = haptics::ForceModelKind::kMaxNormal;
  short_of_limit.result.max_applied_force_N = max_force_N * (1.0 - 1e-6);  // 3.3 µN below: not at the limit
  study.trials = {saturated, light, short_of_limit};
  return study;
}

TEST(StudyDeviceReportTest, TrialsCsvEndsWithTheDevicesLargestForceAndFaults) {
  const StudyOutput study = DeviceTrials(3.3);
  std::ostringstream csv;
  WriteTrialsCsv(study, csv);
  std::istringstream lines(csv.str());
  std::string header, first, second;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_NE(header.find(",deepest_unfelt_mm,max_applied_force_N,device_faults"), std::string::npos) << header;
  EXPECT_EQ(first.substr(first.size() - 6), ",3.3,1") << first;
  EXPECT_EQ(second.substr(second.size() - 7), ",1.25,0") << second;
}

TEST(StudyDeviceReportTest, SummaryAndWarningsCountFaultsAndTheTrialsAtTheForceLimit) {
  StudySpec spec;
  spec.loop.device.profile = haptics::FindDeviceProfile("touch");
  const double limit = spec.loop.device.profile.max_force_N;
  const StudyOutput study = DeviceTrials(limit);

  const DeviceSummary all = SummariseDevice(study, limit, [](const StudyTrial&) { return true; });
  EXPECT_EQ(all.trials, 3);
  EXPECT_EQ(all.max_applied_force_N, limit);
  EXPECT_EQ(all.trials_at_force_limit, 1);  // 1e-6 short is beyond the 1e-9 tolerance
  EXPECT_EQ(all.device_faults, 1);
  EXPECT_EQ(all.trials_with_device_faults, 1);

  std::ostringstream json;
  WriteStudySummaryJson(spec, study, {}, json);
  EXPECT_NE(json.str().find("\"device\": {\"profile\": \"touch\", \"max_force_N\": 3.3, \"trials\": 3, "
                            "\"max_applied_force_N\": 3.3, \"trials_at_force_limit\": 1, \"device_faults\": 1, "
                            "\"trials_with_device_faults\": 1}"),
            std::string::npos)
      << json.str();

  const std::vector<std::string> warnings = DeviceWarnings(spec, study);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0],
            "warning: the master device faulted in 1 of 3 trials (trials.csv device_faults): after a fault it renders "
            "no force for the rest of the trial");
  EXPECT_EQ(warnings[1],
            "warning: the master device's force limit (3.3 N, profile touch) was reached in 1 of 3 trials: the force "
            "the operators felt was saturated (trials.csv max_applied_force_N)");

  StudyOutput healthy = study;
  for (StudyTrial& t : healthy.trials) {
    t.result.device_faults = 0;
    t.result.max_applied_force_N = 1.0;
  }
  EXPECT_TRUE(DeviceWarnings(spec, healthy).empty());
}

}  // namespace
}  // namespace hapnav::sim
