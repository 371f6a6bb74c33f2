#pragma once
// What a field says about how its φ changes from one call to the next, for readers that keep
// readings between calls (ToolSurfaceDistance's carried bounds, haptics/carried_bounds.h).

#include <atomic>
#include <cstdint>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// φ as a fixed shape seen through a rigid frame: φ(p_W) = φ_S(X_WO⁻¹ · p_W), where the shape
/// φ_S is the same at every call that reports the same `shape` number. While the number stays,
/// φ changes only by the motion of X_WO; a reader may then carry a bound on φ at a point from one
/// call to the next, less the field's Lipschitz bound times how far the point moved in O.
/// shape = 0 says nothing may be carried (the default: a field that may change in any way).
struct FieldState {
  std::uint64_t shape = 0;
  Pose X_WO = Pose::Identity();
};

/// A shape number: unique to one shape, never reused. Copying a field copies its number (the copy
/// has the same φ); a moved-from field gets a new one (its φ is no longer the number's).
/// Drawing a number is one relaxed atomic increment: allocation free, safe from any thread.
class ShapeNumber {
 public:
  ShapeNumber() noexcept : value_(Next()) {}
  ShapeNumber(const ShapeNumber&) noexcept = default;
  ShapeNumber& operator=(const ShapeNumber&) noexcept = default;
  ShapeNumber(ShapeNumber&& other) noexcept : value_(other.value_) { other.value_ = Next(); }
  ShapeNumber& operator=(ShapeNumber&& other) noexcept {
    value_ = other.value_;
    other.value_ = Next();
    return *this;
  }
  /// Replaces the number (the field's shape changed in place).
  void Renew() noexcept { value_ = Next(); }
  std::uint64_t value() const noexcept { return value_; }

 private:
  static std::uint64_t Next() noexcept {
    static std::atomic<std::uint64_t> counter{0};
    return counter.fetch_add(1, std::memory_order_relaxed) + 1;  // never 0
  }
  std::uint64_t value_;
};

}  // namespace hapnav::haptics
