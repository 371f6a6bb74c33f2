#include "haptics/stalk_march.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hapnav::haptics {

void StalkMarch::Begin(const Vec3& root_W, const Vec3& s_W, double aura_m, double margin_m,
                       double level_tolerance_m) noexcept {
  level_tolerance_m_ = level_tolerance_m;
  root_W_ = root_W;
  s_W_ = s_W;
  aura_m_ = aura_m;
  margin_m_ = margin_m;
  reading_m_ = 0.0;
  crossing_t_m_ = std::numeric_limits<double>::quiet_NaN();
  normal_W_.setZero();
  pending_W_ = root_W;
  phase_ = Phase::kRoot;
}

void StalkMarch::FinishAt(double t_hit, const FieldSample& at) noexcept {
  const double v = std::max(0.0, aura_m_ - t_hit) * std::max(0.0, -at.normal_W.dot(s_W_));
  if (near_m_ > v) {
    FinishNear();
    return;
  }
  crossing_t_m_ = t_hit;
  normal_W_ = at.normal_W;
  Finish(v);
}

void StalkMarch::Feed(const FieldSample& q) noexcept {
  switch (phase_) {
    case Phase::kRoot: {
      root_phi_m_ = q.phi_m;
      root_normal_W_ = q.normal_W;
      if (q.phi_m <= margin_m_) {
        // The tool's own surface is inside the margin band: extrapolate the root's depth outward.
        const double cr = q.normal_W.dot(s_W_);
        normal_W_ = cr > 0.0 ? Vec3(q.normal_W - 2.0 * cr * s_W_) : q.normal_W;
        Finish(margin_m_ - q.phi_m + aura_m_ * std::abs(cr));
        return;
      }
      step_ = 0;
      t_ = 0.0;
      gap_ = q.phi_m - margin_m_;
      cos_in_ = -q.normal_W.dot(s_W_);
      t_out_ = 0.0, gap_out_ = gap_;
      t_in_ = 0.0, gap_in_ = 0.0;
      gap_before_ = gap_, t_before_ = 0.0;
      gap_earlier_ = gap_, t_earlier_ = 0.0;
      last_normal_W_ = q.normal_W;
      bracketed_ = false;
      kept_side_ = 0;
      near_m_ = 0.0;
      NoteNear(0.0, gap_, q.normal_W);
      Advance();
      return;
    }
    case Phase::kStep: {
      gap_ = q.phi_m - margin_m_;
      cos_in_ = -q.normal_W.dot(s_W_);
      last_normal_W_ = q.normal_W;
      if (std::abs(gap_) <= kHitTolerance_m) {
        FinishAt(t_, q);
        return;
      }
      if (gap_ > 0.0) {
        if (!bracketed_) NoteNear(t_, gap_, q.normal_W);
        if (bracketed_ && kept_side_ == +1) gap_in_ *= 0.5;
        t_out_ = t_, gap_out_ = gap_;
        kept_side_ = -1;
      } else {
        if (bracketed_ && kept_side_ == -1) gap_out_ *= 0.5;
        t_in_ = t_, gap_in_ = gap_;
        kept_side_ = +1;
        bracketed_ = true;
      }
      ++step_;
      Advance();
      return;
    }
    case Phase::kFinal:
      FinishAt(t_, q);
      return;
    case Phase::kDone:
      return;
  }
}

void StalkMarch::FinishGrazing() noexcept {
  // g(t) = gap + B (t − t_) + A (t − t_)², through (t_, gap_), (t_before_, gap_before_),
  // (t_earlier_, gap_earlier_).
  const double u1 = t_before_ - t_, u2 = t_earlier_ - t_;
  if (!(gap_ > 0.0) || step_ < 2 || !(u1 < 0.0) || !(u2 < u1)) {
    Finish(0.0);
    return;
  }
  const double d1 = (gap_before_ - gap_) / u1, d2 = (gap_earlier_ - gap_) / u2;  // B + A u
  const double A = (d1 - d2) / (u1 - u2), B = d1 - A * u1;
  double t_hit = 0.0;
  if (A > 0.0) {
    const double disc = B * B - 4.0 * A * gap_;
    if (!(B < 0.0) || !(disc >= 0.0)) {
      Finish(0.0);  // the parabola turns back above the level: a miss
      return;
    }
    t_hit = t_ + (-B - std::sqrt(disc)) / (2.0 * A);
  } else {
    if (!(B < 0.0)) {
      Finish(0.0);
      return;
    }
    t_hit = t_ - gap_ / B;  // still closing in without turning: the secant's root
  }
  const double cos_hit = -(B + 2.0 * A * (t_hit - t_));
  if (!(t_hit < aura_m_) || !(cos_hit > 0.0)) {
    Finish(0.0);
    return;
  }
  crossing_t_m_ = t_hit;
  normal_W_ = last_normal_W_;
  Finish((aura_m_ - t_hit) * std::min(1.0, cos_hit));
}

void StalkMarch::Advance() noexcept {
  if (step_ == kTraceSteps) {
    if (bracketed_) {
      t_ = BracketCrossing();
      pending_W_ = root_W_ + t_ * s_W_;
      phase_ = Phase::kFinal;
      return;
    }
    // Still closing in without a bracket, at grazing incidence (the capped steps converge
    // slowly there). The parabola through the last three readings decides: if its minimum lies
    // above the level the ray passes the region and reads nothing (a tangent-plane extrapolation
    // would report hits on rays that miss a convex region by a few µm); if it reaches the level,
    // its first root is the crossing. Both readings go to zero as the ray turns tangent, so the
    // reading stays continuous from hit to miss. On a sampled field the near touch takes that
    // role (the header): a parabola through three readings of a terrace extrapolates noise.
    if (level_tolerance_m_ > 0.0) {
      FinishNear();
    } else {
      FinishGrazing();
    }
    return;
  }
  if (!bracketed_) {
    // Outside, not heading for the nearest surface and no nearer than the last point: the ray
    // has passed its closest approach and misses (exact for convex regions). A normal that
    // turns away while the gap still shrinks (trilinear voxel normals tilt near curved
    // surfaces) gets a plain sphere-tracing step instead, which cannot overshoot.
    if (cos_in_ <= 0.0 && (step_ == 0 || gap_ >= gap_before_)) {
      FinishNear();
      return;
    }
    double advance = cos_in_ > 0.0 ? gap_ / std::max(cos_in_, kMinCosine) : gap_;
    if (step_ > 0 && gap_ < gap_before_) {
      // The secant's root uses φ itself rather than the blended normal, so it converges where
      // the plane steps creep (their slope is off by the normal's tilt).
      const double secant = gap_ * (t_ - t_before_) / (gap_before_ - gap_);
      advance = std::max(advance, std::min(secant, gap_ / kMinCosine));
    }
    gap_earlier_ = gap_before_, t_earlier_ = t_before_;
    gap_before_ = gap_;
    t_before_ = t_;
    t_ += advance;
    if (t_ >= aura_m_ + kHitTolerance_m) {  // the crossing lies beyond the satellite
      FinishNear();
      return;
    }
  } else {
    t_ = BracketCrossing();
  }
  pending_W_ = root_W_ + t_ * s_W_;
  phase_ = Phase::kStep;
}

}  // namespace hapnav::haptics
