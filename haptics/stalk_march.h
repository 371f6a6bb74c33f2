#pragma once
// The stalk reading of the thin-structure rule (docs/design.md §4, ForceModel) as a resumable ray march.
//
// A march is a chain of field readings, each placed from the one before, so its time is set by
// the latency of that chain. The marches of different satellites are independent: ForceModel
// runs them in lockstep, one reading of each per round, so that the processor overlaps them.
// The arithmetic of each march is the same whatever the interleaving, so the result is too.

#include "haptics/distance_field.h"

namespace hapnav::haptics {

/// One stalk: the ray root + t·s, 0 ≤ t ≤ δ, from the satellite's root on the tool surface out
/// to the satellite. x_stalk is found at the first t where φ reaches the margin level m:
///  - root inside the band (φ(root) ≤ m): x = m − φ(root) + δ|n_root·s|, with n_root reflected
///    about the ray's normal plane when it points along s;
///  - otherwise a march from t = 0. Outside, each step goes to where the ray meets the tangent
///    plane of the nearest surface point (gap / cos of incidence, cos capped below at
///    kMinCosine), or further to the root of the secant through the last two readings when
///    that is further and within the same cap: for a convex region φ is convex along the ray,
///    so neither passes the crossing. The march gives up when the ray heads away from the
///    surface and no longer closes in (past its closest approach, exact for convex regions) or
///    passes the satellite. Once a step lands inside, the crossing is bracketed and found by
///    Illinois regula falsi. After kTraceSteps steps a bracket gives its interpolated crossing;
///    a march still closing in (grazing incidence) on a field whose level tolerance is 0 (an
///    exact distance) fits the parabola through its last three readings: a minimum above the
///    level is a miss (reads 0: a ray that passes a convex region, however closely, feels
///    nothing), else its first root is the crossing. The reading then goes to zero continuously
///    as the ray turns tangent, from either side. x = (δ − t_hit)·max(0, −n_hit·s), normal n_hit.
///  - the near touch, on a sampled field with level tolerance ε > 0
///    (DistanceField::level_tolerance_m): each outside reading before the crossing, at t with
///    gap g = φ − m < ε and normal n, reads (δ − t)·max(0, −n·s)·(1 − g/ε), and the march reads
///    the largest of these and of its crossing's reading (with that reading's normal), also
///    where it finds no crossing; such a march does not fit the grazing parabola, whose three
///    readings on a voxel staircase's terraces extrapolate noise. A ray grazing a terrace that
///    comes within g of the level while the smoothed normal meets it at an angle thus reads
///    the crossing it would have at g = 0, less a share g/ε, instead of jumping from 0 to the full
///    reading where the terrace first reaches the level. Exact fields have ε = 0: no near touch.
/// Units: metres; frames: world (s unit, in W). noexcept, allocation free.
///
/// Use: Begin(); then, while !done(), read the field at pending_W() and Feed() the sample.
class StalkMarch {
 public:
  /// Steps along the stalk after the root reading.
  static constexpr int kTraceSteps = 16;
  /// |φ − m| at which a reading counts as the crossing (m).
  static constexpr double kHitTolerance_m = 1e-8;
  /// Smallest cosine of incidence a plane step divides by: a step is at most 1/kMinCosine
  /// sphere-tracing steps.
  static constexpr double kMinCosine = 0.25;
  /// Starts the march of the stalk from root_W along unit s_W, aura δ = aura_m > 0, margin m, on a
  /// field with level tolerance ε = level_tolerance_m ≥ 0 (the near touch; 0: none).
  void Begin(const Vec3& root_W, const Vec3& s_W, double aura_m, double margin_m,
             double level_tolerance_m = 0.0) noexcept;
  /// Takes the field's reading at pending_W(). Only while !done().
  void Feed(const FieldSample& sample) noexcept;

