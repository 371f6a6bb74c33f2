#pragma once
// The master's hand of a live recording (`serve --record DIR`, `live --record DIR`), read back
// for a replay (sim/live/replay_master.h, docs/live.md "Replaying a recording"): DIR/device.csv's
// handle pose, velocity and buttons, tick by tick — what the loop used at each tick, D's origin
// before the first state arrived (sim/live/live_report.h DeviceCsvHeader). ticks.csv holds the
// slave's side; the hand is device.csv's.

#include <cstddef>
#include <filesystem>
#include <vector>

#include <Eigen/Geometry>

#include "haptics/geometry_types.h"

namespace hapnav::sim {

/// One recorded tick of the hand, D, SI.
struct RecordedHandRow {
  double t_s = 0.0;                                          ///< the tick's time, s (device.csv t)
  haptics::Vec3 p_DH_m = haptics::Vec3::Zero();              ///< px, py, pz
  Eigen::Quaterniond q_DH = Eigen::Quaterniond::Identity();  ///< qx, qy, qz, qw (normalised)
  haptics::Vec3 v_DH_m_per_s = haptics::Vec3::Zero();        ///< vx, vy, vz
  bool clutch = false, coag = false;                         ///< 0/1
};

struct RecordedHand {
  std::filesystem::path file;         ///< the device.csv it came from
  std::vector<RecordedHandRow> rows;  ///< ≥ 1, t strictly increasing
  /// From the first row's tick to the end of the last, s: rows.back().t − rows.front().t + `period_s`.
  double duration_s(double period_s) const noexcept;
  /// The last row whose t ≤ `t_s` (the first when none is), searched from `from` on (rows only
  /// move forward in a replay): O(1) amortised, no allocation.
  std::size_t IndexAt(double t_s, std::size_t from = 0) const noexcept;
};

/// Reads DIR/device.csv. Its header must name the columns t, px, py, pz, qx, qy, qz, qw, vx, vy,
/// vz, clutch and coag (others are ignored, in any order). Throws InputError (sim/common/input_error.h)
/// naming the file, the line, the column and the column's name: DIR not a directory, no
/// device.csv, a missing column, a row with another count of fields than the header, a field that
/// is not a finite number, a button not 0 or 1, a quaternion whose norm is not 1 within 1e-4 (as
/// the bridge accepts), a position beyond `max_position_m` or a speed beyond `max_speed_m_per_s`
/// by more than the file's rounding, a relative 1e-8 (the bridge would refuse it; within the
/// rounding, it is brought back to the bound), t not after the previous row's, no rows at all.
RecordedHand LoadRecordedHand(const std::filesystem::path& dir, double max_position_m, double max_speed_m_per_s);

}  // namespace hapnav::sim
