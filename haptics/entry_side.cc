#include "haptics/entry_side.h"

#include <algorithm>
#include <cmath>

namespace hapnav::haptics {

bool EntrySide::Update(const Vec3& root_W, double phi_m, const Vec3& n_root, const Vec3& s, double margin_m,
                       double aura_m, double* x, Vec3* n) noexcept {
  if (state_ != State::kNone && (root_W - last_root_W_).norm() > kForgetJump_m) state_ = State::kNone;
  last_root_W_ = root_W;
  const double depth = margin_m - phi_m;  // the root's reading: > 0 inside the band
  if (!std::isfinite(depth) || !std::isfinite(n_root.squaredNorm())) {
    state_ = State::kNone;
    return false;
  }
  if (state_ == State::kNone) {
    if (depth >= 0.0) {
      state_ = State::kInside;
      n_entry_W_ = n_root;
      deepest_m_ = depth;
    }
    return false;
  }
  const double agree = n_root.dot(n_entry_W_);
  if (agree >= kSameSideCos) {
    // The entry side: inside, n_e follows the root's normal; outside, the root has retreated.
    if (depth < 0.0) {
      state_ = State::kNone;
      return false;
    }
    state_ = State::kInside;
    deepest_m_ = std::max(deepest_m_, depth);
    return false;
  }
  if (depth < 0.0) {
    // Outside the band: beyond the far face, or back on the entry side past the structure's rim.
    if (agree >= 0.0 || -depth > aura_m) {
      state_ = State::kNone;
      return false;
    }
    state_ = State::kBeyond;
  } else {
    state_ = State::kInside;
    // The reading at the middle itself, read from the far face, is as deep as the entry side's.
    deepest_m_ = std::max(deepest_m_, depth);
  }
  const double depth_entry = std::max(depth, 2.0 * deepest_m_ - depth);
  *x = depth_entry + aura_m * std::max(0.0, -n_entry_W_.dot(s));
  *n = n_entry_W_;
  return true;
}

}  // namespace hapnav::haptics
