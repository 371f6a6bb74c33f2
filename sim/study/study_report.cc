#include "sim/study/study_report.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "sim/common/number_format.h"

namespace hapnav::sim {
namespace {

ConditionComparison Compare(std::vector<double> without, std::vector<double> with) {
  ConditionComparison c;
  c.without = std::move(without);
  c.with = std::move(with);
  c.without_summary = Summarise(c.without);
  c.with_summary = Summarise(c.with);
  c.t_test = PairedTTest(c.without, c.with);
  c.wilcoxon = WilcoxonSignedRank(c.without, c.with);
  return c;
}

const char* PhaseName(StudyPhase p) { return p == StudyPhase::kPractice ? "practice" : "task"; }

std::string MeanSd(const SampleSummary& s, const char* unit) {
  return fmt::format("{:.2f}{} ({:.2f})", s.mean, unit, s.sd);
}

std::string P(double p) { return p < 0.001 ? std::string("<0.001") : fmt::format("{:.3f}", p); }

void ComparisonJson(const ConditionComparison& c, std::ostream& out) {
  auto summary = [&](const SampleSummary& s) {
    return fmt::format("{{\"mean\": {}, \"sd\": {}, \"min\": {}, \"max\": {}}}", JsonNumber(s.mean), JsonNumber(s.sd),
                       JsonNumber(s.min), JsonNumber(s.max));
  };
  out << fmt::format(
      "{{\"without\": {}, \"with\": {}, \"mean_difference\": {}, \"t\": {}, \"df\": {}, \"t_test_p\": {}, "
      "\"wilcoxon_w_plus\": {}, \"wilcoxon_w_minus\": {}, \"wilcoxon_p\": {}, \"wilcoxon_method\": {}}}",
      summary(c.without_summary), summary(c.with_summary), JsonNumber(c.t_test.mean_difference), JsonNumber(c.t_test.t),
      c.t_test.df, JsonNumber(c.t_test.p_two_sided), JsonNumber(c.wilcoxon.w_plus), JsonNumber(c.wilcoxon.w_minus),
      JsonNumber(c.wilcoxon.p_two_sided), JsonString(std::string(ToString(c.wilcoxon.method))));
}

// The fields of a DeviceSummary, without braces.
std::string DeviceJson(const DeviceSummary& d) {
  return fmt::format(
      "\"trials\": {}, \"max_applied_force_N\": {}, \"trials_at_force_limit\": {}, "
      "\"device_faults\": {}, \"trials_with_device_faults\": {}",
      d.trials, JsonNumber(d.max_applied_force_N), d.trials_at_force_limit, d.device_faults,
      d.trials_with_device_faults);
}

}  // namespace

std::vector<ModelComparison> CompareConditions(const StudySpec& spec, const StudyOutput& study) {
  const auto n = static_cast<std::size_t>(spec.operators);
  std::vector<double> errors_without(n), elapsed_without(n);
  std::vector<int> seen_without(n, 0);
  int completed_without = 0;
  std::int64_t reached_without = 0;
  for (const StudyTrial& t : study.trials) {
    if (t.phase != StudyPhase::kTask || t.support) continue;
    reached_without += t.result.reached_targets;
    const auto i = static_cast<std::size_t>(t.operator_index);
    errors_without[i] = t.result.errors;
    elapsed_without[i] = t.result.elapsed_s;
    ++seen_without[i];
    completed_without += t.result.completed ? 1 : 0;
  }
  for (int s : seen_without) {
    if (s != 1) throw std::invalid_argument("CompareConditions: every operator needs one task trial without support");
  }
  std::vector<ModelComparison> out;
  for (haptics::ForceModelKind kind : spec.models) {
    std::vector<double> errors_with(n), elapsed_with(n);
    std::vector<int> seen(n, 0);
    ModelComparison m;
    m.model = kind;
    m.completed_without = completed_without;
    m.reached_without = reached_without;
    m.targets_owed = static_cast<std::int64_t>(spec.task.task.targets_W.size()) * spec.operators;
    for (const StudyTrial& t : study.trials) {
      if (t.phase != StudyPhase::kTask || !t.support || *t.support != kind) continue;
      const auto i = static_cast<std::size_t>(t.operator_index);
      errors_with[i] = t.result.errors;
      elapsed_with[i] = t.result.elapsed_s;
      ++seen[i];
      m.completed_with += t.result.completed ? 1 : 0;
      m.reached_with += t.result.reached_targets;
    }
    for (int s : seen) {
      if (s != 1)
        throw std::invalid_argument("CompareConditions: every operator needs one task trial per support model");
    }
    for (const StudyTrial& t : study.trials) {
      if (!t.support || *t.support != kind) continue;
      const haptics::UnfeltContactCount& u = t.result.unfelt;
      ++m.unfelt.trials;
      m.unfelt.trials_with_unfelt += u.unfelt_ticks > 0 ? 1 : 0;
      m.unfelt.contact_ticks += u.contact_ticks;
      m.unfelt.unfelt_ticks += u.unfelt_ticks;
      m.unfelt.deepest_unfelt_m = std::max(m.unfelt.deepest_unfelt_m, u.deepest_unfelt_m);
    }
    m.device = SummariseDevice(study, spec.loop.device.profile.max_force_N,
                               [kind](const StudyTrial& t) { return t.support && *t.support == kind; });
    m.errors = Compare(errors_without, errors_with);
    m.elapsed = Compare(elapsed_without, elapsed_with);
    out.push_back(std::move(m));
  }
  return out;
}

void WriteTrialsCsv(const StudyOutput& study, std::ostream& out) {
  out << "operator,group,procedure,order,phase,condition,model,errors,error_time_s,deepest_mm,elapsed_s,"
         "reached_targets,completed,contact_ticks,unfelt_contact_ticks,deepest_unfelt_mm,max_applied_force_N,"
         "device_faults\n";
  for (const StudyTrial& t : study.trials) {
    const TrialResult& r = t.result;
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t.operator_index, t.group,
                       t.procedure, t.order, PhaseName(t.phase), t.support ? "with" : "without",
                       t.support ? std::string(haptics::ToString(*t.support)) : std::string("none"), r.errors,
                       FormatNumber(r.error_time_s), FormatNumber(r.deepest_m * 1e3), FormatNumber(r.elapsed_s),
                       r.reached_targets, r.completed ? 1 : 0, r.unfelt.contact_ticks,
                       t.support ? std::to_string(r.unfelt.unfelt_ticks) : std::string("none"),
                       t.support ? FormatNumber(r.unfelt.deepest_unfelt_m * 1e3) : std::string("none"),
                       FormatNumber(r.max_applied_force_N), r.device_faults);
  }
}

