#include "haptics/stability_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hapnav::haptics {

void RunMetricsAccumulator::Add(const RunSample& s) {
  // Steps shorter than this (0.1 µm; a 1 kHz run at 5 mm/s moves 5 µm) do not count for jump and
  // jitter: dividing by float noise while the tool holds still would give meaningless rates.
  constexpr double kMinStep_mm = 1e-4;
  RunMetrics& m = metrics_;
  const double mag = s.force_W.norm();
  m.peak_N = std::max(m.peak_N, mag);
  if (!m.onset_mm && mag > kOnsetThreshold_N) m.onset_mm = s.tool_distance_m * 1e3;
  const bool first = !has_prev_;
  const RunSample prev = prev_;
  prev_ = s;
  has_prev_ = true;
  if (first) return;
  const Eigen::AngleAxisd turn(prev.R_WT.transpose() * s.R_WT);
  const double step_mm =
      ((s.p_WTo - prev.p_WTo).norm() + 2.0 * reach_m_ * std::sin(0.5 * std::abs(turn.angle()))) * 1e3;
  if (step_mm < kMinStep_mm) return;
  m.jump_N_per_mm = std::max(m.jump_N_per_mm, (s.force_W - prev.force_W).norm() / step_mm);
  const double prev_mag = prev.force_W.norm();
  if (mag > kOnsetThreshold_N && prev_mag > kOnsetThreshold_N) {
    const double cosang = std::clamp(s.force_W.dot(prev.force_W) / (mag * prev_mag), -1.0, 1.0);
    const double deg = std::acos(cosang) * 180.0 / std::numbers::pi;
    m.jitter_deg_per_mm = std::max(m.jitter_deg_per_mm, deg / step_mm);
  }
}

RunMetrics ComputeRunMetrics(std::span<const RunSample> samples, double reach_m) {
  RunMetricsAccumulator acc(reach_m);
  for (const RunSample& s : samples) acc.Add(s);
  return acc.metrics();
}

}  // namespace hapnav::haptics
