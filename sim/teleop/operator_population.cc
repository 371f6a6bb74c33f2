#include "sim/teleop/operator_population.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"
#include "sim/teleop/random.h"

namespace hapnav::sim {
namespace {

double DrawTruncated(const TruncatedNormal& d, SplitMix64& rng) {
  if (d.sd == 0.0) return d.mean;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double x = d.mean + d.sd * rng.Normal();
    if (x >= d.min && x <= d.max) return x;
  }
  return rng.Uniform(d.min, d.max);
}

}  // namespace

void TruncatedNormal::Validate(const char* field) const {
  constexpr haptics::ConfigCheck Require("OperatorPopulation");
  const std::string f(field);
  Require.NonNegative(f + ".sd", sd);
  Require.Finite(f + ".min", min);
  Require.Finite(f + ".max", max);
  Require(std::isfinite(mean) && mean >= min && mean <= max, f + ".mean", "finite and in [min, max]", mean);
}

void OperatorPopulation::Validate() const {
  hand_mass_kg.Validate("hand_mass_kg");
  hand_stiffness_N_per_m.Validate("hand_stiffness_N_per_m");
  hand_damping_N_s_per_m.Validate("hand_damping_N_s_per_m");
  tremor_rms_m.Validate("tremor_rms_m");
  reaction_delay_s.Validate("reaction_delay_s");
  reaction_threshold_N.Validate("reaction_threshold_N");
  nominal_speed_m_per_s.Validate("nominal_speed_m_per_s");
  base.Validate();
  // Every operator the ranges allow must be valid: check the parameters at both ends of each range.
  for (int corner = 0; corner < 2; ++corner) {
    OperatorTraits p = base;
    const auto pick = [corner](const TruncatedNormal& d) { return corner == 0 ? d.min : d.max; };
    p.hand.mass_kg = pick(hand_mass_kg);
    p.hand.stiffness_N_per_m = pick(hand_stiffness_N_per_m);
    p.hand.damping_N_s_per_m = pick(hand_damping_N_s_per_m);
    p.tremor.rms_m = pick(tremor_rms_m);
    p.reaction.delay_s = pick(reaction_delay_s);
    p.reaction.threshold_N = pick(reaction_threshold_N);
    p.reaction.full_N = p.reaction.threshold_N + (base.reaction.full_N - base.reaction.threshold_N);
    p.nominal_speed_m_per_s = pick(nominal_speed_m_per_s);
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("OperatorPopulation: the range ") +
                                  (corner == 0 ? "minimum" : "maximum") + " gives an invalid operator: " + e.what());
    }
  }
}

OperatorTraits OperatorPopulation::Draw(std::uint64_t seed, std::uint64_t index) const {
  Validate();
  SplitMix64 rng(DeriveSeed(seed, index));
  OperatorTraits p = base;
  // A fixed order of draws: adding a field at the end keeps the earlier ones of every operator.
  p.hand.mass_kg = DrawTruncated(hand_mass_kg, rng);
  p.hand.stiffness_N_per_m = DrawTruncated(hand_stiffness_N_per_m, rng);
  p.hand.damping_N_s_per_m = DrawTruncated(hand_damping_N_s_per_m, rng);
  p.tremor.rms_m = DrawTruncated(tremor_rms_m, rng);
  p.reaction.delay_s = DrawTruncated(reaction_delay_s, rng);
  p.reaction.threshold_N = DrawTruncated(reaction_threshold_N, rng);
  p.reaction.full_N = p.reaction.threshold_N + (base.reaction.full_N - base.reaction.threshold_N);
  p.nominal_speed_m_per_s = DrawTruncated(nominal_speed_m_per_s, rng);
  p.seed = rng.Next();
  return p;
}

}  // namespace hapnav::sim
