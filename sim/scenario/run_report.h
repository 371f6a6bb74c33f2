#pragma once
// The files `hapnav run` and `hapnav compare` write from a RunOutput (sim/scenario/scenario_runner.h):
// summary.json (the run in one object), for compare metrics.csv (one row per model), and the
// warnings they print. ticks.csv, written as the run goes, is sim/scenario/ticks_csv.h. Everything here
// reads only what a streamed run keeps (no per-tick table). Numbers use FormatNumber
// (sim/common/number_format.h), so equal runs give equal bytes.

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "sim/scenario/scenario_runner.h"
#include "sim/scenario/ticks_csv.h"

namespace hapnav::sim {

/// One JSON object: scenario, ticks (RunOutput::tick_count), duration_s, tracking {max_m, rms_m, tolerance_m,
/// ticks_beyond_tolerance, first_beyond_s (null when none), max_at_s, cause (null when followed)},
/// tracking_error_max_mm, tracking_tolerance_mm, trajectory_followed, hold {until_settled,
/// trajectory_end_s, hold_s, max_hold_s, settle_tolerance_m, settled, settled_after_s (null when
/// not settled), final_distance_m} (sim/scenario/scenario_runner.h TrackingStats, HoldStats),
/// untouchable_lipschitz, untouchable_smoothing_passes, joint_columns: [{column, joint}] and
/// tissue_columns: [{column, tissue}] (each ticks.csv q_ and depth_ column with the name it stands
/// for), models: [{model,
/// jump_N_per_mm, jitter_deg_per_mm, onset_mm (null when never felt), peak_N, max_contacts,
/// contact_ticks (ticks with the tool's surface in the untouchable region), unfelt_contact_ticks
/// (of those, the ticks where the model's force was below half of what it owes,
/// haptics/unfelt_contact.h), deepest_unfelt_m and first_unfelt_s (null when there is none)}],
/// contact_count, contacts: [{tissue, start_s, end_s, deepest_m}], clicks: [{u, v, t_s (null
/// before the run), tick (0 before the run), outcome (marked, released, background, empty_space,
/// no_winner, no_field), changed, region, object, object_name, share, message}]. Non-finite
/// numbers are null. `extra`, when set, writes more members after clicks (each `  "key": value`,
/// separated by ",\n", without a trailing comma or newline): a live run's loop and device
/// (sim/live/live_report.h).
void WriteSummaryJson(const RunOutput& run, std::ostream& out, const std::function<void(std::ostream&)>& extra = {});

/// Columns: model, jump_N_per_mm, jitter_deg_per_mm, onset_mm (`none` when never felt), peak_N,
/// contacts (the most satellites in contact at once over the run), contact_ticks,
/// unfelt_contact_ticks (as in summary.json).
void WriteModelMetricsCsv(const RunOutput& run, std::ostream& out);

/// "warning: the tool did not follow its trajectory: …" (the tolerance, the ticks beyond it, the
/// worst error, its time and target, and TrackingStats::cause), one line without its newline;
/// empty when the run followed its trajectory.
std::string TrackingWarning(const RunOutput& run);

/// "warning: the arm did not settle: …" (its final distance from the last waypoint, the settle
/// tolerance, the hold), one line; empty when it settled, or when run.duration ends the run before
/// the trajectory ends (a run cut short on purpose).
std::string SettleWarning(const RunOutput& run);

/// The most satellites of `m` in contact at one tick (ModelRun::max_contacts).
int MaxContacts(const ModelRun& m);

/// The warning for a model with unfelt contacts, one line without its newline: "warning: M:
/// N of C ticks in contact with untouchable tissue unfelt (force below half of g(m + δ + d)),
/// deepest unfelt X mm, first at T s". Empty when `m` has none.
std::string UnfeltContactWarning(const ModelRun& m);

}  // namespace hapnav::sim
