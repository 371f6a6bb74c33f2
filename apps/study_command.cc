#include "apps/study_command.h"

#include <algorithm>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "apps/command_output.h"
#include "apps/plot_runner.h"
#include "apps/progress_bar.h"
#include "apps/usage_error.h"
#include "sim/common/staged_output.h"
#include "sim/io/yaml_reader.h"
#include "sim/study/study_report.h"
#include "sim/study/study_runner.h"
#include "sim/study/study_spec.h"

namespace hapnav::apps {
namespace {

struct StudyFlags {
  std::string study;
  std::string out;    // empty: the study's output.dir
  int operators = 0;  // when operators_option was given; else the study's
  CLI::Option* operators_option = nullptr;
  std::vector<std::string> models;  // empty: the study's
  int threads = 0;                  // 0: every core
  bool no_practice = false;
  bool no_plot = false;
};

sim::StudySpec Load(const StudyFlags& flags) {
  sim::StudySpec spec;
  try {
    spec = sim::LoadStudy(flags.study);
  } catch (const sim::ConfigError& e) {
    throw UsageError(e.what());
  }
  if (flags.operators_option->count() > 0) {
    // The same limit as the file's `operators` key.
    if (const std::string problem = sim::OperatorsProblem(flags.operators); !problem.empty()) {
      throw UsageError("--operators: " + problem);
    }
    spec.operators = flags.operators;
  }
  if (!flags.models.empty()) {
    spec.models.clear();
    for (const std::string& name : flags.models) {
      const auto kind = haptics::ParseForceModelKind(name);
      if (!kind) throw UsageError("--models: unknown force model '" + name + "' (" + haptics::ForceModelNames() + ")");
      if (std::find(spec.models.begin(), spec.models.end(), *kind) == spec.models.end()) spec.models.push_back(*kind);
    }
  }
  if (flags.no_practice) spec.practice = false;
  return spec;
}

int StudyCommand(const StudyFlags& flags) {
  const sim::StudySpec spec = Load(flags);
  if (flags.threads < 0) throw UsageError("--threads: must be >= 0 (0: every core)");
  const int threads = flags.threads > 0 ? flags.threads : std::max(1u, std::thread::hardware_concurrency());
  const std::string dir = flags.out.empty() ? spec.output_dir.string() : flags.out;

  sim::StudyOutput study;
  {
    ProgressBar bar(fmt::format("hapnav study {}", spec.file.stem().string()));
    // Bad input found in a trial (the scenario's files, an unreachable start) is a sim::InputError:
    // exit status 2 (main); anything else is hapnav's own fault, status 1.
    study = sim::RunStudy(spec, threads, [&bar](int done, int total) {
      bar(static_cast<double>(done) / total, fmt::format("{}/{} trials", done, total));
    });
  }
  const std::vector<sim::ModelComparison> table = sim::CompareConditions(spec, study);
  const std::vector<std::string> tables = {"trials.csv", "table2.csv", "summary.json"};
  const std::vector<std::string> plots = {"study_errors.png", "study_time.png"};
  std::vector<std::string> files = tables;
  files.insert(files.end(), plots.begin(), plots.end());
  // Tables and plots are staged and replace the previous ones together (sim/common/staged_output.h).
  std::unique_ptr<sim::StagedOutput> output = OpenOutputDir(dir, files);
  sim::WriteTrialsCsv(study, output->Open("trials.csv"));
  sim::WriteTable2Csv(table, output->Open("table2.csv"));
  sim::WriteStudySummaryJson(spec, study, table, output->Open("summary.json"));
  for (const std::string& name : tables) output->Close(name);
  std::cout << fmt::format("{}: {} operators, {} trials, {} threads\n", spec.file.stem().string(), spec.operators,
                           study.trials.size(), threads);
  std::cout << sim::FormatTable2(table);
  for (const sim::ModelComparison& m : table) {
    for (const std::string& warning : {sim::UnreachedTargetsWarning(m), sim::UnfeltContactWarning(m)}) {
      if (!warning.empty()) std::cerr << "hapnav study: " << warning << '\n';
    }
  }
  for (const std::string& warning : sim::DeviceWarnings(spec, study)) std::cerr << "hapnav study: " << warning << '\n';
  const PlotOutcome plotted =
      flags.no_plot ? PlotOutcome::kNotAsked
                    : DrawPlots("study", *output, StudyPlotScript(),
                                {output->Close("trials.csv").string(), output->staging_dir().string()}, plots);
  output->Commit();
  std::vector<std::string> written = tables;
  if (plotted == PlotOutcome::kDrawn) written.insert(written.end(), plots.begin(), plots.end());
  PrintWritten(*output, written);
  return plotted == PlotOutcome::kFailed ? 1 : 0;
}

}  // namespace

void AddStudyCommand(CLI::App& app, int* exit_code) {
  auto flags = std::make_shared<StudyFlags>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Repeat the paper's user study in simulation: virtual operators move the tool through the master device and "
      "the teleoperation link to targets on the tumour, without and with haptic support, in the two "
      "counterbalanced groups of Table 1. Writes OUT/trials.csv (one row per trial), OUT/table2.csv and "
      "OUT/summary.json (Table 2 per support model: mean, SD, paired t-test and Wilcoxon signed-rank p for errors "
      "and elapsed time; each model's unfelt contact ticks) and the error-bar plots; prints Table 2, and warns on "
      "stderr for a support model with unfelt contact ticks (the tool in untouchable tissue, the force below half "
      "of what the model owes). Exits 2 on a bad study file, naming the file, "
      "line and key. Keys: docs/study.md.");
  cmd->add_option("STUDY", flags->study, "study YAML file (e.g. scenarios/studies/cpa_tumour_study.yaml)")->required();
  cmd->add_option("--out", flags->out, "output directory (default: the study's output.dir)");
  flags->operators_option = cmd->add_option(
      "--operators", flags->operators,
      fmt::format("number of operators, even, 2 to {} as the file's key (default: the study's)", sim::kMaxOperators));
  cmd->add_option("--models", flags->models, "support force models to compare (default: the study's list)")
      ->delimiter(',');
  cmd->add_option("--threads", flags->threads, "worker threads (default 0: every core)");
  cmd->add_flag("--no-practice", flags->no_practice, "skip the practice trials (Table 1, Proc. 1-2)");
  cmd->add_flag("--no-plot", flags->no_plot, "write the tables only, no plots (earlier ones are removed)");
  cmd->callback([flags, exit_code] { *exit_code = StudyCommand(*flags); });
}

}  // namespace hapnav::apps
