#pragma once
// Force-stability metrics of a recorded run (docs/design.md §7): jump, direction jitter, onset.
// The probe metrics (count spread, shape spread, ripple, loop energy) are in stability_probes.h.

#include <optional>
#include <span>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// One sample of a run for one force model.
struct RunSample {
  double t_s = 0.0;
  Vec3 p_WTo = Vec3::Zero();     ///< tool frame origin (m)
  Vec3 force_W = Vec3::Zero();   ///< the model's force (N)
  double tool_distance_m = 0.0;  ///< signed distance from the tool's surface to the region (m)
  Mat3 R_WT = Mat3::Identity();  ///< tool orientation (for the motion of points off the tip)
};

struct RunMetrics {
  /// max over steps of |F(k+1) − F(k)| / s_k, in N/mm, where s_k bounds how far any haptic point
  /// within `reach_m` of the tip moved in the step: s_k = |Δp| + 2·reach·sin(θ/2), θ the rotation
  /// angle of R_WT(k)ᵀR_WT(k+1) (exact for the farthest point when the rotation axis is ⟂ to it;
  /// with reach 0 it is the tip's travel). Steps shorter than 0.1 µm (the tool holding still) are
  /// skipped, here and for the jitter.
  double jump_N_per_mm = 0.0;
  /// max over steps of the angle between consecutive force directions divided by s_k, in
  /// degrees per mm, over steps where both forces exceed the onset threshold.
  double jitter_deg_per_mm = 0.0;
  /// Tool-surface distance to the region when |F| first exceeds the threshold (mm); empty when it
  /// never does.
  std::optional<double> onset_mm;
  double peak_N = 0.0;  ///< max |F|
};

/// The force above which a model "feels" the region (docs/design.md §7 onset: 0.01 N).
inline constexpr double kOnsetThreshold_N = 0.01;

/// The run metrics of samples given one at a time, in time order: holds the previous sample and
/// the running maxima only (~ 300 bytes whatever the run's length), so a run streamed to disk
/// (sim/scenario/scenario_runner.h TickSink) needs no trace in memory. Allocates nothing.
class RunMetricsAccumulator {
 public:
  /// `reach_m` ≥ 0: the farthest haptic point from the tool tip (e.g. the satellites' max |p_T|).
  explicit RunMetricsAccumulator(double reach_m = 0.0) : reach_m_(reach_m) {}
  /// The next sample of the run.
  void Add(const RunSample& sample);
  /// The metrics of the samples added so far.
  const RunMetrics& metrics() const { return metrics_; }

 private:
  double reach_m_;
  RunMetrics metrics_;
  RunSample prev_;
  bool has_prev_ = false;
};

/// Computes the run metrics. Samples must be in time order; needs no minimum length.
/// `reach_m` ≥ 0: the farthest haptic point from the tool tip (e.g. the satellites' max |p_T|).
/// The same numbers as RunMetricsAccumulator given the samples in order.
RunMetrics ComputeRunMetrics(std::span<const RunSample> samples, double reach_m = 0.0);

}  // namespace hapnav::haptics
