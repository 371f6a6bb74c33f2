#include "apps/live_recording.h"

#include <ostream>
#include <vector>

#include "apps/command_output.h"
#include "apps/usage_error.h"
#include "sim/live/live_report.h"
#include "sim/scenario/run_report.h"

namespace hapnav::apps {
namespace {

const std::vector<std::string> kTables = {"ticks.csv", "device.csv", "summary.json", "metrics.csv"};

}  // namespace

void LiveRecording::Open() {
  std::vector<std::string> files = kTables;
  files.push_back("forces.png");
  try {
    output_ = std::make_unique<sim::StagedOutput>(dir_, files);
  } catch (const sim::OutputError& e) {
    throw UsageError(std::string("--record: ") + e.what());
  }
}

void LiveRecording::Begin(const sim::RunOutput& run) {
  ticks_ = std::make_unique<sim::TicksCsvWriter>(output_->Open("ticks.csv"));
  ticks_->Begin(run);
  device_ = &output_->Open("device.csv");
  *device_ << sim::DeviceCsvHeader();
}

void LiveRecording::Tick(const sim::LiveTick& tick) {
  ticks_->Tick(tick.record, tick.results);
  *device_ << sim::DeviceCsvRow(tick);
  if (!*device_) throw sim::OutputError("device.csv: writing failed");
}

int LiveRecording::Finish(const sim::LiveResult& result, const sim::LiveConfig& config, int port, bool plot,
                          const char* command) {
  sim::StagedOutput& output = *output_;
  sim::WriteSummaryJson(result.run, output.Open("summary.json"),
                        [&](std::ostream& out) { sim::WriteLiveSummary(result, config, port, out); });
  sim::WriteModelMetricsCsv(result.run, output.Open("metrics.csv"));
  for (const std::string& name : kTables) output.Close(name);
  const PlotOutcome plotted = plot ? PlotForces(command, output, "ticks.csv") : PlotOutcome::kNotAsked;
  output.Commit();
  std::vector<std::string> written = kTables;
  if (plotted == PlotOutcome::kDrawn) written.push_back("forces.png");
  PrintWritten(output, written);
  return plotted == PlotOutcome::kFailed ? 1 : 0;
}

}  // namespace hapnav::apps
