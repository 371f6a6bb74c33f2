#pragma once
// ticks.csv, the per-tick table of `hapnav run` and `hapnav compare`: its columns and its rows,
// written as the run goes (TicksCsvWriter, a TickSink of sim/scenario/scenario_runner.h) or from a held run
// (WriteTicksCsv). Both write the same bytes: one row formatter, numbers by FormatNumber
// (sim/common/number_format.h), so equal runs give equal bytes.

#include <cstddef>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "sim/scenario/scenario_runner.h"

namespace hapnav::sim {

/// Columns: t (s), target_x, target_y, target_z, tip_x, tip_y, tip_z (m, world),
/// tracking_error (m), tool_distance (m, exact tool-surface distance to the untouchable region),
/// q_<joint> for every movable joint (rad or m), depth_<tissue> for every tissue collider (m, the
/// contact monitor's penetration), then for every model M: M_fx, M_fy, M_fz (N, world), M_mag (N),
/// M_tx, M_ty, M_tz (N·m about the tip), M_contacts (satellites in contact), M_opposed (0/1),
/// M_crossed (satellites under the thin-structure rule). Every field is a number, as
/// scripts/plot_forces.py reads them (it needs t, tool_distance and M_mag). Joint and tissue names
/// are made column names by ColumnName (sim/common/csv_text.h: bytes other than letters, digits and `_`
/// become `_`) and then distinct (MakeColumnsUnique); summary.json maps them back.
/// Needs of `run` only the names and model kinds (what TickSink::Begin is given).
std::vector<std::string> TicksColumns(const RunOutput& run);

/// The columns before the joints' (t … tool_distance).
inline constexpr std::size_t kFixedTicksColumns = 9;

/// Streams ticks.csv to `out`: the header at Begin, one row per Tick, nothing held but the row
/// being formatted. Throws std::runtime_error from Tick as soon as `out` fails (a full disk ends
/// the run at once, not after it).
class TicksCsvWriter final : public TickSink {
 public:
  explicit TicksCsvWriter(std::ostream& out) : out_(out) {}
  void Begin(const RunOutput& run) override;
  void Tick(const TickRecord& tick, std::span<const haptics::ForceResult> results) override;

 private:
  std::ostream& out_;
  std::vector<std::size_t> joints_;  // the movable joints' indices into TickRecord::q
  std::string line_;
};

/// ticks.csv of a held run (RunOutput::ticks and ModelRun::results): the bytes TicksCsvWriter
/// writes during the same run streamed.
void WriteTicksCsv(const RunOutput& run, std::ostream& out);

}  // namespace hapnav::sim
