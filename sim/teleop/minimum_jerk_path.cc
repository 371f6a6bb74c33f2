#include "sim/teleop/minimum_jerk_path.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hapnav::sim {
namespace {

using haptics::Vec3;

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument("MinimumJerkPath: " + what); }

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

MinimumJerkPath::MinimumJerkPath(const Vec3& start_D, std::vector<PathTarget> targets, double nominal_speed_m_per_s,
                                 double min_duration_s)
    : start_(start_D) {
  if (!start_D.allFinite()) Fail("start_D is not finite");
  if (!(std::isfinite(nominal_speed_m_per_s) && nominal_speed_m_per_s > 0.0)) {
    Fail("nominal_speed_m_per_s must be finite and > 0, got " + Num(nominal_speed_m_per_s));
  }
  if (!(std::isfinite(min_duration_s) && min_duration_s >= 0.0)) {
    Fail("min_duration_s must be finite and >= 0, got " + Num(min_duration_s));
  }
  segments_.reserve(targets.size());
  Vec3 from = start_D;
  double t = 0.0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const PathTarget& target = targets[i];
    const std::string where = "targets[" + std::to_string(i) + "]";
    if (!target.p_D.allFinite()) Fail(where + ".p_D is not finite");
    if (!(std::isfinite(target.duration_s) && target.duration_s >= 0.0)) {
      Fail(where + ".duration_s must be finite and >= 0, got " + Num(target.duration_s));
    }
    if (!(std::isfinite(target.dwell_s) && target.dwell_s >= 0.0)) {
      Fail(where + ".dwell_s must be finite and >= 0, got " + Num(target.dwell_s));
    }
    const double T = target.duration_s > 0.0
                         ? target.duration_s
                         : std::max(min_duration_s, (target.p_D - from).norm() / nominal_speed_m_per_s);
    segments_.push_back(Segment{from, target.p_D, t, T});
    t += T + target.dwell_s;
    from = target.p_D;
  }
  end_s_ = t;
}

PathState MinimumJerkPath::Evaluate(double t_s) const noexcept {
  PathState s;
  if (segments_.empty() || !(t_s >= segments_.front().t0)) {  // before the start (or NaN)
    s.p = start_;
    return s;
  }
  // The last segment starting at or before t.
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                                   [](double t, const Segment& seg) { return t < seg.t0; });
  const Segment& seg = *(it - 1);
  const double elapsed = t_s - seg.t0;
  if (!(seg.T > 0.0) || elapsed >= seg.T) {  // dwelling at the target
    s.p = seg.to;
    return s;
  }
  const double tau = elapsed / seg.T;
  const double tau2 = tau * tau;
  const Vec3 d = seg.to - seg.from;
  s.p = seg.from + d * (tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2));
  s.v = d * (30.0 * tau2 * (1.0 - tau) * (1.0 - tau) / seg.T);
  s.a = d * (60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (seg.T * seg.T));
  return s;
}

}  // namespace hapnav::sim
