#pragma once
// The recording of a live run (`serve --record DIR`, `live --record DIR`): ticks.csv in the run
// format and device.csv streamed into a staged output directory while the loop runs, then
// summary.json (with its `live` member: the loop's timing, the bridge, the watchdog), metrics.csv
// as `compare` writes it and forces.png — whole or not at all (sim/common/staged_output.h).

#include <memory>
#include <string>

#include "sim/common/staged_output.h"
#include "sim/live/live_session.h"
#include "sim/scenario/ticks_csv.h"

namespace hapnav::apps {

class LiveRecording final : public sim::LiveTickSink {
 public:
  explicit LiveRecording(std::string dir) : dir_(std::move(dir)) {}
  /// Opens the staged output directory: an unusable --record is refused (UsageError) before the
  /// loop starts, and a scenario that fails to build writes nothing.
  void Open();
  void Begin(const sim::RunOutput& run) override;
  /// Throws sim::OutputError when device.csv cannot be written (a full disk): the run stops.
  void Tick(const sim::LiveTick& tick) override;
  /// After the run: summary.json, metrics.csv and (with `plot`) forces.png drawn as `command`,
  /// committed; prints what was written. Returns the exit status (1: the plot failed).
  int Finish(const sim::LiveResult& result, const sim::LiveConfig& config, int port, bool plot, const char* command);

 private:
  std::string dir_;
  std::unique_ptr<sim::StagedOutput> output_;
  std::unique_ptr<sim::TicksCsvWriter> ticks_;
  std::ostream* device_ = nullptr;
};

}  // namespace hapnav::apps
