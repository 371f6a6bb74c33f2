#pragma once
// A scenario's time: where the scripted trajectory puts the tool tip at time t, and how many ticks
// the run lasts — the one rule that `check`, the scenario reader (timed clicks), the memory
// estimate and the runner all use (docs/scenarios.md "run").

#include "haptics/geometry_types.h"
#include "sim/scenario/scenario.h"

namespace hapnav::sim {

/// The trajectory's tip target at time t, m: an approach moves from `from` to `to` at its speed; a
/// waypoint trajectory interpolates linearly between its timed points. Before the start it is the
/// first point, after the end the last.
haptics::Vec3 TrajectoryTarget(const TrajectorySpec& trajectory, double t_s);

/// When the trajectory ends (approach: |to − from| / speed; waypoints: the last time), s.
double TrajectoryEnd(const TrajectorySpec& trajectory);

/// The run's length in ticks of kTickS (1 ms), at least 1. With run.duration the run lasts exactly
/// that. Without it the run follows the trajectory, then holds the last point until the tip has
/// stayed within run.settle_tolerance of it for kSettleWindowS, at most run.max_hold: it ends at
/// the first tick k ≥ end_tick with the tip in the band for the last settle_window_ticks ticks.
struct RunLength {
  long end_tick = 0;             ///< the trajectory's end
  long settle_window_ticks = 0;  ///< kSettleWindowS in ticks
  bool until_settled = false;    ///< no run.duration: the hold ends once settled
  long longest = 1;              ///< the most ticks the run may take (the whole hold)
  /// The fewest: the trajectory's end, at least the settle window (the band is counted from tick
  /// 1), at most `longest`. A timed click after it might never happen and is refused.
  long shortest = 1;
};
RunLength RunLengthOf(const Scenario& scenario);

}  // namespace hapnav::sim
