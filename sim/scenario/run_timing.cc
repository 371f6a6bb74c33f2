#include "sim/scenario/run_timing.h"

#include <algorithm>
#include <cmath>

#include "sim/robot/slave_world.h"
#include "sim/scenario/scenario_limits.h"

namespace hapnav::sim {

using haptics::Vec3;

static_assert(kTickS == SlaveWorld::kStepS, "a scenario tick is one step of the slave world");

double TrajectoryEnd(const TrajectorySpec& t) {
  if (t.kind == TrajectoryKind::kWaypoints) return t.times_s.empty() ? 0.0 : t.times_s.back();
  if (t.points_W.size() < 2 || !(t.speed_m_per_s > 0)) return 0.0;
  return (t.points_W[1] - t.points_W[0]).norm() / t.speed_m_per_s;
}

Vec3 TrajectoryTarget(const TrajectorySpec& t, double t_s) {
  if (t.points_W.empty()) return Vec3::Zero();
  if (t.kind == TrajectoryKind::kWaypoints) {
    if (t_s <= t.times_s.front()) return t.points_W.front();
    for (std::size_t i = 1; i < t.points_W.size(); ++i) {
      if (t_s < t.times_s[i]) {
        const double span = t.times_s[i] - t.times_s[i - 1];
        const double a = span > 0 ? (t_s - t.times_s[i - 1]) / span : 1.0;
        return t.points_W[i - 1] + a * (t.points_W[i] - t.points_W[i - 1]);
      }
    }
    return t.points_W.back();
  }
  const double end = TrajectoryEnd(t);
  if (t.points_W.size() < 2 || end <= 0 || t_s >= end) return t.points_W.back();
  if (t_s <= 0) return t.points_W.front();
  return t.points_W[0] + (t_s / end) * (t.points_W[1] - t.points_W[0]);
}

RunLength RunLengthOf(const Scenario& s) {
  RunLength r;
  r.end_tick = std::lround(TrajectoryEnd(s.trajectory) / kTickS);
  r.settle_window_ticks = std::lround(kSettleWindowS / kTickS);
  r.until_settled = !(s.duration_s > 0);
  if (!r.until_settled) {
    r.longest = r.shortest = std::max(1L, std::lround(s.duration_s / kTickS));
    return r;
  }
  r.longest = std::max(1L, r.end_tick + std::lround(s.max_hold_s / kTickS));
  r.shortest = std::clamp(std::max(r.end_tick, r.settle_window_ticks), 1L, r.longest);
  return r;
}

}  // namespace hapnav::sim