std::string FormatTable2(const std::vector<ModelComparison>& comparisons) {
  std::string s;
  for (const ModelComparison& m : comparisons) {
    const bool meaningful = m.comparable();
    auto p = [&](double value) { return meaningful ? P(value) : std::string("n/a"); };
    s += fmt::format("Table 2 — haptic support: {} (n = {} operators, task trials; p two-sided, paired){}\n",
                     haptics::ToString(m.model), m.errors.t_test.n,
                     meaningful ? "" : " — NOT MEANINGFUL: the task trials of a condition reached no target");
    s += fmt::format("  {:<20} {:>16} {:>16} {:>10} {:>11}\n", "", "no support", "haptic support", "t-test p",
                     "Wilcoxon p");
    s += fmt::format("  {:<20} {:>16} {:>16} {:>10} {:>11}\n", "Elapsed time (s)",
                     MeanSd(m.elapsed.without_summary, ""), MeanSd(m.elapsed.with_summary, ""),
                     p(m.elapsed.t_test.p_two_sided), p(m.elapsed.wilcoxon.p_two_sided));
    s += fmt::format("  {:<20} {:>16} {:>16} {:>10} {:>11}\n", "Number of errors", MeanSd(m.errors.without_summary, ""),
                     MeanSd(m.errors.with_summary, ""), p(m.errors.t_test.p_two_sided),
                     p(m.errors.wilcoxon.p_two_sided));
    s += fmt::format("  Targets reached: {} of {} without support, {} of {} with\n", m.reached_without, m.targets_owed,
                     m.reached_with, m.targets_owed);
    s += fmt::format("  Unfelt contact ticks: {} of {} ticks in contact, in {} of {} trials with support{}\n",
                     m.unfelt.unfelt_ticks, m.unfelt.contact_ticks, m.unfelt.trials_with_unfelt, m.unfelt.trials,
                     m.unfelt.unfelt_ticks > 0 ? fmt::format(", deepest {:.3f} mm", m.unfelt.deepest_unfelt_m * 1e3)
                                               : std::string());
  }
  return s;
}

std::string UnfeltContactWarning(const ModelComparison& m) {
  if (m.unfelt.unfelt_ticks == 0) return {};
  return fmt::format(
      "warning: {}: {} of {} ticks in contact with untouchable tissue unfelt (force below half of g(m + δ + d)) "
      "in {} of {} trials with support, deepest unfelt {:.3f} mm",
      haptics::ToString(m.model), m.unfelt.unfelt_ticks, m.unfelt.contact_ticks, m.unfelt.trials_with_unfelt,
      m.unfelt.trials, m.unfelt.deepest_unfelt_m * 1e3);
}

std::vector<std::string> DeviceWarnings(const StudySpec& spec, const StudyOutput& study) {
  const haptics::DeviceProfile& profile = spec.loop.device.profile;
  const DeviceSummary d = SummariseDevice(study, profile.max_force_N, [](const StudyTrial&) { return true; });
  std::vector<std::string> warnings;
  if (d.device_faults > 0) {
    warnings.push_back(
        fmt::format("warning: the master device faulted in {} of {} trials (trials.csv "
                    "device_faults): after a fault it renders no force for the rest of the trial",
                    d.trials_with_device_faults, d.trials));
  }
  if (d.trials_at_force_limit > 0) {
    warnings.push_back(
        fmt::format("warning: the master device's force limit ({} N, profile {}) was reached in {} of "
                    "{} trials: the force the operators felt was saturated (trials.csv "
                    "max_applied_force_N)",
                    FormatNumber(profile.max_force_N), profile.name, d.trials_at_force_limit, d.trials));
  }
  return warnings;
}

