#include "apps/live_options.h"

#include <algorithm>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "apps/option_parsing.h"
#include "apps/usage_error.h"
#include "haptics/device_profile.h"
#include "haptics/force_model.h"
#include "sim/study/study_spec.h"

namespace hapnav::apps {

void AddLiveFlags(CLI::App& cmd, LiveFlags& f, const std::string& exit_after_help) {
  cmd.add_option("--host", f.host, "IPv4 address to bind (0.0.0.0: every interface)")->capture_default_str();
  cmd.add_option("--port", f.port, "UDP port to bind (0: a free one, printed)")->capture_default_str();
  cmd.add_option("--exit-after", f.exit_after_s, exit_after_help)->capture_default_str();
  cmd.add_option("--profile", f.profile, "device profile whose max force clamps the force sent (docs/device.md)")
      ->capture_default_str();
  cmd.add_option("--support", f.support,
                 "the force model whose force goes to the device (default: the first the scenario lists)");
  cmd.add_option("--motion-scale", f.motion_scale, "slave motion per master motion (0.2 is the study's 1:5)")
      ->capture_default_str();
  cmd.add_option("--force-scale", f.force_scale, "master force per slave force")->capture_default_str();
  cmd.add_option("--watchdog-timeout", f.watchdog_timeout_s,
                 "seconds without a valid datagram before the force ramps down")
      ->capture_default_str();
  cmd.add_option("--watchdog-ramp", f.watchdog_ramp_s, "seconds the force takes from full to zero then")
      ->capture_default_str();
  cmd.add_option("--enable-ramp", f.enable_ramp_s, "seconds the force takes from zero to full after enabling")
      ->capture_default_str();
  cmd.add_option("--rt-priority", f.rt_priority,
                 "SCHED_FIFO priority of the loop thread, 1-99 (needs CAP_SYS_NICE; refused: normal scheduling, "
                 "said in summary.json); 0: normal scheduling")
      ->capture_default_str();
  cmd.add_option("--latency", f.latency_s,
                 fmt::format("one-way latency of both teleoperation channels from the start, s (0 to {:g}; a script or "
                             "the window's slider changes it while running)",
                             sim::LiveConfig{}.max_latency_s))
      ->capture_default_str();
  cmd.add_flag("--passivity", f.passivity,
               "start with the passivity controller on (Hannaford & Ryu's, its damping bounded by the device profile; "
               "docs/live.md)");
}

sim::LiveConfig LiveConfigFrom(const LiveFlags& f, const sim::Scenario& scenario) {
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
  if (!(f.latency_s >= 0 && f.latency_s <= c.max_latency_s)) {
    throw UsageError(
        fmt::format("--latency: must be in [0, {:g}] (the one-way latency, s), got {}", c.max_latency_s, f.latency_s));
  }
  c.link.master_to_slave.latency_s = c.link.slave_to_master.latency_s = f.latency_s;
  c.link.passivity.controller_enabled = f.passivity;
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

std::string LinkAtStart(const sim::LiveConfig& config) {
  std::string out;
  // The latency the channels run, in whole ticks (summary.json's live.latency_s).
  const sim::TeleopChannelConfig& m2s = config.link.master_to_slave;
  if (const int ticks = m2s.LatencyTicks(); ticks > 0)
    out += fmt::format(", latency {:g} ms one way", ticks * m2s.period_s * 1e3);
  if (config.link.passivity.controller_enabled) out += ", passivity controller on";
  return out;
}

DeviceChoice ParseDeviceFlag(const std::string& value, bool mouse_allowed) {
  constexpr std::string_view kReplay = "replay:";
  DeviceChoice d;
  if (value == "network") return d;
  if (mouse_allowed && value == "mouse") {
    d.kind = DeviceChoice::Kind::kMouse;
    return d;
  }
  if (value.rfind(kReplay, 0) == 0) {
    d.kind = DeviceChoice::Kind::kReplay;
    d.replay = value.substr(kReplay.size());
    if (d.replay.empty()) throw UsageError("--device: replay: needs a recording's directory, e.g. replay:out/rec");
    return d;
  }
  throw UsageError(
      fmt::format("--device: expected {}network or replay:DIR, got '{}'", mouse_allowed ? "mouse, " : "", value));
}

std::optional<sim::RecordedHand> PrepareMaster(const DeviceChoice& device, bool port_given, LiveFlags& flags) {
  if (device.loopback() && !port_given) flags.port = 0;
  if (device.kind != DeviceChoice::Kind::kReplay) return std::nullopt;
  const sim::NetworkDeviceConfig bridge;
  sim::RecordedHand hand = sim::LoadRecordedHand(device.replay, bridge.max_position_m, bridge.max_speed_m_per_s);
  if (flags.exit_after_s == 0) flags.exit_after_s = hand.duration_s(bridge.period_s);
  return hand;
}

void PrintLiveSummary(const sim::LiveResult& r, const char* command, std::ostream& out) {
  const sim::LoopTimingSummary& t = r.timing;
  const sim::BridgeCounters& d = r.device;
  out << fmt::format(
      "{}: {} ticks in {:.3f} s; loop period p50 {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms; {} overruns, "
      "{} periods skipped ({})\n",
      command, t.ticks, t.wall_s, t.period_p50_s * 1e3, t.period_p99_s * 1e3, t.period_max_s * 1e3, t.overruns,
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

}  // namespace hapnav::apps
