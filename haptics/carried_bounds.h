#pragma once
// Lower bounds of φ at the tool's surface sample, carried from one call to the next, part by part
// (ToolSurfaceDistance; docs/benchmarks.md "Carried bounds").

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "haptics/distance_field.h"

namespace hapnav::haptics {

/// For each part of a field whose FieldState has a shape number, a lower bound of φ at every point
/// of a sample rigidly attached to the tool, kept as a stamp
///
///   a_i = b_i + L·B_then,    b_i ≤ φ at point i at some earlier call,
///
/// where L is the part's Lipschitz bound and B the part's motion budget: the running sum over calls
/// of a bound on how far any sample point moved in the part's frame O,
///
///   |Δ(X_OT·c)| + ‖ΔR_OT‖_F·ρ + kMotionSlack_m,   c, ρ a sphere in T holding the sample.
///
/// Since φ is L-Lipschitz in the samples, φ_i now ≥ a_i − L·B_now: a point whose stamp is above
/// best + L·B_now cannot read below `best` and need not be read. A kept reading φ is first lowered
/// by the rounding allowance kRelativeSlack·|φ| + kAbsoluteSlack_m, so a bound never rests on a
/// reading's last bits: a voxel field blends its int16 corners in float, about 7 roundings of
/// 2⁻²⁴ each of the corners' magnitude ≤ |φ| + D (D the cell diagonal), so a reading is within
/// 4.2e-7·(|φ| + D) of the interpolant; two readings, then and now, for D up to 10 mm stay under
/// the allowance. A tool moving a few µm a tick re-reads only the points within that motion of
/// the minimum.
///
/// The memory holds kSlots parts (or as many as constructed with); a part not held gets the least
/// recently used slot, fresh (every stamp −∞: the caller fills it by its cold pass), unless that
/// slot was read within the last 2 × slots calls: then the part goes without memory (more parts
/// than slots, read in turn, keep the first ones' bounds instead of evicting each other). Sized at construction; Advance, Keep and
/// Refresh allocate nothing. Not thread-safe.
class CarriedBounds {
 public:
  static constexpr int kSlots = 8;
  static constexpr double kMotionSlack_m = 1e-12;
  static constexpr double kRelativeSlack = 1e-6;
  static constexpr double kAbsoluteSlack_m = 1e-8;
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

  /// One part's bounds.
  struct Part {
    std::uint64_t shape = 0;       ///< FieldState::shape of the part held (0: slot empty)
    bool fresh = true;             ///< no call has filled the stamps yet
    double lipschitz = 1.0;        ///< the part's L
    double budget_m = 0.0;         ///< B, m
    std::vector<double> stamp;     ///< a_i per sample point (−∞: nothing known)
    std::vector<double> least;     ///< per cluster, the least stamp of its points
    std::size_t seed = kNone;      ///< the point of the last minimum, read first
    Pose X_OT = Pose::Identity();  ///< the tool in O at the last call
    std::uint64_t last_use = 0;

    /// best + L·B: points with a stamp above it cannot read below best.
    double Threshold(double best) const noexcept { return best + lipschitz * budget_m; }
    /// The stamp of a reading φ (or of a bound computed from readings) taken now: φ less its
    /// rounding allowance, plus L·B. +∞ (the empty region) stays +∞; NaN gives −∞ (nothing known).
    double StampOf(double phi_m) const noexcept {
      if (std::isfinite(phi_m))
        return phi_m - (kRelativeSlack * std::abs(phi_m) + kAbsoluteSlack_m) + lipschitz * budget_m;
      return phi_m > 0.0 ? phi_m : -std::numeric_limits<double>::infinity();
    }
    /// Keeps a reading φ_i (or a bound computed from readings) as point i's stamp if it is above
    /// the one held (both are bounds).
    void KeepReading(std::size_t i, double phi_m) noexcept {
      const double a = StampOf(phi_m);
      if (a > stamp[i]) stamp[i] = a;
    }
    /// Recomputes `least` of cluster c, points [begin, end).
    void Refresh(std::size_t c, std::size_t begin, std::size_t end) noexcept;
  };

  /// `points_T`: the sample in the tool frame; `cluster_begin`: cluster c is points
  /// [cluster_begin[c], cluster_begin[c + 1]) (empty: no clusters); `slots` parts held (≥ 1).
  CarriedBounds(std::span<const Vec3> points_T, std::span<const std::size_t> cluster_begin, int slots = kSlots);
  CarriedBounds() = default;

  /// The memory of `part` with the tool at X_WT, its budget advanced by the motion since its last
  /// call (a fresh slot when the part is not held; `fresh` says so). nullptr when the part's state
  /// has no shape number (nothing may be carried), X_WT or X_WO is not finite, or no slot may be
  /// taken (above).
  Part* Advance(const DistanceField& part, const Pose& X_WT) noexcept;

 private:
  std::vector<Part> slots_;
  Vec3 centre_T_ = Vec3::Zero();
  double radius_m_ = 0.0;
  std::uint64_t clock_ = 0;
};

}  // namespace hapnav::haptics
