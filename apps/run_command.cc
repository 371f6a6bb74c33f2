#include "apps/run_command.h"

#include <iostream>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "apps/command_output.h"
#include "apps/progress_bar.h"
#include "apps/run_timings.h"
#include "apps/usage_error.h"
#include "sim/common/staged_output.h"
#include "sim/io/yaml_reader.h"
#include "sim/scenario/run_report.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"
#include "sim/scenario/ticks_csv.h"

namespace hapnav::apps {
namespace {

struct RunFlags {
  std::string scenario;
  std::string out;  // empty: the scenario's output.dir
  bool no_plot = false;
  bool timings = false;  // print the setup's and the loop's wall-clock times after the summary
  bool strict = false;   // exit kExitNotFollowed when the trajectory was not followed or the arm did not settle
};

// `--strict`: the run completed and wrote its outputs, but the tool did not follow its trajectory
// within run.tracking_tolerance or the arm did not settle (docs/scenarios.md "Exit statuses").
constexpr int kExitNotFollowed = 3;

sim::Scenario Load(const std::string& file) {
  try {
    return sim::LoadScenario(file);
  } catch (const sim::ConfigError& e) {
    throw UsageError(e.what());
  }
}

// ticks.csv streamed into the command's staging directory as the run goes (sim/scenario/ticks_csv.h). The
// output directory is opened once the world is built and the arm placed (TickSink::Begin), so a
// scenario that fails to build creates no directory and writes nothing; an exception or a signal
// after that removes the staging directory and leaves the previous output whole
// (sim/common/staged_output.h).
class StagedTicks final : public sim::TickSink {
 public:
  StagedTicks(std::string dir, std::vector<std::string> files) : dir_(std::move(dir)), files_(std::move(files)) {}

  void Begin(const sim::RunOutput& run) override {
    output_ = OpenOutputDir(dir_, files_);
    writer_ = std::make_unique<sim::TicksCsvWriter>(output_->Open("ticks.csv"));
    writer_->Begin(run);
  }
  void Tick(const sim::TickRecord& tick, std::span<const haptics::ForceResult> results) override {
    writer_->Tick(tick, results);
  }
  /// The output the run was streamed into (null before Begin).
  std::unique_ptr<sim::StagedOutput> TakeOutput() { return std::move(output_); }

