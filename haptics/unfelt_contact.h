#pragma once
// Unfelt contacts (issue 12, "nothing unfelt goes unreported"): the ticks where the tool's real
// surface is in untouchable tissue while a force model's force is below half of what its mapping
// owes at that depth. The one rule that `hapnav run` / `compare` (sim/scenario/scenario_runner.h) and the
// study's closed loop (sim/study/closed_loop.h) both apply.
//
// The rule, per model, per tick:
//  - depth d = max(0, −φ_tool), with φ_tool the signed distance from the tool's real surface to
//    the untouchable region as ToolSurfaceDistance reads it on the region the models read (the
//    runs' `tool_distance`); the tool is in contact when d > 0;
//  - owed force g(m + δ + d), with the model's mapping g, margin m and aura δ (its satellites'
//    SatelliteSet::aura_m): what a satellite of the model reads when it faces a flat face of the
//    region squarely, its root at the tool's deepest point — it stands δ outside the tool
//    surface, so φ(p_i) = −(d + δ) and x_i = m − φ(p_i) = m + δ + d. For the paper's linear
//    mapping that is k·(m + δ + d), k = 350 N/m. The surface models and the tip probe have
//    δ = m = 0 and owe g(d); a saturating or table mapping owes its own g, not the slope's line;
//  - the tick is unfelt when the model's |F| < ½·g(m + δ + d) (kFeltFraction): ½ = cos 60°, so a
//    model whose nearest satellite is within 60° of the face normal (cube26's directions are at
//    most 45° apart; Fibonacci layouts closer) passes on a flat face, and one that misses the
//    contact — no satellite or stalk meets it, the force is zero or nearly — fails.
//
// Everything here is noexcept and allocates nothing after construction: a tally is integer
// increments and a max, cheap enough for the 1 kHz path.

#include <cstdint>
#include <optional>

#include "haptics/force_model.h"
#include "haptics/mapping_function.h"

namespace hapnav::haptics {

/// The rule above for one model: its mapping g, margin m and aura δ.
class UnfeltContactRule {
 public:
  /// A contact is felt when |F| ≥ kFeltFraction · g(m + δ + d).
  static constexpr double kFeltFraction = 0.5;

  /// Throws std::invalid_argument naming the value unless margin_m and aura_m are finite and ≥ 0.
  UnfeltContactRule(MappingFunction mapping, double margin_m, double aura_m);
  /// The rule for `model`: model.mapping(), model.margin_m() and model.satellites().aura_m (0 for
  /// the surface models and the tip probe, whose points lie on the tool surface).
  static UnfeltContactRule For(const ForceModel& model);

  /// The force owed at depth d (m): g(m + δ + d) in N for d > 0; 0 when d ≤ 0 or NaN (no contact).
  double OwedForce_N(double depth_m) const noexcept;
  /// Whether a tick with the tool's surface `depth_m` deep in the region (d above) and a model
  /// force of magnitude `force_N` is an unfelt contact: d > 0 and not |F| ≥ ½·g(m + δ + d) (a NaN
  /// force counts as unfelt).
  bool Unfelt(double depth_m, double force_N) const noexcept;

  double margin_m() const { return margin_m_; }
  double aura_m() const { return aura_m_; }
  const MappingFunction& mapping() const { return mapping_; }

 private:
  MappingFunction mapping_;
  double margin_m_;
  double aura_m_;
};

/// One model's tally over a run or a trial.
struct UnfeltContactCount {
  std::int64_t contact_ticks = 0;        ///< ticks with the tool's surface in the region (d > 0)
  std::int64_t unfelt_ticks = 0;         ///< of those, the unfelt ones (UnfeltContactRule::Unfelt)
  double deepest_unfelt_m = 0.0;         ///< the greatest d of an unfelt tick, m (0 when there is none)
  std::optional<double> first_unfelt_s;  ///< the time of the first unfelt tick, s

  /// Counts one tick at time t_s (s) with depth d = `depth_m` and force magnitude `force_N`.
  /// noexcept; allocates nothing.
  void Add(const UnfeltContactRule& rule, double t_s, double depth_m, double force_N) noexcept;
};

}  // namespace hapnav::haptics
