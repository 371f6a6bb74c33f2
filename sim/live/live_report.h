#pragma once
// What a live run writes besides the run format's files (sim/scenario/run_report.h,
// sim/scenario/ticks_csv.h): summary.json's "live" member and device.csv, the device's side tick
// by tick. In summary.json, `hold` does not apply to a live run (no scripted trajectory ends):
// until_settled and settled are false, hold_s 0, final_distance_m the last tick's |tip − target|;
// `tracking` is the tip against the target the device's motion set.

#include <ostream>
#include <string>

#include "sim/live/live_session.h"

namespace hapnav::sim {

/// `  "live": {…}`, without a trailing comma or newline (WriteSummaryJson's `extra`):
/// deterministic (false), support_model, motion_scale, force_scale, dropped_records,
/// master_energy_J, loop {period_s, ticks, period_p50_s, period_p99_s, period_max_s,
/// period_mean_s, work_p50_s, work_p99_s, work_max_s, overruns, skipped_periods, wall_s,
/// scheduling, realtime_priority}, device {host, port, profile, max_force_N, watchdog
/// {timeout_s, ramp_s, enable_ramp_s, trips}, final_state, datagrams, accepted, refused {one
/// count per Refusal name but none}, refused_total, last_refusal ({reason, detail, t_s} or
/// null), sent, send_failures, non_finite_commands, saturated_commands, peer_changes,
/// longest_gap_s, max_sent_force_N, clutch_ticks, coag_ticks}, events [{t_s, from, to,
/// state_age_s}], model_changes [{t_s, aura_m, stiffness_N_per_m, layout, margin_m}]
/// (LiveSession::RequestModelParameters), link_changes [{t_s, profile, max_force_N, latency_s,
/// passivity}] (RequestProfile, RequestLatency, RequestPassivity), profile_refusals (the profile
/// changes the loop refused). Times in s, forces in N; non-finite numbers null.
void WriteLiveSummary(const LiveResult& result, const LiveConfig& config, int port, std::ostream& out);

/// device.csv's header: t (s, the tick's simulated time as in ticks.csv), wall (s on the loop's
/// clock), late (s after the tick's deadline), px, py, pz (m, D), qx, qy, qz, qw, vx, vy, vz
/// (m/s, D), clutch, coag (0/1), fx, fy, fz (N, D, sent), gain, state (DISABLED, ENABLED,
/// RAMPING, FAULT), answers (seq), state_age (s; empty before any state), refused (so far).
std::string DeviceCsvHeader();
/// One row of device.csv for `tick`, with its newline.
std::string DeviceCsvRow(const LiveTick& tick);

}  // namespace hapnav::sim
