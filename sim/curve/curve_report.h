#pragma once
// The tables `hapnav curve` writes: forces.csv (one row per sample) and metrics.csv (one row per
// model). Numbers are printed with a fixed format so that equal runs give equal bytes.

#include <ostream>

#include "sim/curve/curve_runner.h"

namespace hapnav::sim {

/// Columns: t, tip_x, tip_y, tip_z, qw, qx, qy, qz (the tool pose X_WT: tip position in m and
/// orientation quaternion), tool_distance (m, exact distance from the tool surface to the
/// region), then for every model M: M_fx, M_fy, M_fz (N, world), M_mag (N), M_contacts,
/// M_opposed (0/1), M_crossed (satellites under the thin-structure rule).
void WriteForcesCsv(const CurveResult& result, std::ostream& out);

/// Columns: model, count_spread, shape_spread, ripple, jump_N_per_mm, jitter_deg_per_mm,
/// onset_mm, loop_energy_J, peak_N. A spread with a zero-force case is `inf`; a model that never
/// exceeds the onset threshold has onset `none`.
void WriteMetricsCsv(const CurveResult& result, std::ostream& out);

}  // namespace hapnav::sim
