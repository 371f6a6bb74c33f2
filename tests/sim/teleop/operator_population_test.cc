#include "sim/teleop/operator_population.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hapnav::sim {
namespace {

bool SameOperator(const OperatorTraits& a, const OperatorTraits& b) {
  return a.hand.mass_kg == b.hand.mass_kg && a.hand.stiffness_N_per_m == b.hand.stiffness_N_per_m &&
         a.hand.damping_N_s_per_m == b.hand.damping_N_s_per_m && a.tremor.rms_m == b.tremor.rms_m &&
         a.reaction.delay_s == b.reaction.delay_s && a.reaction.threshold_N == b.reaction.threshold_N &&
         a.reaction.full_N == b.reaction.full_N && a.nominal_speed_m_per_s == b.nominal_speed_m_per_s &&
         a.seed == b.seed;
}

TEST(OperatorPopulation, OperatorIOfSeedSIsReproducibleOnItsOwn) {
  const OperatorPopulation population;
  const OperatorTraits third = population.Draw(16, 3);
  // Drawn again, alone or after others, in another population object: the same operator.
  for (int i = 0; i < 8; ++i) population.Draw(16, i);
  EXPECT_TRUE(SameOperator(population.Draw(16, 3), third));
  EXPECT_TRUE(SameOperator(OperatorPopulation{}.Draw(16, 3), third));
  // Other operators and other seeds differ.
  EXPECT_FALSE(SameOperator(population.Draw(16, 4), third));
  EXPECT_FALSE(SameOperator(population.Draw(17, 3), third));
  // The drawn operator is valid and keeps base's undrawn fields.
  EXPECT_NO_THROW(third.Validate());
  EXPECT_EQ(third.tremor.low_Hz, population.base.tremor.low_Hz);
  EXPECT_EQ(third.reaction.full_N - third.reaction.threshold_N,
            population.base.reaction.full_N - population.base.reaction.threshold_N);
}

TEST(OperatorPopulation, DrawsStayInTheirRangesWithTheTruncatedMoments) {
  // N(10, 2²) truncated to ±1.5σ = [7, 13]: symmetric, so the mean stays 10; the standard deviation
  // is σ·√(1 − 2·1.5·φ(1.5)/(2Φ(1.5) − 1)) = 2·√(1 − 3·0.129518/0.866386) ≈ 1.4853. Over N = 4000
  // operators the sample mean is within 5·1.4853/√N ≈ 0.117 of 10 (a 5σ band; the run is seeded),
  // and the sample standard deviation within 5·σ_t/√(2N) ≈ 0.083 of σ_t (its standard error for
  // a distribution this close to normal; kurtosis of a ±1.5σ truncation is below the normal's,
  // which narrows it further).
  OperatorPopulation population;
  population.hand_stiffness_N_per_m = {10.0, 2.0, 7.0, 13.0};
  const int N = 4000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < N; ++i) {
    const OperatorTraits p = population.Draw(5, i);
    ASSERT_GE(p.hand.stiffness_N_per_m, 7.0);
    ASSERT_LE(p.hand.stiffness_N_per_m, 13.0);
    // Every default distribution stays in its range too.
    ASSERT_GE(p.hand.mass_kg, population.hand_mass_kg.min);
    ASSERT_LE(p.hand.mass_kg, population.hand_mass_kg.max);
    ASSERT_GE(p.reaction.delay_s, population.reaction_delay_s.min);
    ASSERT_LE(p.reaction.delay_s, population.reaction_delay_s.max);
    ASSERT_GE(p.tremor.rms_m, population.tremor_rms_m.min);
    ASSERT_LE(p.tremor.rms_m, population.tremor_rms_m.max);
    sum += p.hand.stiffness_N_per_m;
    sum2 += p.hand.stiffness_N_per_m * p.hand.stiffness_N_per_m;
  }
  const double mean = sum / N;
  const double sd = std::sqrt(sum2 / N - mean * mean);
  const double sd_truncated = 2.0 * std::sqrt(1.0 - 3.0 * 0.129518 / 0.866386);
  EXPECT_NEAR(mean, 10.0, 5.0 * sd_truncated / std::sqrt(N));
  EXPECT_NEAR(sd, sd_truncated, 5.0 * sd_truncated / std::sqrt(2.0 * N));
}

TEST(OperatorPopulation, DegenerateSpreadsAndNarrowRanges) {
  OperatorPopulation population;
  population.hand_damping_N_s_per_m = {4.0, 0.0, 4.0, 4.0};     // sd = 0: the mean
  population.reaction_delay_s = {0.1, 0.05, 0.1, 0.1 + 1e-12};  // acceptance ~1e-11: the uniform fallback
  for (int i = 0; i < 20; ++i) {
    const OperatorTraits p = population.Draw(1, i);
    EXPECT_EQ(p.hand.damping_N_s_per_m, 4.0);
    EXPECT_GE(p.reaction.delay_s, 0.1);
    EXPECT_LE(p.reaction.delay_s, 0.1 + 1e-12);
  }
}

TEST(OperatorPopulation, ValidateNamesTheBadDistribution) {
  auto expect_field = [](const OperatorPopulation& p, const std::string& field) {
    try {
      p.Draw(0, 0);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  OperatorPopulation p;
  p.hand_mass_kg.sd = -1.0;
  expect_field(p, "hand_mass_kg.sd");
  p = {};
  p.tremor_rms_m.mean = 1.0;  // outside [min, max]
  expect_field(p, "tremor_rms_m.mean");
  p = {};
  p.nominal_speed_m_per_s.max = std::nan("");
  expect_field(p, "nominal_speed_m_per_s.max");
  p = {};
  p.hand_stiffness_N_per_m = {100.0, 50.0, 0.0, 300.0};  // a stiffness of 0 would be drawable
  expect_field(p, "hand.stiffness_N_per_m");
  p = {};
  p.base.reaction.relax_time_s = 0.0;
  expect_field(p, "reaction.relax_time_s");
}

}  // namespace
}  // namespace hapnav::sim
