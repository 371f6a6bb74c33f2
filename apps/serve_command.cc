#include "apps/serve_command.h"

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "apps/live_options.h"
#include "apps/live_recording.h"
#include "apps/usage_error.h"
#include "sim/live/live_session.h"
#include "sim/live/replay_master.h"
#include "sim/scenario/scenario.h"

namespace hapnav::apps {
namespace {

struct ServeFlags {
  std::string scenario;
  std::string record;
  std::string device = "network";
  bool no_plot = false;
  bool port_given = false;
  LiveFlags live;
};

constexpr const char* kCommand = "hapnav serve";

std::string Point(const haptics::Vec3& p) { return fmt::format("[{:.5f}, {:.5f}, {:.5f}]", p.x(), p.y(), p.z()); }

int Serve(const ServeFlags& flags) {
  sim::Scenario scenario;
  try {
    scenario = sim::LoadScenario(flags.scenario);
  } catch (const sim::ConfigError& e) {
    throw UsageError(e.what());
  }
  const DeviceChoice device = ParseDeviceFlag(flags.device, false);
  LiveFlags live = flags.live;
  std::optional<sim::RecordedHand> hand = PrepareMaster(device, flags.port_given, live);
  const sim::LiveConfig config = LiveConfigFrom(live, scenario);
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
  std::optional<LiveRecording> recording;
  if (!flags.record.empty()) {
    recording.emplace(flags.record);
    recording->Open();
  }
  const sim::TrajectorySpec& traj = scenario.trajectory;
  std::cout << fmt::format(
                   "{}: listening on udp {}:{} (device profile {}, forces clamped to {:g} N; watchdog {:g} ms, ramp "
                   "{:g} ms); the handle at D's origin holds the tool tip at {} m (W), motion scale {:g}; the "
                   "scenario's last waypoint {} m is the handle at {} m (D); support model {}{}\n",
                   kCommand, live.host, session->port(), config.device.profile.name, config.device.profile.max_force_N,
                   config.device.watchdog.timeout_s * 1e3, config.device.watchdog.ramp_s * 1e3,
                   Point(session->start_tip_W()), config.link.mapping.motion_scale, Point(traj.points_W.back()),
                   Point(session->DevicePointFor(traj.points_W.back())), haptics::ToString(session->support()),
                   LinkAtStart(config))
            << std::flush;
  // A replay's client starts last, so its clock starts at the loop's first tick (replay_master.h).
  std::optional<sim::ReplayMaster> replay;
  if (hand) {
    std::cout << fmt::format("{}: replaying the hand of {} ({} ticks, {:.3f} s)\n", kCommand, hand->file.string(),
                             hand->rows.size(), hand->duration_s(config.device.period_s))
              << std::flush;
    replay.emplace(std::move(*hand), session->port(), config.device.period_s);
  }

  const sim::LiveResult result = session->Run(
      recording ? &*recording : nullptr, [&signals] { return signals.Poll() != 0; },
      [](std::string_view line) { std::cerr << kCommand << ": " << line << '\n'; });
  signals.Restore();
  replay.reset();
  PrintLiveSummary(result, kCommand, std::cout);
  if (!recording) return 0;
  return recording->Finish(result, config, session->port(), !flags.no_plot && scenario.plots, "serve");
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
      "recording is still written). --device replay:DIR plays the hand of a recording (DIR/device.csv) as the "
      "device instead, over loopback, for as long as the recording unless --exit-after says. Exits 2 on a bad scenario "
      "or option, or a port that cannot be bound.");
  cmd->add_option("SCENARIO", f->scenario, "scenario YAML file")->required();
  AddLiveFlags(*cmd, f->live, "stop after this many seconds of the loop (0: on SIGINT/SIGTERM)");
  cmd->add_option(
      "--record", f->record,
      "write ticks.csv, summary.json, metrics.csv, device.csv and forces.png to this directory (whole or not at all)");
  cmd->add_flag("--no-plot", f->no_plot, "with --record: no forces.png (an earlier one is removed)");
  cmd->add_option(
         "--device", f->device,
         "the master: network (a device on --host:--port) or replay:DIR (the hand of a recording, DIR/device.csv, "
         "played over loopback on a free port unless --port says; the run lasts as long as the recording unless "
         "--exit-after says)")
      ->capture_default_str();
  cmd->callback([f, exit_code, cmd] {
    f->port_given = cmd->count("--port") > 0;
    *exit_code = Serve(*f);
  });
}

}  // namespace hapnav::apps
