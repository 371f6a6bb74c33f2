#pragma once
// The tables of a study (sim/study/study_runner.h): the per-trial CSV, the paper's Table 2 per support
// model (mean and SD without and with support, paired t-test and Wilcoxon signed-rank p-values,
// for the errors and for the elapsed time; task trials only, paired by operator), and a JSON
// summary. Numbers in the fixed format of sim/common/number_format.h: the same study gives the same bytes.
#include <algorithm>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "haptics/force_model.h"
#include "sim/study/study_runner.h"
#include "sim/study/study_spec.h"
#include "sim/study/study_statistics.h"

namespace hapnav::sim {

/// One measure (errors or elapsed time) of the task trials, without against with support.
struct ConditionComparison {
  std::vector<double> without, with;  ///< per operator, operator order
  SampleSummary without_summary, with_summary;
  PairedTTestResult t_test;  ///< without − with
  WilcoxonResult wilcoxon;   ///< without − with
};

/// A support model's unfelt contacts (haptics/unfelt_contact.h) summed over trials.
struct UnfeltSummary {
  int trials = 0;                  ///< the trials summed: every trial with this model's support
  int trials_with_unfelt = 0;      ///< of those, the trials with an unfelt contact tick
  std::int64_t contact_ticks = 0;  ///< ticks with the tool's surface in the untouchable region
  std::int64_t unfelt_ticks = 0;   ///< of those, the ticks where the model's force was below half
  double deepest_unfelt_m = 0.0;   ///< the deepest unfelt tick's depth, m (0 when none)
};

/// The master device over a set of trials (TrialResult of sim/study/closed_loop.h).
struct DeviceSummary {
  int trials = 0;                    ///< the trials summed
  double max_applied_force_N = 0.0;  ///< the largest |force| the device applied in any of them, N
  /// Of those, the trials whose largest applied force reached the profile's max_force_N (within
  /// kForceLimitTolerance relative): the force the operator felt was saturated.
  int trials_at_force_limit = 0;
  std::int64_t device_faults = 0;     ///< times the device faulted, summed (a fault is latched: ≤ 1 a trial)
  int trials_with_device_faults = 0;  ///< the trials with a fault
};

/// A saturated force is the command's direction times max_force_N (haptics/master_device.h): its
/// norm is max_force_N up to rounding, a few 1e-16 relative; 1e-9 leaves room and still tells a
/// force 1 nN short of a 3.3 N limit apart.
inline constexpr double kForceLimitTolerance = 1e-9;

/// The device over the trials of `study` that `include` accepts, against `max_force_N`.
template <typename Include>
DeviceSummary SummariseDevice(const StudyOutput& study, double max_force_N, Include include) {
  DeviceSummary d;
  for (const StudyTrial& t : study.trials) {
    if (!include(t)) continue;
    ++d.trials;
    d.max_applied_force_N = std::max(d.max_applied_force_N, t.result.max_applied_force_N);
    d.trials_at_force_limit += t.result.max_applied_force_N >= max_force_N * (1.0 - kForceLimitTolerance) ? 1 : 0;
    d.device_faults += t.result.device_faults;
    d.trials_with_device_faults += t.result.device_faults > 0 ? 1 : 0;
  }
  return d;
}

/// Table 2 for one support model.
struct ModelComparison {
  haptics::ForceModelKind model = haptics::ForceModelKind::kMaxNormal;
  ConditionComparison errors;                     ///< error count per task trial
  ConditionComparison elapsed;                    ///< elapsed time per task trial, s
  int completed_without = 0, completed_with = 0;  ///< task trials whose operator finished the path within max_duration
  /// The targets the task trials reached (TrialResult::reached_targets summed), of targets_owed
  /// per condition (the task's targets times the operators).
  std::int64_t reached_without = 0, reached_with = 0, targets_owed = 0;
  /// Both conditions' task trials reached at least one target. When not, the operators did not do
  /// the task (the link carried nothing, the slave could not follow): the means and p-values
  /// compare trials that are not the task, and every output marks them so.
  bool comparable() const { return reached_without > 0 && reached_with > 0; }
  /// Over every trial with this model's support, practice and task (the operators felt it in
  /// both): the condition "haptic support" of the model.
  UnfeltSummary unfelt;
  /// The master device over the same trials as `unfelt`.
  DeviceSummary device;
};

/// Table 2 for every model of the study, in its order.
std::vector<ModelComparison> CompareConditions(const StudySpec& spec, const StudyOutput& study);

/// Header `operator,group,procedure,order,phase,condition,model,errors,error_time_s,deepest_mm,
/// elapsed_s,reached_targets,completed,contact_ticks,unfelt_contact_ticks,deepest_unfelt_mm,
/// max_applied_force_N,device_faults` and one row per trial (condition without|with; model `none`
/// without support). contact_ticks: the ticks with the tool's surface in the untouchable region;
/// unfelt_contact_ticks and deepest_unfelt_mm (0 when none): the support model's unfelt contacts,
/// `none` without support; max_applied_force_N: the largest |force| the master device applied (N);
/// device_faults: the times it faulted.
void WriteTrialsCsv(const StudyOutput& study, std::ostream& out);

/// Table 2 per model as text (the command prints it): rows elapsed time and errors; columns
/// no support and haptic support as mean (SD), the t-test and Wilcoxon p; then a line of the
/// targets the task trials reached and a line of the model's unfelt contact ticks
/// (ModelComparison::unfelt). A comparison that is not comparable() is headed "NOT MEANINGFUL"
/// and its p-values read "n/a".
std::string FormatTable2(const std::vector<ModelComparison>& comparisons);

/// One CSV row per model and measure: model,measure,n,without_mean,without_sd,with_mean,with_sd,
/// mean_difference,t,df,t_test_p,wilcoxon_p,wilcoxon_method,comparable (true|false:
/// ModelComparison::comparable).
void WriteTable2Csv(const std::vector<ModelComparison>& comparisons, std::ostream& out);

/// The warning for a model with unfelt contacts, one line without its newline: "warning: M:
/// U of C ticks in contact with untouchable tissue unfelt (force below half of g(m + δ + d)) in
/// T of N trials with support, deepest unfelt X mm". Empty when the model has none.
std::string UnfeltContactWarning(const ModelComparison& m);

/// The warnings about the master device over every trial, one line each without its newline:
/// "warning: the master device faulted in T of N trials (trials.csv device_faults): after a fault
/// it renders no force for the rest of the trial" and "warning: the master device's force limit (X N, profile
/// P) was reached in T of N trials: the force the operators felt was saturated (trials.csv
/// max_applied_force_N)". None when the device never faulted nor saturated.
std::vector<std::string> DeviceWarnings(const StudySpec& spec, const StudyOutput& study);

/// "warning: M: the task trials reached R1 of N targets without support and R2 of N with; …", one
/// line without its newline, when either condition's task trials missed a target; it says the
/// comparison is not meaningful when one reached none (ModelComparison::comparable). Empty when
/// every target was reached.
std::string UnreachedTargetsWarning(const ModelComparison& m);

/// The study's settings, the comparisons (each model's `targets`: owed, reached_without,
/// reached_with; `comparable`; `unfelt`: trials, trials_with_unfelt, contact_ticks,
/// unfelt_contact_ticks, deepest_unfelt_m; and `device`: trials, max_applied_force_N,
/// trials_at_force_limit, device_faults, trials_with_device_faults), the trial totals and `device`
/// over every trial (with the profile and its max_force_N) as JSON.
void WriteStudySummaryJson(const StudySpec& spec, const StudyOutput& study,
                           const std::vector<ModelComparison>& comparisons, std::ostream& out);

}  // namespace hapnav::sim