  bool done() const noexcept { return phase_ == Phase::kDone; }
  /// Where the field is to be read next (while !done()).
  const Vec3& pending_W() const noexcept { return pending_W_; }
  /// x_stalk ≥ 0 (once done()).
  double reading_m() const noexcept { return reading_m_; }
  /// The normal at the crossing (once done(), and meaningful where reading_m() > 0).
  const Vec3& normal_W() const noexcept { return normal_W_; }
  /// t (m along the stalk) of the crossing the reading was taken at, once done(); NaN where the
  /// root was inside the band or no crossing was found.
  double crossing_t_m() const noexcept { return crossing_t_m_; }
  /// The field's reading at the root (the march's first), once done(): φ (m) and unit normal.
  double root_phi_m() const noexcept { return root_phi_m_; }
  const Vec3& root_normal_W() const noexcept { return root_normal_W_; }
  const Vec3& root_W() const noexcept { return root_W_; }
  const Vec3& s_W() const noexcept { return s_W_; }

 private:
  enum class Phase { kRoot, kStep, kFinal, kDone };
  // The loop head: decides the next step (or ends the march) and sets pending_W_.
  void Advance() noexcept;
  void Finish(double reading_m) noexcept {
    reading_m_ = reading_m;
    phase_ = Phase::kDone;
  }
  // Takes an outside reading (gap > 0 at t, normal n) into the near-touch reading.
  void NoteNear(double t, double gap, const Vec3& n) noexcept {
    if (!(gap < level_tolerance_m_)) return;
    const double v = (aura_m_ - t) * std::max(0.0, -n.dot(s_W_)) * (1.0 - gap / level_tolerance_m_);
    if (v > near_m_) near_m_ = v, near_normal_W_ = n;
  }
  // Ends the march with the near-touch reading (0 when there is none).
  void FinishNear() noexcept {
    if (near_m_ > 0.0) normal_W_ = near_normal_W_;
    Finish(near_m_);
  }

  // The regula falsi point of the bracket [t_out, t_in] (Illinois-weighted gaps).
  double BracketCrossing() const noexcept { return t_out_ + gap_out_ * (t_in_ - t_out_) / (gap_out_ - gap_in_); }
  // The reading at a crossing t_hit with the field sample there.
  void FinishAt(double t_hit, const FieldSample& at) noexcept;
  // The end of a march still closing in after kTraceSteps on an exact field (no near touch): the
  // parabola through the last three readings decides hit (its first root) or miss (its minimum
  // above the level).
  void FinishGrazing() noexcept;

  Vec3 root_W_ = Vec3::Zero();
  Vec3 s_W_ = Vec3::Zero();
  double root_phi_m_ = 0.0;
  Vec3 root_normal_W_ = Vec3::Zero();
  double aura_m_ = 0.0;
  double margin_m_ = 0.0;
  double level_tolerance_m_ = 0.0;
  Phase phase_ = Phase::kDone;
  Vec3 pending_W_ = Vec3::Zero();
  double reading_m_ = 0.0;
  double crossing_t_m_ = 0.0;
  Vec3 normal_W_ = Vec3::Zero();

  int step_ = 0;
  double t_ = 0.0;
  double gap_ = 0.0;                            // φ − m at t_
  double cos_in_ = 0.0;                         // −n·s at t_
  double t_before_ = 0.0, gap_before_ = 0.0;    // the previous outside point (secant)
  double t_earlier_ = 0.0, gap_earlier_ = 0.0;  // the one before it (the grazing parabola)
  Vec3 last_normal_W_ = Vec3::Zero();
  double t_out_ = 0.0, gap_out_ = 0.0;  // the bracket: φ − m > 0 at t_out, < 0 at t_in
  double t_in_ = 0.0, gap_in_ = 0.0;
  bool bracketed_ = false;
  double near_m_ = 0.0;                // the near-touch reading: max over outside readings (see Begin)
  Vec3 near_normal_W_ = Vec3::Zero();  // the normal there
  int kept_side_ = 0;                  // Illinois: which end stayed put in the last step (+1 outside, −1 inside)
};

}  // namespace hapnav::haptics
