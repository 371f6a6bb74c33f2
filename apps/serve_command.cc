#include "apps/serve_command.h"

#include <signal.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "apps/command_output.h"
#include "apps/option_parsing.h"
#include "apps/usage_error.h"
#include "haptics/device_profile.h"
#include "haptics/force_model.h"
#include "sim/common/staged_output.h"
#include "sim/live/live_report.h"
#include "sim/live/live_session.h"
#include "sim/scenario/run_report.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/ticks_csv.h"
#include "sim/study/study_spec.h"

namespace hapnav::apps {
namespace {

struct ServeFlags {
  std::string scenario;
  std::string host = "127.0.0.1";
  int port = 47011;
  double exit_after_s = 0.0;
  std::string record;
  bool no_plot = false;
  std::string profile = "touch";
  std::string support;
  double motion_scale = 0.2;
  double force_scale = 1.0;
  double watchdog_timeout_s = 0.05;
  double watchdog_ramp_s = 0.05;
  double enable_ramp_s = 0.1;
  int rt_priority = 0;
};

constexpr const char* kCommand = "hapnav serve";

// The recording: ticks.csv (the run format) and device.csv streamed into the staging directory,
// opened once the world is built (Open, before the loop) so that a scenario that fails to build
// writes nothing.
class Recording final : public sim::LiveTickSink {
 public:
  Recording(std::string dir, std::vector<std::string> files) : dir_(std::move(dir)), files_(std::move(files)) {}
  /// Opens the staged output directory: an unusable --record is refused before the loop starts.
  void Open() {
    try {
      output_ = std::make_unique<sim::StagedOutput>(dir_, files_);
    } catch (const sim::OutputError& e) {
      throw UsageError(std::string("--record: ") + e.what());
    }
  }
  void Begin(const sim::RunOutput& run) override {
    ticks_ = std::make_unique<sim::TicksCsvWriter>(output_->Open("ticks.csv"));
    ticks_->Begin(run);
    device_ = &output_->Open("device.csv");
    *device_ << sim::DeviceCsvHeader();
  }
  void Tick(const sim::LiveTick& tick) override {
    ticks_->Tick(tick.record, tick.results);
    *device_ << sim::DeviceCsvRow(tick);
    if (!*device_) throw sim::OutputError("device.csv: writing failed");
  }
  sim::StagedOutput& output() { return *output_; }

 private:
  std::string dir_;
  std::vector<std::string> files_;
  std::unique_ptr<sim::StagedOutput> output_;
  std::unique_ptr<sim::TicksCsvWriter> ticks_;
  std::ostream* device_ = nullptr;
};

// SIGINT, SIGTERM and SIGHUP end the run as --exit-after does: they are blocked in every thread
// while the loop runs and taken by the recording thread (sigtimedwait), so the recording is still
// written. Afterwards the mask is restored: a signal while the files are written aborts them
// whole (sim/common/staging_signals.h).
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, &previous_);
  }
  ~StopSignals() { Restore(); }
  void Restore() {
    if (restored_) return;
    restored_ = true;
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  /// The signal that asked to stop, 0 when none has.
  int Poll() {
    const timespec zero{0, 0};
    const int s = sigtimedwait(&set_, nullptr, &zero);
    if (s > 0) received_ = s;
    return received_;
  }

 private:
  sigset_t set_, previous_;
  bool restored_ = false;
  int received_ = 0;
};

