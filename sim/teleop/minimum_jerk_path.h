#pragma once
// The virtual operator's intended motion (sim/teleop/virtual_operator.h): minimum-jerk point-to-point
// movements through a list of targets (Flash & Hogan, "The coordination of arm movements: an
// experimentally confirmed mathematical model", J. Neurosci. 5(7), 1985).
//
// Segment i runs from p_{i−1} (p_0 the start) to p_i over T_i, then dwells d_i at p_i:
//     x(t) = p_{i−1} + (p_i − p_{i−1}) · (10τ³ − 15τ⁴ + 6τ⁵),   τ = (t − t_i)/T_i ∈ [0, 1]
//     v(t) = (p_i − p_{i−1})/T_i · 30τ²(1 − τ)²,   a(t) = (p_i − p_{i−1})/T_i² · 60τ(1 − τ)(1 − 2τ)
// so velocity and acceleration are zero at both ends of every segment, the peak speed is
// 1.875·D_i/T_i at τ = ½ and the mean speed D_i/T_i. Durations: given (duration_s > 0), else
// T_i = max(min_duration_s, D_i / nominal_speed) — the nominal speed is the mean speed of a
// movement. Positions in the device frame D (m); time in s from the start of the path.

#include <cstddef>
#include <vector>

#include "haptics/geometry_types.h"

namespace hapnav::sim {

/// One target of the path.
struct PathTarget {
  haptics::Vec3 p_D = haptics::Vec3::Zero();  ///< where the handle should go (m, in D), finite
  double duration_s = 0.0;                    ///< movement time T_i, finite and ≥ 0; 0: from distance / nominal speed
  double dwell_s = 0.0;                       ///< time to rest at the target before the next movement, finite and ≥ 0
};

/// Position, velocity and acceleration of the path at one time (D, SI).
struct PathState {
  haptics::Vec3 p = haptics::Vec3::Zero();
  haptics::Vec3 v = haptics::Vec3::Zero();
  haptics::Vec3 a = haptics::Vec3::Zero();
};

class MinimumJerkPath {
 public:
  /// Throws std::invalid_argument naming the value: a non-finite start, a non-finite target
  /// position or a negative / non-finite duration or dwell (naming the target's index), a
  /// nominal speed not finite and > 0, a min duration not finite and ≥ 0. A target reached with
  /// T_i = 0 (zero distance, no given duration, min duration 0) is a pure dwell.
  MinimumJerkPath(const haptics::Vec3& start_D, std::vector<PathTarget> targets, double nominal_speed_m_per_s,
                  double min_duration_s);

  /// The path at time t (s): the start before 0, the last target after duration_s(). noexcept,
  /// no allocation (binary search over the segments).
  PathState Evaluate(double t_s) const noexcept;

  double duration_s() const noexcept { return end_s_; }  ///< end of the last movement and dwell
  std::size_t size() const noexcept { return segments_.size(); }
  double segment_duration_s(std::size_t i) const noexcept { return segments_[i].T; }  ///< T_i
  double segment_start_s(std::size_t i) const noexcept { return segments_[i].t0; }    ///< t_i
  const haptics::Vec3& start() const noexcept { return start_; }

 private:
  struct Segment {
    haptics::Vec3 from = haptics::Vec3::Zero();
    haptics::Vec3 to = haptics::Vec3::Zero();
    double t0 = 0.0;  // movement starts
    double T = 0.0;   // movement time (then dwell until the next t0)
  };
  haptics::Vec3 start_;
  std::vector<Segment> segments_;
  double end_s_ = 0.0;
};

}  // namespace hapnav::sim
