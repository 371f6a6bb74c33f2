// The bundled study's outcome (issue: the closed loop and the paper's user study in silico): with
// the paper's force model as the haptic support, the 16 virtual operators make fewer errors than
// without it, significantly (p < 0.05, paired t-test and Wilcoxon signed-rank, two-sided) — the
// paper's Table 2 found 3.15 → 1.15 errors, p = 0.007.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "sim/study/study_report.h"
#include "sim/study/study_runner.h"
#include "sim/study/study_spec.h"

namespace hapnav::sim {
namespace {

TEST(StudyOutcomeTest, HapticSupportCutsErrorsSignificantly) {
  StudySpec spec = LoadStudy(std::filesystem::path(HAPNAV_SOURCE_DIR) / "scenarios/studies/cpa_tumour_study.yaml");
  spec.models = {haptics::ForceModelKind::kMaxNormal};
  const StudyOutput study = RunStudy(spec, 2);
  const std::vector<ModelComparison> table = CompareConditions(spec, study);
  std::printf("%s", FormatTable2(table).c_str());
  ASSERT_EQ(table.size(), 1u);
  const ConditionComparison& errors = table[0].errors;
  EXPECT_EQ(errors.t_test.n, 16);
  EXPECT_LT(errors.with_summary.mean, errors.without_summary.mean);
  EXPECT_LT(errors.t_test.p_two_sided, 0.05);
  EXPECT_LT(errors.wilcoxon.p_two_sided, 0.05);
  // Every trial ran to its end: the comparison is of finished tasks.
  EXPECT_EQ(table[0].completed_without, 16);
  EXPECT_EQ(table[0].completed_with, 16);
  for (const StudyTrial& t : study.trials) {
    EXPECT_EQ(t.result.device_faults, 0);
    EXPECT_LE(t.result.max_applied_force_N, spec.loop.device.profile.max_force_N + 1e-12);
  }
}

}  // namespace
}  // namespace hapnav::sim
