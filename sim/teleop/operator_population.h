#pragma once
// A population of virtual operators (sim/teleop/virtual_operator.h) for in-silico user studies (the
// paper's §4: 16 examinees in two groups): per-operator parameters drawn from seeded, truncated
// normal distributions. Operator i of seed s is reproducible on its own — its draws come from the
// stream DeriveSeed(s, i) (sim/teleop/random.h), independent of how many operators are drawn and in
// which order.
//
// The default means and spreads are hapnav's plausible choices, not measurements: hand stiffness
// and damping of a pen grasp, tremor of the order of tens of micrometres RMS, a haptic reaction
// time of 0.1–0.2 s, hand speeds of a few cm/s at the master.

#include <cstdint>

#include "sim/teleop/virtual_operator.h"

namespace hapnav::sim {

/// A normal distribution N(mean, sd²) truncated to [min, max] (a physical range). Drawn by
/// rejection (up to 1000 normal draws); should all be rejected — which needs a range narrow
/// against sd, where the truncated density is nearly flat — a uniform draw in [min, max] stands
/// in. sd = 0 gives the mean.
struct TruncatedNormal {
  double mean = 0.0;
  double sd = 0.0;  ///< finite and ≥ 0
  double min = 0.0;
  double max = 0.0;  ///< finite, min ≤ mean ≤ max

  /// Throws std::invalid_argument naming `field` and the bad value.
  void Validate(const char* field) const;
};

struct OperatorPopulation {
  TruncatedNormal hand_mass_kg{0.1, 0.03, 0.02, 0.3};
  TruncatedNormal hand_stiffness_N_per_m{200.0, 60.0, 50.0, 600.0};
  TruncatedNormal hand_damping_N_s_per_m{3.0, 1.0, 0.5, 10.0};
  TruncatedNormal tremor_rms_m{30e-6, 10e-6, 5e-6, 100e-6};
  TruncatedNormal reaction_delay_s{0.15, 0.03, 0.08, 0.3};
  TruncatedNormal reaction_threshold_N{0.5, 0.15, 0.1, 1.5};
  TruncatedNormal nominal_speed_m_per_s{0.05, 0.015, 0.01, 0.15};
  /// Everything else (tremor band and components, reaction full-force margin, retreat, relax,
  /// min movement time). The drawn operator's F_full is threshold + (base.full_N −
  /// base.threshold_N): the same margin above its own threshold.
  OperatorTraits base;

  /// Throws std::invalid_argument naming the distribution (e.g. "hand_stiffness_N_per_m.sd") and
  /// the value, or base's field (OperatorTraits::Validate); also when a distribution's range lets
  /// a drawn operator fail OperatorTraits::Validate (e.g. a stiffness range reaching 0).
  void Validate() const;

  /// Operator `index` of `seed`: base with the drawn values, and its own tremor seed. The same
  /// (seed, index) gives the same operator. Throws what Validate throws.
  OperatorTraits Draw(std::uint64_t seed, std::uint64_t index) const;
};

}  // namespace hapnav::sim