sim::LiveConfig ConfigFrom(const ServeFlags& f, const sim::Scenario& scenario) {
  RequireNonNegative("--exit-after", f.exit_after_s);
  if (f.port < 0 || f.port > 65535) throw UsageError(fmt::format("--port: must be in [0, 65535], got {}", f.port));
  if (!(f.motion_scale >= sim::kMinMotionScale && f.motion_scale <= sim::kMaxMotionScale)) {
    throw UsageError(fmt::format("--motion-scale: must be in [{:g}, {:g}] (1:100 to 1:1), got {}", sim::kMinMotionScale,
                                 sim::kMaxMotionScale, f.motion_scale));
  }
  if (!(f.force_scale >= 0 && f.force_scale <= 100)) {
    throw UsageError(fmt::format("--force-scale: must be in [0, 100], got {}", f.force_scale));
  }
  RequirePositive("--watchdog-timeout", f.watchdog_timeout_s);
  RequireNonNegative("--watchdog-ramp", f.watchdog_ramp_s);
  RequireNonNegative("--enable-ramp", f.enable_ramp_s);
  if (f.rt_priority < 0 || f.rt_priority > 99) {
    throw UsageError(fmt::format("--rt-priority: must be in [0, 99] (0: normal scheduling), got {}", f.rt_priority));
  }
  sim::LiveConfig c;
  c.device.host = f.host;
  c.device.port = f.port;
  try {
    sim::UdpSocket::Peer(f.host, 0);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--host: ") + e.what());
  }
  try {
    c.device.profile = haptics::FindDeviceProfile(f.profile);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--profile: ") + e.what());
  }
  c.device.watchdog.timeout_s = f.watchdog_timeout_s;
  c.device.watchdog.ramp_s = f.watchdog_ramp_s;
  c.device.watchdog.enable_ramp_s = f.enable_ramp_s;
  c.link.mapping.motion_scale = f.motion_scale;
  c.link.mapping.force_scale = f.force_scale;
  c.duration_s = f.exit_after_s;
  c.realtime_priority = f.rt_priority;
  if (!f.support.empty()) {
    const auto kind = haptics::ParseForceModelKind(f.support);
    if (!kind) throw UsageError("--support: unknown model '" + f.support + "' (" + haptics::ForceModelNames() + ")");
    const std::vector<haptics::ForceModelKind> listed =
        scenario.models.empty()
            ? std::vector<haptics::ForceModelKind>(haptics::AllForceModels().begin(), haptics::AllForceModels().end())
            : scenario.models;
    if (std::find(listed.begin(), listed.end(), *kind) == listed.end()) {
      throw UsageError(fmt::format("--support: {} is not one of the models {} lists (haptics.models)", f.support,
                                   scenario.file.string()));
    }
    c.support = *kind;
  }
  return c;
}

std::string Point(const haptics::Vec3& p) { return fmt::format("[{:.5f}, {:.5f}, {:.5f}]", p.x(), p.y(), p.z()); }

void PrintSummary(const sim::LiveResult& r, std::ostream& out) {
  const sim::LoopTimingSummary& t = r.timing;
  const sim::BridgeCounters& d = r.device;
  out << fmt::format(
      "{}: {} ticks in {:.3f} s; loop period p50 {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms; {} overruns, "
      "{} periods skipped ({})\n",
      kCommand, t.ticks, t.wall_s, t.period_p50_s * 1e3, t.period_p99_s * 1e3, t.period_max_s * 1e3, t.overruns,
      t.skipped_periods, r.scheduling);
  out << fmt::format(
      "  device: {} datagrams, {} accepted, {} refused{}; {} commands sent; watchdog trips {}; "
      "largest force sent {:.4f} N; final state {}\n",
      d.datagrams, d.accepted, d.refused_total(),
      d.last_refusal == sim::Refusal::kNone
          ? std::string()
          : fmt::format(" (last: {}: {})", sim::ToString(d.last_refusal), d.last_detail.text()),
      d.sent, r.watchdog_trips, r.max_sent_force_N, sim::ToString(r.final_state));
  out << fmt::format("  slave: {} contact events, tracking of the device's target max {:.4f} mm, rms {:.4f} mm\n",
                     r.run.contacts.size(), r.run.tracking.max_m * 1e3, r.run.tracking.rms_m * 1e3);
  if (r.dropped_records > 0) {
    out << fmt::format("  warning: {} ticks were not recorded (the recording fell behind)\n", r.dropped_records);
  }
}