std::string UnreachedTargetsWarning(const ModelComparison& m) {
  if (m.reached_without == m.targets_owed && m.reached_with == m.targets_owed) return {};
  return fmt::format(
      "warning: {}: the task trials reached {} of {} targets without support and {} of {} with{}",
      haptics::ToString(m.model), m.reached_without, m.targets_owed, m.reached_with, m.targets_owed,
      m.comparable() ? "; the comparison counts errors and time of trials that missed some"
                     : "; Table 2 is not meaningful (a condition reached no target: the operators did not do the task; "
                       "see teleop and task in the study file)");
}

void WriteTable2Csv(const std::vector<ModelComparison>& comparisons, std::ostream& out) {
  out << "model,measure,n,without_mean,without_sd,with_mean,with_sd,mean_difference,t,df,t_test_p,wilcoxon_p,"
         "wilcoxon_method,comparable\n";
  for (const ModelComparison& m : comparisons) {
    for (const auto& [name, c] : {std::pair<const char*, const ConditionComparison*>{"elapsed_s", &m.elapsed},
                                  std::pair<const char*, const ConditionComparison*>{"errors", &m.errors}}) {
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", haptics::ToString(m.model), name, c->t_test.n,
                         FormatNumber(c->without_summary.mean), FormatNumber(c->without_summary.sd),
                         FormatNumber(c->with_summary.mean), FormatNumber(c->with_summary.sd),
                         FormatNumber(c->t_test.mean_difference), FormatNumber(c->t_test.t), c->t_test.df,
                         FormatNumber(c->t_test.p_two_sided), FormatNumber(c->wilcoxon.p_two_sided),
                         ToString(c->wilcoxon.method), m.comparable() ? "true" : "false");
    }
  }
}

void WriteStudySummaryJson(const StudySpec& spec, const StudyOutput& study,
                           const std::vector<ModelComparison>& comparisons, std::ostream& out) {
  int errors = 0;
  double simulated_s = 0.0;
  for (const StudyTrial& t : study.trials) {
    errors += t.result.errors;
    simulated_s += t.result.elapsed_s;
  }
  out << "{\n";
  out << fmt::format("  \"study\": {},\n", JsonString(spec.file.stem().string()));
  out << fmt::format("  \"scenario\": {},\n", JsonString(spec.scenario_file.filename().string()));
  out << fmt::format("  \"operators\": {},\n  \"seed\": {},\n  \"practice\": {},\n", spec.operators, spec.seed,
                     spec.practice ? "true" : "false");
  out << fmt::format("  \"trials\": {},\n  \"simulated_s\": {},\n  \"errors_all_trials\": {},\n", study.trials.size(),
                     JsonNumber(simulated_s), errors);
  const haptics::DeviceProfile& profile = spec.loop.device.profile;
  out << fmt::format("  \"device\": {{\"profile\": {}, \"max_force_N\": {}, {}}},\n", JsonString(profile.name),
                     JsonNumber(profile.max_force_N),
                     DeviceJson(SummariseDevice(study, profile.max_force_N, [](const StudyTrial&) { return true; })));
  out << "  \"models\": [\n";
  for (std::size_t i = 0; i < comparisons.size(); ++i) {
    const ModelComparison& m = comparisons[i];
    out << fmt::format("    {{\"model\": {}, \"completed_without\": {}, \"completed_with\": {},\n",
                       JsonString(std::string(haptics::ToString(m.model))), m.completed_without, m.completed_with);
    out << fmt::format(
        "     \"targets\": {{\"owed\": {}, \"reached_without\": {}, \"reached_with\": {}}}, "
        "\"comparable\": {},\n     \"errors\": ",
        m.targets_owed, m.reached_without, m.reached_with, m.comparable() ? "true" : "false");
    ComparisonJson(m.errors, out);
    out << ",\n     \"elapsed_s\": ";
    ComparisonJson(m.elapsed, out);
    out << fmt::format(
        ",\n     \"unfelt\": {{\"trials\": {}, \"trials_with_unfelt\": {}, \"contact_ticks\": {}, "
        "\"unfelt_contact_ticks\": {}, \"deepest_unfelt_m\": {}}}",
        m.unfelt.trials, m.unfelt.trials_with_unfelt, m.unfelt.contact_ticks, m.unfelt.unfelt_ticks,
        m.unfelt.unfelt_ticks > 0 ? JsonNumber(m.unfelt.deepest_unfelt_m) : std::string("null"));
    out << ",\n     \"device\": {" << DeviceJson(m.device) << "}";
    out << (i + 1 < comparisons.size() ? "},\n" : "}\n");
  }
  out << "  ]\n}\n";
}

}  // namespace hapnav::sim
