#include "sim/live/live_report.h"

#include <cmath>

#include <fmt/format.h>

#include "sim/common/number_format.h"

namespace hapnav::sim {

void WriteLiveSummary(const LiveResult& r, const LiveConfig& config, int port, std::ostream& out) {
  const LoopTimingSummary& t = r.timing;
  const BridgeCounters& d = r.device;
  const WatchdogConfig& wd = config.device.watchdog;
  out << "  \"live\": {\n";
  out << "    \"deterministic\": false,\n";
  out << "    \"support_model\": " << JsonString(std::string(haptics::ToString(r.support))) << ",\n";
  out << "    \"motion_scale\": " << JsonNumber(config.link.mapping.motion_scale) << ",\n";
  out << "    \"force_scale\": " << JsonNumber(config.link.mapping.force_scale) << ",\n";
  // The link the run started with (link_changes says what changed while running).
  const TeleopChannelConfig& m2s = config.link.master_to_slave;
  out << "    \"latency_s\": " << JsonNumber(m2s.LatencyTicks() * m2s.period_s) << ",\n";
  out << "    \"passivity\": " << (config.link.passivity.controller_enabled ? "true" : "false") << ",\n";
  out << "    \"dropped_records\": " << r.dropped_records << ",\n";
  out << "    \"master_energy_J\": " << JsonNumber(r.master_energy_J) << ",\n";
  out << "    \"loop\": {\"period_s\": " << JsonNumber(t.period_s) << ", \"ticks\": " << t.ticks
      << ", \"period_p50_s\": " << JsonNumber(t.period_p50_s) << ", \"period_p99_s\": " << JsonNumber(t.period_p99_s)
      << ", \"period_max_s\": " << JsonNumber(t.period_max_s) << ", \"period_mean_s\": " << JsonNumber(t.period_mean_s)
      << ", \"work_p50_s\": " << JsonNumber(t.work_p50_s) << ", \"work_p99_s\": " << JsonNumber(t.work_p99_s)
      << ", \"work_max_s\": " << JsonNumber(t.work_max_s) << ", \"overruns\": " << t.overruns
      << ", \"skipped_periods\": " << t.skipped_periods << ", \"wall_s\": " << JsonNumber(t.wall_s)
      << ", \"scheduling\": " << JsonString(r.scheduling)
      << ", \"realtime_priority\": " << (r.realtime_priority ? "true" : "false") << "},\n";
  out << "    \"device\": {\"host\": " << JsonString(config.device.host) << ", \"port\": " << port
      << ", \"profile\": " << JsonString(config.device.profile.name)
      << ", \"max_force_N\": " << JsonNumber(config.device.profile.max_force_N)
      << ", \"watchdog\": {\"timeout_s\": " << JsonNumber(wd.timeout_s) << ", \"ramp_s\": " << JsonNumber(wd.ramp_s)
      << ", \"enable_ramp_s\": " << JsonNumber(wd.enable_ramp_s) << ", \"trips\": " << r.watchdog_trips << "}"
      << ", \"final_state\": " << JsonString(std::string(ToString(r.final_state))) << ", \"datagrams\": " << d.datagrams
      << ", \"accepted\": " << d.accepted << ", \"refused\": {";
  for (std::size_t i = 1; i < kRefusalKinds; ++i) {
    out << (i > 1 ? ", " : "") << JsonString(std::string(ToString(static_cast<Refusal>(i)))) << ": " << d.refused[i];
  }
  out << "}, \"refused_total\": " << d.refused_total() << ", \"last_refusal\": ";
  if (d.last_refusal == Refusal::kNone) {
    out << "null";
  } else {
    out << "{\"reason\": " << JsonString(std::string(ToString(d.last_refusal)))
        << ", \"detail\": " << JsonString(std::string(d.last_detail.text()))
        << ", \"t_s\": " << JsonNumber(d.last_refusal_s) << "}";
  }
  out << ", \"sent\": " << d.sent << ", \"send_failures\": " << d.send_failures
      << ", \"non_finite_commands\": " << d.non_finite_commands << ", \"saturated_commands\": " << d.saturated_commands
      << ", \"peer_changes\": " << d.peer_changes << ", \"longest_gap_s\": " << JsonNumber(d.longest_gap_s)
      << ", \"max_sent_force_N\": " << JsonNumber(r.max_sent_force_N) << ", \"clutch_ticks\": " << r.clutch_ticks
      << ", \"coag_ticks\": " << r.coag_ticks << "},\n";
  out << "    \"events\": [";
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const BridgeEvent& e = r.events[i];
    out << (i ? ",\n" : "\n") << "      {\"t_s\": " << JsonNumber(e.t_s)
        << ", \"from\": " << JsonString(std::string(ToString(e.from)))
        << ", \"to\": " << JsonString(std::string(ToString(e.to))) << ", \"state_age_s\": " << JsonNumber(e.state_age_s)
        << "}";
  }
  out << (r.events.empty() ? "],\n" : "\n    ],\n");
  out << "    \"model_changes\": [";
  for (std::size_t i = 0; i < r.model_changes.size(); ++i) {
    const ModelChange& c = r.model_changes[i];
    out << (i ? ", " : "") << "{\"t_s\": " << JsonNumber(c.t_s) << ", \"aura_m\": " << JsonNumber(c.aura_m)
        << ", \"stiffness_N_per_m\": " << JsonNumber(c.stiffness_N_per_m)
        << ", \"layout\": " << JsonString(std::string(haptics::ToString(c.layout)))
        << ", \"margin_m\": " << JsonNumber(c.margin_m) << "}";
  }
  out << "],\n";
  out << "    \"link_changes\": [";
  for (std::size_t i = 0; i < r.link_changes.size(); ++i) {
    const LinkChange& c = r.link_changes[i];
    out << (i ? ", " : "") << "{\"t_s\": " << JsonNumber(c.t_s) << ", \"profile\": " << JsonString(c.profile)
        << ", \"max_force_N\": " << JsonNumber(c.max_force_N) << ", \"latency_s\": " << JsonNumber(c.latency_s)
        << ", \"passivity\": " << (c.passivity ? "true" : "false") << "}";
  }
  out << "],\n";
  out << "    \"profile_refusals\": " << r.profile_refusals << "\n  }";
}

std::string DeviceCsvHeader() {
  return "t,wall,late,px,py,pz,qx,qy,qz,qw,vx,vy,vz,clutch,coag,fx,fy,fz,gain,state,answers,state_age,refused\n";
}

std::string DeviceCsvRow(const LiveTick& tick) {
  const LiveDeviceTick& d = tick.device;
  const auto n = [](double v) { return FormatNumber(v); };
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", n(tick.record.t_s),
                     n(d.wall_s), n(d.late_s), n(d.p_DH_m.x()), n(d.p_DH_m.y()), n(d.p_DH_m.z()), n(d.q_DH.x()),
                     n(d.q_DH.y()), n(d.q_DH.z()), n(d.q_DH.w()), n(d.v_DH_m_per_s.x()), n(d.v_DH_m_per_s.y()),
                     n(d.v_DH_m_per_s.z()), d.clutch ? 1 : 0, d.coag ? 1 : 0, n(d.sent_force_N.x()),
                     n(d.sent_force_N.y()), n(d.sent_force_N.z()), n(d.gain), ToString(d.state), d.answers,
                     std::isfinite(d.state_age_s) ? n(d.state_age_s) : std::string(), d.refused);
}

}  // namespace hapnav::sim