int Serve(const ServeFlags& flags) {
  sim::Scenario scenario;
  try {
    scenario = sim::LoadScenario(flags.scenario);
  } catch (const sim::ConfigError& e) {
    throw UsageError(e.what());
  }
  const sim::LiveConfig config = ConfigFrom(flags, scenario);
  // Blocked before any thread starts (threads inherit the mask).
  StopSignals signals;
  std::unique_ptr<sim::LiveSession> session;
  try {
    session = std::make_unique<sim::LiveSession>(scenario, config);
  } catch (const std::system_error& e) {
    // No such local address: the host's fault; anything else (in use, no permission): the port's.
    const bool host = e.code() == std::errc::address_not_available;
    throw UsageError(std::string(host ? "--host" : "--port") + ": " + e.what());
  }
  std::vector<std::string> tables = {"ticks.csv", "device.csv", "summary.json", "metrics.csv"};
  std::vector<std::string> files = tables;
  files.push_back("forces.png");
  std::optional<Recording> recording;
  if (!flags.record.empty()) {
    recording.emplace(flags.record, files);
    recording->Open();
  }
  const sim::TrajectorySpec& traj = scenario.trajectory;
  std::cout << fmt::format(
                   "{}: listening on udp {}:{} (device profile {}, forces clamped to {:g} N; watchdog {:g} ms, ramp "
                   "{:g} ms); the handle at D's origin holds the tool tip at {} m (W), motion scale {:g}; the "
                   "scenario's last waypoint {} m is the handle at {} m (D); support model {}\n",
                   kCommand, flags.host, session->port(), config.device.profile.name, config.device.profile.max_force_N,
                   config.device.watchdog.timeout_s * 1e3, config.device.watchdog.ramp_s * 1e3,
                   Point(session->start_tip_W()), config.link.mapping.motion_scale, Point(traj.points_W.back()),
                   Point(session->DevicePointFor(traj.points_W.back())), haptics::ToString(session->support()))
            << std::flush;

  const sim::LiveResult result = session->Run(
      recording ? &*recording : nullptr, [&signals] { return signals.Poll() != 0; },
      [](std::string_view line) { std::cerr << kCommand << ": " << line << '\n'; });
  signals.Restore();
  PrintSummary(result, std::cout);
  if (!recording) return 0;

  sim::StagedOutput& output = recording->output();
  sim::WriteSummaryJson(result.run, output.Open("summary.json"),
                        [&](std::ostream& out) { sim::WriteLiveSummary(result, config, session->port(), out); });
  sim::WriteModelMetricsCsv(result.run, output.Open("metrics.csv"));
  for (const std::string& name : tables) output.Close(name);
  const PlotOutcome plotted =
      flags.no_plot || !scenario.plots ? PlotOutcome::kNotAsked : PlotForces("serve", output, "ticks.csv");
  output.Commit();
  if (plotted == PlotOutcome::kDrawn) tables.push_back("forces.png");
  PrintWritten(output, tables);
  return plotted == PlotOutcome::kFailed ? 1 : 0;
}

}  // namespace

void AddServeCommand(CLI::App& app, int* exit_code) {
  auto f = std::make_shared<ServeFlags>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Run a scenario live with a real master device on the network: the slave arm and the scenario's force models "
      "on a 1 kHz real-time thread, the master pose from UDP datagrams (CRTK names: measured_cp, measured_cv, "
      "buttons) through the study's teleoperation mapping, the support model's force sent back (servo_cf, "
      "operating_state), clamped to the device profile, ramped to zero by the watchdog when valid datagrams stop. "
      "The message contract: docs/device.md; a reference client: scripts/device_client.py. Prints the loop's "
      "period p50/p99/max and overruns. With --record DIR writes DIR/ticks.csv and DIR/summary.json in the run "
      "format, DIR/metrics.csv as `compare` writes it, DIR/device.csv and DIR/forces.png. Ends after --exit-after "
      "seconds, or on SIGINT/SIGTERM (the "
      "recording is still written). Exits 2 on a bad scenario or option, or a port that cannot be bound.");
  cmd->add_option("SCENARIO", f->scenario, "scenario YAML file")->required();
  cmd->add_option("--host", f->host, "IPv4 address to bind (0.0.0.0: every interface)")->capture_default_str();
  cmd->add_option("--port", f->port, "UDP port to bind (0: a free one, printed)")->capture_default_str();
  cmd->add_option("--exit-after", f->exit_after_s, "stop after this many seconds of the loop (0: on SIGINT/SIGTERM)")
      ->capture_default_str();
  cmd->add_option(
      "--record", f->record,
      "write ticks.csv, summary.json, metrics.csv, device.csv and forces.png to this directory (whole or not at all)");
  cmd->add_flag("--no-plot", f->no_plot, "with --record: no forces.png (an earlier one is removed)");
  cmd->add_option("--profile", f->profile, "device profile whose max force clamps the force sent (docs/device.md)")
      ->capture_default_str();
  cmd->add_option("--support", f->support,
                  "the force model whose force goes to the device (default: the first the scenario lists)");
  cmd->add_option("--motion-scale", f->motion_scale, "slave motion per master motion (0.2 is the study's 1:5)")
      ->capture_default_str();
  cmd->add_option("--force-scale", f->force_scale, "master force per slave force")->capture_default_str();
  cmd->add_option("--watchdog-timeout", f->watchdog_timeout_s,
                  "seconds without a valid datagram before the force ramps down")
      ->capture_default_str();
  cmd->add_option("--watchdog-ramp", f->watchdog_ramp_s, "seconds the force takes from full to zero then")
      ->capture_default_str();
  cmd->add_option("--enable-ramp", f->enable_ramp_s, "seconds the force takes from zero to full after enabling")
      ->capture_default_str();
  cmd->add_option("--rt-priority", f->rt_priority,
                  "SCHED_FIFO priority of the loop thread, 1-99 (needs CAP_SYS_NICE; refused: normal scheduling, "
                  "said in summary.json); 0: normal scheduling")
      ->capture_default_str();
  cmd->callback([f, exit_code] { *exit_code = Serve(*f); });
}

}  // namespace hapnav::apps
