#include "haptics/carried_bounds.h"

#include <algorithm>
#include <cmath>

namespace hapnav::haptics {

void CarriedBounds::Part::Refresh(std::size_t c, std::size_t begin, std::size_t end) noexcept {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = begin; i < end; ++i) m = std::min(m, stamp[i]);
  least[c] = m;
}

CarriedBounds::CarriedBounds(std::span<const Vec3> points_T, std::span<const std::size_t> cluster_begin, int slots) {
  // A sphere holding the sample: its box's centre and the farthest point from it.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& p : points_T) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!points_T.empty()) centre_T_ = 0.5 * (lo + hi);
  for (const Vec3& p : points_T) radius_m_ = std::max(radius_m_, (p - centre_T_).norm());
  const std::size_t clusters = cluster_begin.empty() ? 0 : cluster_begin.size() - 1;
  slots_.resize(static_cast<std::size_t>(std::max(1, slots)));
  for (Part& s : slots_) {
    s.stamp.assign(points_T.size(), -std::numeric_limits<double>::infinity());
    s.least.assign(clusters, -std::numeric_limits<double>::infinity());
  }
}

CarriedBounds::Part* CarriedBounds::Advance(const DistanceField& part, const Pose& X_WT) noexcept {
  if (!X_WT.matrix().allFinite()) return nullptr;
  const FieldState state = part.state();
  if (state.shape == 0 || !state.X_WO.matrix().allFinite()) return nullptr;
  const Pose X_OT = state.X_WO.inverse(Eigen::Isometry) * X_WT;
  ++clock_;
  Part* held = nullptr;
  for (Part& s : slots_) {
    if (s.shape == state.shape) held = &s;
  }
  if (held != nullptr) {
    const Vec3 moved = X_OT * centre_T_ - held->X_OT * centre_T_;
    const double turned = (X_OT.linear() - held->X_OT.linear()).norm();  // Frobenius ≥ spectral
    held->budget_m += moved.norm() + turned * radius_m_ + kMotionSlack_m;
    held->X_OT = X_OT;
    held->last_use = clock_;
    return held;
  }
  Part* slot = &slots_[0];
  for (Part& s : slots_) {
    if (s.last_use < slot->last_use) slot = &s;
  }
  // A slot read within the last 2 × slots calls stays: more parts than slots, read in turn, would
  // otherwise evict each other at every call (each eviction clears a slot), so the parts beyond
  // the slots go without memory instead.
  if (slot->shape != 0 && clock_ - slot->last_use < 2 * slots_.size()) return nullptr;
  slot->shape = state.shape;
  slot->fresh = true;
  slot->lipschitz = part.lipschitz_bound();
  slot->budget_m = 0.0;
  std::fill(slot->stamp.begin(), slot->stamp.end(), -std::numeric_limits<double>::infinity());
  std::fill(slot->least.begin(), slot->least.end(), -std::numeric_limits<double>::infinity());
  slot->seed = kNone;
  slot->X_OT = X_OT;
  slot->last_use = clock_;
  return slot;
}

}  // namespace hapnav::haptics