 private:
  std::string dir_;
  std::vector<std::string> files_;
  std::unique_ptr<sim::StagedOutput> output_;
  std::unique_ptr<sim::TicksCsvWriter> writer_;
};

// Bad input found while building the world (a file that fails to load, a name that matches
// nothing, an unreachable first target) is a sim::InputError: exit status 2 (main). Anything else
// is hapnav's own fault: status 1.
sim::RunOutput Run(const sim::Scenario& scenario, const char* command, sim::TickSink& sink, RunTimings* timings) {
  const std::string label = fmt::format("hapnav {} {}", command, scenario.file.stem().string());
  sim::SetupListener also;
  if (timings) also = [timings](const std::string& step, int, int) { timings->StepBegins(step); };
  SetupProgressLine setup(label, also);  // the world's build, until tick 1
  ProgressBar bar(label);
  sim::RunOutput out = sim::RunScenario(scenario, sink, [&bar, &setup, timings](double f) {
    setup.Finish();
    if (timings) timings->LoopBegins();
    bar(f);
  });
  if (timings) timings->LoopEnds();
  return out;
}

void PrintSummary(const sim::RunOutput& r, std::ostream& out) {
  out << fmt::format(
      "{}: {} ticks ({:.3f} s simulated), tracking error max {:.4f} mm (tolerance {:g} mm), rms "
      "{:.4f} mm, {} contact events\n",
      r.scenario_name, r.tick_count, r.duration_s, r.tracking.max_m * 1e3, r.tracking.tolerance_m * 1e3,
      r.tracking.rms_m * 1e3, r.contacts.size());
  out << fmt::format(
      "  held {:.3f} s after the trajectory's end: {} ({:.4f} mm from the last waypoint, settle tolerance "
      "{:g} mm)\n",
      r.hold.hold_s, r.hold.settled ? "settled" : "not settled", r.hold.final_distance_m * 1e3,
      r.hold.settle_tolerance_m * 1e3);
  constexpr std::size_t kListed = 5;  // the full list is in summary.json
  for (std::size_t i = 0; i < r.contacts.size() && i < kListed; ++i) {
    const sim::ContactEvent& e = r.contacts[i];
    out << fmt::format("  contact {}: {:.3f} s – {:.3f} s, deepest {:.3f} mm\n", e.tissue, e.start_s, e.end_s,
                       e.deepest_m * 1e3);
  }
  if (r.contacts.size() > kListed) out << fmt::format("  … {} more in summary.json\n", r.contacts.size() - kListed);
  // "unfelt": unfelt contact ticks of the ticks in contact (haptics/unfelt_contact.h).
  out << fmt::format("{:<15} {:>8} {:>9} {:>11} {:>12} {:>9} {:>13}\n", "model", "peak N", "onset mm", "jump N/mm",
                     "jitter °/mm", "contacts", "unfelt ticks");
  for (const sim::ModelRun& m : r.models) {
    const auto& rm = m.metrics;
    out << fmt::format("{:<15} {:>8.4f} {:>9} {:>11.4f} {:>12.3f} {:>9} {:>13}\n", haptics::ToString(m.kind), rm.peak_N,
                       rm.onset_mm ? fmt::format("{:.3f}", *rm.onset_mm) : "none", rm.jump_N_per_mm,
                       rm.jitter_deg_per_mm, sim::MaxContacts(m),
                       fmt::format("{}/{}", m.unfelt.unfelt_ticks, m.unfelt.contact_ticks));
  }
}

int RunCommand(const RunFlags& flags, bool compare) {
  const char* command = compare ? "compare" : "run";
  std::optional<RunTimings> timings;
  if (flags.timings) timings.emplace();  // from here: reading the scenario file counts as setup
  sim::Scenario scenario = Load(flags.scenario);
  if (compare) scenario.models.assign(haptics::AllForceModels().begin(), haptics::AllForceModels().end());
  const std::string dir =
      !flags.out.empty() ? flags.out : (compare ? scenario.output_dir / "compare" : scenario.output_dir).string();
  std::vector<std::string> tables = {"ticks.csv", "summary.json"};
  if (compare) tables.push_back("metrics.csv");
  std::vector<std::string> files = tables;
  files.push_back("forces.png");
  // Everything goes to the staging directory — ticks.csv row by row during the run, then the
  // summary and the plot; the files replace the previous ones together once the plot is done
  // (sim/common/staged_output.h).
  StagedTicks sink(dir, files);
  const sim::RunOutput run = Run(scenario, command, sink, timings ? &*timings : nullptr);
  std::unique_ptr<sim::StagedOutput> output = sink.TakeOutput();
  for (const sim::ClickRecord& c : run.clicks)
    std::cerr << "hapnav " << command << ": " << sim::DescribeClick(c) << '\n';
  sim::WriteSummaryJson(run, output->Open("summary.json"));
  if (compare) sim::WriteModelMetricsCsv(run, output->Open("metrics.csv"));
  for (const std::string& name : tables) output->Close(name);
  PrintSummary(run, std::cout);
  if (timings) timings->Print(std::cout, run.tick_count, run.duration_s);
  for (const sim::ModelRun& m : run.models) {
    const std::string warning = sim::UnfeltContactWarning(m);
    if (!warning.empty()) std::cerr << "hapnav " << command << ": " << warning << '\n';
  }
  bool followed = true;
  for (const std::string& warning : {sim::TrackingWarning(run), sim::SettleWarning(run)}) {
    if (warning.empty()) continue;
    std::cerr << "hapnav " << command << ": " << warning << '\n';
    followed = false;
  }
  const bool plot = !flags.no_plot && scenario.plots;
  const PlotOutcome plotted = plot ? PlotForces(command, *output, "ticks.csv") : PlotOutcome::kNotAsked;
  output->Commit();
  if (plotted == PlotOutcome::kDrawn) tables.push_back("forces.png");
  PrintWritten(*output, tables);
  if (plotted == PlotOutcome::kFailed) return 1;
  return flags.strict && !followed ? kExitNotFollowed : 0;
}

void AddCommand(CLI::App& app, int* exit_code, bool compare) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* cmd =
      compare ? app.add_subcommand(
                    "compare",
                    "Run a scenario with all eight force models (whatever it lists) and compare them, as the paper's "
                    "Fig. 6: writes OUT/metrics.csv (per model: jump_N_per_mm, jitter_deg_per_mm, onset_mm, peak_N, "
                    "contacts, contact_ticks, unfelt_contact_ticks), OUT/summary.json, OUT/ticks.csv and "
                    "OUT/forces.png. Warns on stderr for every model with unfelt contact ticks. Exits 2 on a bad "
                    "scenario, naming the file, line and key. Keys: docs/scenarios.md.")
              : app.add_subcommand(
                    "run",
                    "Run a scenario in the Bullet world at 1 kHz: the slave arm follows the trajectory (IK + joint "
                    "PD control) and every listed force model reads the untouchable field at the tool pose. Writes "
                    "OUT/ticks.csv (one row per tick), OUT/summary.json (tracking error, per-model metrics, contact "
                    "events) and OUT/forces.png. Warns on stderr, per model, when the tool's surface was in "
                    "untouchable tissue with the model's force below half of what it owes (unfelt_contact_ticks, "
                    "docs/force-models.md), and when the tool did not follow its trajectory or did not settle. Exits 2 "
                    "on a bad scenario, naming the file, line and key (an unreachable first waypoint too).");
  cmd->add_option("SCENARIO", flags->scenario, "scenario YAML file")->required();
  cmd->add_option("--out", flags->out,
                  compare ? "output directory (default: the scenario's output.dir/compare)"
                          : "output directory (default: the scenario's output.dir)");
  cmd->add_flag("--no-plot", flags->no_plot, "write the tables only, no forces.png (an earlier one is removed)");
  cmd->add_flag("--timings", flags->timings,
                "after the summary, print how long each setup step and the tick loop took (wall clock; the output "
                "files do not change)");
  cmd->add_flag("--strict", flags->strict,
                "exit 3 (after writing everything) when the tool did not follow its trajectory within "
                "run.tracking_tolerance or the arm did not settle at its last waypoint (both are warned of on "
                "stderr either way)");
  cmd->callback([flags, exit_code, compare] { *exit_code = RunCommand(*flags, compare); });
}

}  // namespace

void AddRunCommand(CLI::App& app, int* exit_code) { AddCommand(app, exit_code, false); }
void AddCompareCommand(CLI::App& app, int* exit_code) { AddCommand(app, exit_code, true); }

}  // namespace hapnav::apps
