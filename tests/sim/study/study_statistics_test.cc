#include "sim/study/study_statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/teleop/random.h"

namespace hapnav::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kPi = std::acos(-1.0);

// Expects `call` to throw std::invalid_argument whose message contains every one of `parts`.
template <class Call>
void ExpectInvalid(Call call, const std::vector<std::string>& parts) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected one mentioning " << parts.front();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const std::string& part : parts) EXPECT_NE(what.find(part), std::string::npos) << what << " lacks " << part;
  }
}

// ---------------------------------------------------------------------------------------------
// Summarise

TEST(Summarise, TextbookSample) {
  // {2, 4, 4, 4, 5, 5, 7, 9}: mean 5, Σ(x − x̄)² = 9 + 1 + 1 + 1 + 0 + 0 + 4 + 16 = 32, so the
  // sample SD is √(32/7) and the standard error √(32/7)/√8 = √(4/7). Every step is a few roundings
  // of numbers of order 10: 1e-14 relative covers them.
  const SampleSummary s = Summarise({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_NEAR(s.mean, 5.0, 1e-14);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-14);
  EXPECT_NEAR(s.standard_error, std::sqrt(4.0 / 7.0), 1e-14);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
}

TEST(Summarise, OneValueAndEqualValuesHaveZeroSdExactly) {
  const SampleSummary one = Summarise({62.8});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 62.8);
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.standard_error, 0.0);
  EXPECT_EQ(one.min, 62.8);
  EXPECT_EQ(one.max, 62.8);
  // 0.1 · 3 / 3 is not 0.1 in double; equal values must still give their value and SD 0.
  const SampleSummary same = Summarise({0.1, 0.1, 0.1});
  EXPECT_EQ(same.mean, 0.1);
  EXPECT_EQ(same.sd, 0.0);
}

TEST(Summarise, RefusesEmptyAndNonFinite) {
  ExpectInvalid([] { Summarise({}); }, {"Summarise", "empty"});
  ExpectInvalid([] { Summarise({1.0, kNaN}); }, {"Summarise", "values[1]", "nan"});
  ExpectInvalid([] { Summarise({-kInf, 1.0}); }, {"Summarise", "values[0]", "inf"});
  ExpectInvalid([] { Summarise({1e308, 1e308, 0.0}); }, {"Summarise", "overflows"});
}

// ---------------------------------------------------------------------------------------------
// Paired t-test

// Boost's t CDF and the closed forms below are each within a few ulp; the p-values are of order
// 0.1, so 1e-13 absolute is far above rounding and far below any real error (a wrong df or a
// one-sided p is off by ≥ 0.05).
constexpr double kPTolerance = 1e-13;

TEST(PairedTTest, DfOneAgainstTheCauchyClosedForm) {
  // d = a − b = {2, 3}: d̄ = 2.5, s_d = √((0.25 + 0.25)/1) = √0.5, SE = √0.5/√2 = 0.5, t = 5.
  // With df = 1 Student's t is the Cauchy distribution: P(|T| ≥ t) = 1 − (2/π)·atan(t).
  const PairedTTestResult r = PairedTTest({3, 5}, {1, 2});
  EXPECT_EQ(r.n, 2);
  EXPECT_EQ(r.df, 1);
  EXPECT_NEAR(r.mean_difference, 2.5, 1e-15);
  EXPECT_NEAR(r.sd_difference, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(r.t, 5.0, 1e-14);
  EXPECT_NEAR(r.p_two_sided, 1.0 - 2.0 / kPi * std::atan(5.0), kPTolerance);
}

TEST(PairedTTest, DfTwoAgainstItsClosedForm) {
  // d = {1, 2, 6}: d̄ = 3, Σ(d − d̄)² = 4 + 1 + 9 = 14, s_d = √7, t = 3/√(7/3).
  // With df = 2: P(|T| ≥ t) = 1 − t/√(2 + t²).
  const PairedTTestResult r = PairedTTest({1, 2, 6}, {0, 0, 0});
  const double t = 3.0 / std::sqrt(7.0 / 3.0);
  EXPECT_EQ(r.df, 2);
  EXPECT_NEAR(r.mean_difference, 3.0, 1e-15);
  EXPECT_NEAR(r.sd_difference, std::sqrt(7.0), 1e-14);
  EXPECT_NEAR(r.t, t, 1e-14);
  EXPECT_NEAR(r.p_two_sided, 1.0 - t / std::sqrt(2.0 + t * t), kPTolerance);
  // A negative mean difference: same |t|, same p.
  const PairedTTestResult neg = PairedTTest({0, 0, 0}, {1, 2, 6});
  EXPECT_NEAR(neg.t, -t, 1e-14);
  EXPECT_NEAR(neg.p_two_sided, r.p_two_sided, kPTolerance);
}

TEST(PairedTTest, SwappingTheSamplesNegatesTAndKeepsP) {
  SplitMix64 rng(7);
  for (int n = 2; n <= 40; n += 3) {
    std::vector<double> a(n), b(n);
    for (int i = 0; i < n; ++i) {
      a[i] = 60.0 + 10.0 * rng.Normal();
      b[i] = 65.0 + 10.0 * rng.Normal();
    }
    const PairedTTestResult ab = PairedTTest(a, b);
    const PairedTTestResult ba = PairedTTest(b, a);
    // a − b and b − a are exact negations of each other, so is every sum: the results are exact.
    EXPECT_EQ(ab.t, -ba.t) << n;
    EXPECT_EQ(ab.mean_difference, -ba.mean_difference) << n;
    EXPECT_EQ(ab.sd_difference, ba.sd_difference) << n;
    EXPECT_EQ(ab.p_two_sided, ba.p_two_sided) << n;
    EXPECT_GT(ab.p_two_sided, 0.0);
    EXPECT_LE(ab.p_two_sided, 1.0);
  }
}

TEST(PairedTTest, PValueFallsAsTheShiftGrows) {
  // Same scatter, growing shift: |t| grows linearly, so p must strictly fall.
  const std::vector<double> noise = {0.3, -0.2, 0.5, -0.4, 0.1, -0.3, 0.2, 0.0};
  double previous = 1.0;
  for (double shift : {0.05, 0.1, 0.2, 0.4, 0.8}) {
    std::vector<double> a = noise;
    for (double& v : a) v += shift;
    const double p = PairedTTest(a, std::vector<double>(noise.size(), 0.0)).p_two_sided;
    EXPECT_LT(p, previous) << shift;
    previous = p;
  }
}

TEST(PairedTTest, DegenerateDifferences) {
  // All differences zero: no evidence of any difference.
  const PairedTTestResult zero = PairedTTest({3, 1, 4}, {3, 1, 4});
  EXPECT_EQ(zero.t, 0.0);
  EXPECT_EQ(zero.p_two_sided, 1.0);
  EXPECT_EQ(zero.sd_difference, 0.0);
  // The same non-zero difference for everyone: s_d = 0, t = ±∞, p = 0.
  const PairedTTestResult up = PairedTTest({3.5, 1.5, 4.5}, {3, 1, 4});
  EXPECT_EQ(up.t, kInf);
  EXPECT_EQ(up.p_two_sided, 0.0);
  EXPECT_EQ(up.mean_difference, 0.5);
  const PairedTTestResult down = PairedTTest({3, 1, 4}, {3.5, 1.5, 4.5});
  EXPECT_EQ(down.t, -kInf);
  EXPECT_EQ(down.p_two_sided, 0.0);
}

TEST(PairedTTest, RefusesBadInput) {
  ExpectInvalid([] { PairedTTest({1, 2, 3}, {1, 2}); }, {"PairedTTest", "a has 3", "b has 2"});
  ExpectInvalid([] { PairedTTest({1}, {2}); }, {"PairedTTest", "at least 2 pairs", "got 1"});
  ExpectInvalid([] { PairedTTest({}, {}); }, {"PairedTTest", "at least 2 pairs"});
  ExpectInvalid([] { PairedTTest({1, 2}, {1, kNaN}); }, {"PairedTTest", "b[1]", "not finite"});
  ExpectInvalid([] { PairedTTest({kInf, 2}, {1, 1}); }, {"PairedTTest", "a[0]", "not finite"});
  ExpectInvalid([] { PairedTTest({1e308, 2}, {-1e308, 1}); }, {"PairedTTest", "a[0] - b[0]", "overflows"});
  ExpectInvalid(
      [] {
        PairedTTest({1e308, 1e308, 0}, {0, 0, 0});
      },
      {"PairedTTest", "sum of the differences", "overflows"});
}

// ---------------------------------------------------------------------------------------------
// Wilcoxon signed-rank

// Average ranks of |d| by counting (independent of the implementation's sort): rank_i = #{|d_j| <
// |d_i|} + (#{|d_j| = |d_i|} + 1)/2.
std::vector<double> AverageRanks(const std::vector<double>& d) {
  std::vector<double> ranks;
  for (const double di : d) {
    int below = 0;
    int equal = 0;
    for (const double dj : d) {
      below += std::fabs(dj) < std::fabs(di);
      equal += std::fabs(dj) == std::fabs(di);
    }
    ranks.push_back(below + (equal + 1) / 2.0);
  }
  return ranks;
}

std::vector<double> NonZeroDifferences(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] - b[i] != 0.0) d.push_back(a[i] - b[i]);
  }
  return d;
}

// The exact two-sided p by brute force: every one of the 2ⁿ sign patterns of the ranks, equally
// likely under H0; p = min(1, 2·min(#{W+ ≤ w+}, #{W+ ≥ w+})/2ⁿ).
double BruteForceP(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> d = NonZeroDifferences(a, b);
  const std::vector<double> ranks = AverageRanks(d);
  const std::size_t n = d.size();
  double observed = 0.0;
  for (std::size_t i = 0; i < n; ++i) observed += d[i] > 0 ? ranks[i] : 0.0;
  std::uint64_t lower = 0;
  std::uint64_t upper = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    double w = 0.0;
    for (std::size_t i = 0; i < n; ++i) w += (mask >> i) & 1 ? ranks[i] : 0.0;  // sums of halves: exact
    lower += w <= observed;
    upper += w >= observed;
  }
  return std::min(1.0, 2.0 * static_cast<double>(std::min(lower, upper)) / std::ldexp(1.0, static_cast<int>(n)));
}

TEST(WilcoxonSignedRank, TextbookValuesForAllPositiveDifferences) {
  // n = 5 and n = 6, every difference positive: W− = 0 is the most extreme of the 2ⁿ patterns, so
  // the two-sided p is 2/2ⁿ (the smallest p these n can give; 0.0625 and 0.03125 in the tables).
  const WilcoxonResult five = WilcoxonSignedRank({1, 2, 3, 4, 5}, {0, 0, 0, 0, 0});
  EXPECT_EQ(five.method, WilcoxonMethod::kExact);
  EXPECT_EQ(five.n, 5);
  EXPECT_EQ(five.w_plus, 15.0);
  EXPECT_EQ(five.w_minus, 0.0);
  EXPECT_EQ(five.statistic, 0.0);
  EXPECT_EQ(five.p_two_sided, 0.0625);
  EXPECT_EQ(WilcoxonSignedRank({0, 0, 0, 0, 0, 0}, {1.5, 2, 3, 4, 5, 6}).p_two_sided, 0.03125);
}

TEST(WilcoxonSignedRank, TiesGetAverageRanksAndAnExactP) {
  // d = {1, 1, −2, 3}: ranks 1.5, 1.5, 3, 4; W+ = 7, W− = 3. Doubled ranks {3, 3, 6, 8}; their 16
  // subset sums are 0 3 3 6 6 8 9 9 11 11 12 14 14 17 17 20, the doubled W+ is 14: 5 patterns are
  // ≥ 14 and 13 are ≤ 14, so p = 2·5/16.
  const WilcoxonResult r = WilcoxonSignedRank({1, 1, -2, 3}, {0, 0, 0, 0});
  EXPECT_EQ(r.w_plus, 7.0);
  EXPECT_EQ(r.w_minus, 3.0);
  EXPECT_EQ(r.statistic, 3.0);
  EXPECT_EQ(r.p_two_sided, 0.625);
}

TEST(WilcoxonSignedRank, ExactPMatchesBruteForceOverAllSignPatterns) {
  // Both p are a count below 2⁵³ times a power of two, so they must agree exactly.
  SplitMix64 rng(2024);
  for (int n = 1; n <= 14; ++n) {
    for (int trial = 0; trial < 6; ++trial) {
      std::vector<double> a(n), b(n);
      for (int i = 0; i < n; ++i) {
        if (trial % 2 == 0) {  // error counts: small integers, many ties and some zero differences
          a[i] = static_cast<double>(rng.UniformInt(6));
          b[i] = static_cast<double>(rng.UniformInt(4));
        } else {  // times: continuous, no ties
          a[i] = 60.0 + 10.0 * rng.Normal();
          b[i] = 62.0 + 10.0 * rng.Normal();
        }
      }
      const WilcoxonResult r = WilcoxonSignedRank(a, b);
      ASSERT_EQ(r.method, WilcoxonMethod::kExact);
      const int m = static_cast<int>(NonZeroDifferences(a, b).size());
      ASSERT_EQ(r.n, m);
      ASSERT_EQ(r.n_zero, n - m);
      ASSERT_EQ(r.w_plus + r.w_minus, m * (m + 1) / 2.0) << "n " << n << " trial " << trial;
      ASSERT_EQ(r.p_two_sided, BruteForceP(a, b)) << "n " << n << " trial " << trial;
    }
  }
}

TEST(WilcoxonSignedRank, SwappingTheSamplesSwapsWPlusAndWMinus) {
  SplitMix64 rng(99);
  for (const int n : {3, 8, 16, 40, 70}) {
    std::vector<double> a(n), b(n);
    for (int i = 0; i < n; ++i) {
      a[i] = static_cast<double>(rng.UniformInt(5));
      b[i] = static_cast<double>(rng.UniformInt(3));
    }
    const WilcoxonResult ab = WilcoxonSignedRank(a, b);
    const WilcoxonResult ba = WilcoxonSignedRank(b, a);
    EXPECT_EQ(ab.w_plus, ba.w_minus) << n;
    EXPECT_EQ(ab.w_minus, ba.w_plus) << n;
    EXPECT_EQ(ab.statistic, ba.statistic) << n;
    // Exact: the null distribution is symmetric, so the two tails swap. Normal: |W+ − μ| is the
    // same. Either way the same p up to the order of a sum (1e-15).
    EXPECT_NEAR(ab.p_two_sided, ba.p_two_sided, 1e-15) << n;
  }
}

TEST(WilcoxonSignedRank, ZeroDifferencesAreDropped) {
  const std::vector<double> a = {5, 3, 3, 7, 2, 4, 6, 1};
  const std::vector<double> b = {5, 1, 3, 2, 2, 1, 6, 0};  // zeros at 0, 2, 4, 6
  const WilcoxonResult with_zeros = WilcoxonSignedRank(a, b);
  const WilcoxonResult without = WilcoxonSignedRank({3, 7, 4, 1}, {1, 2, 1, 0});
  EXPECT_EQ(with_zeros.n, 4);
  EXPECT_EQ(with_zeros.n_zero, 4);
  EXPECT_EQ(without.n_zero, 0);
  EXPECT_EQ(with_zeros.w_plus, without.w_plus);
  EXPECT_EQ(with_zeros.p_two_sided, without.p_two_sided);
  EXPECT_EQ(with_zeros.p_two_sided, 0.125);  // 4 positive differences: 2/2⁴
}

TEST(WilcoxonSignedRank, AllZeroDifferencesAndOnePair) {
  const WilcoxonResult zero = WilcoxonSignedRank({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(zero.n, 0);
  EXPECT_EQ(zero.n_zero, 3);
  EXPECT_EQ(zero.w_plus, 0.0);
  EXPECT_EQ(zero.w_minus, 0.0);
  EXPECT_EQ(zero.p_two_sided, 1.0);
  EXPECT_EQ(zero.method, WilcoxonMethod::kExact);
  EXPECT_EQ(WilcoxonSignedRank({1, 2, 3}, {1, 2, 3}, WilcoxonMethod::kNormalApproximation).p_two_sided, 1.0);
  // One non-zero difference: W+ is 0 or 1 with probability ½ each, both tails hold ½: p = 1.
  EXPECT_EQ(WilcoxonSignedRank({2}, {1}).p_two_sided, 1.0);
}

TEST(WilcoxonSignedRank, AutomaticMethodSwitchesAboveFiftyNonZeroDifferences) {
  std::vector<double> a(60, 1.0);
  std::vector<double> b(60, 0.0);
  for (int i = 0; i < 60; ++i) a[i] = (i % 3 == 0 ? -1.0 : 1.0) * (i + 1);
  EXPECT_EQ(WilcoxonSignedRank(a, b).method, WilcoxonMethod::kNormalApproximation);
  // Ten zero differences leave 50: exact (the choice counts the differences used).
  for (int i = 0; i < 10; ++i) b[i] = a[i];
  const WilcoxonResult fifty = WilcoxonSignedRank(a, b);
  EXPECT_EQ(fifty.n, 50);
  EXPECT_EQ(fifty.method, WilcoxonMethod::kExact);
  b[10] = a[10];
  EXPECT_EQ(WilcoxonSignedRank(a, b).method, WilcoxonMethod::kExact);  // 49
  EXPECT_EQ(ToString(WilcoxonMethod::kExact), "exact");
  EXPECT_EQ(ToString(WilcoxonMethod::kNormalApproximation), "normal");
}

// The textbook normal approximation, with σ² from the ranks themselves: W+ = Σ r_i·B_i with
// independent B_i ~ Bernoulli(½) has variance Σ r_i²/4 — which the tie-corrected formula
// n(n+1)(2n+1)/24 − Σ(t³ − t)/48 must equal.
double TextbookNormalP(const std::vector<double>& d) {
  const std::vector<double> ranks = AverageRanks(d);
  double w_plus = 0.0;
  double sum_r2 = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    w_plus += d[i] > 0 ? ranks[i] : 0.0;
    sum_r2 += ranks[i] * ranks[i];
  }
  const double n = static_cast<double>(d.size());
  const double z = std::max(0.0, std::fabs(w_plus - n * (n + 1) / 4) - 0.5) / std::sqrt(sum_r2 / 4);
  return std::min(1.0, std::erfc(z / std::sqrt(2.0)));  // 2(1 − Φ(z))
}

TEST(WilcoxonSignedRank, NormalApproximationMatchesTheTextbookFormula) {
  // std::erfc and Boost's normal CDF agree to a few ulp; z is a handful of roundings. 1e-12
  // relative is well above that and far below a missing correction (the continuity correction
  // alone moves p by ≈ φ(z)/σ ≈ 1e-3 relative here; the tie correction by more).
  SplitMix64 rng(5);
  for (const bool ties : {false, true}) {
    for (const int n : {51, 60, 120}) {
      for (int trial = 0; trial < 4; ++trial) {
        std::vector<double> a(n), b(n, 0.0);
        for (int i = 0; i < n; ++i) {
          const double magnitude = ties ? static_cast<double>(1 + i % 7) : static_cast<double>(i + 1);
          a[i] = (rng.Uniform01() < 0.3 + 0.1 * trial ? -1.0 : 1.0) * magnitude;
        }
        const WilcoxonResult r = WilcoxonSignedRank(a, b);
        ASSERT_EQ(r.method, WilcoxonMethod::kNormalApproximation);
        const double expected = TextbookNormalP(a);
        EXPECT_NEAR(r.p_two_sided, expected, 1e-12 * expected) << "ties " << ties << " n " << n << " trial " << trial;
      }
    }
  }
}

TEST(WilcoxonSignedRank, NormalApproximationIsCloseToExactAtFifty) {
  // The one-term Edgeworth expansion bounds the error of the normal approximation (with continuity
  // correction) of each tail by |γ₂|/24 · max_z |φ(z)(z³ − 3z)| = |γ₂|/24 · 0.5506 (at z ≈ 0.742);
  // W+ = Σ r_i·B_i is symmetric, so the skewness term vanishes, and its excess kurtosis is
  // γ₂ = κ₄/σ⁴ = −2·Σr⁴/(Σr²)² (κ₄ of a fair Bernoulli is −1/8). At n = 50 without ties γ₂ ≈
  // −0.071, so the two-sided p may differ by 2·0.071/24·0.55 ≈ 3.3e-3; 1.5× that leaves room for
  // the next terms (O(1/n²)) and the lattice remainder of the continuity correction.
  SplitMix64 rng(11);
  for (const bool ties : {false, true}) {
    for (int trial = 0; trial < 12; ++trial) {
      const int n = 50;
      std::vector<double> a(n), b(n, 0.0);
      for (int i = 0; i < n; ++i) {
        // With ties: pairs of equal |d| (25 groups of 2), as paired error counts give.
        const double magnitude = ties ? static_cast<double>(1 + i / 2) : static_cast<double>(i + 1);
        a[i] = (rng.Uniform01() < 0.5 - 0.02 * trial ? -1.0 : 1.0) * magnitude;
      }
      const std::vector<double> ranks = AverageRanks(a);
      double r2 = 0.0;
      double r4 = 0.0;
      for (const double r : ranks) {
        r2 += r * r;
        r4 += r * r * r * r;
      }
      const double gamma2 = 2.0 * r4 / (r2 * r2);
      const double tolerance = 1.5 * 2.0 * gamma2 / 24.0 * 0.5506;
      const WilcoxonResult exact = WilcoxonSignedRank(a, b, WilcoxonMethod::kExact);
      const WilcoxonResult normal = WilcoxonSignedRank(a, b, WilcoxonMethod::kNormalApproximation);
      ASSERT_EQ(exact.method, WilcoxonMethod::kExact);
      ASSERT_EQ(normal.method, WilcoxonMethod::kNormalApproximation);
      EXPECT_EQ(exact.w_plus, normal.w_plus);
      EXPECT_NEAR(normal.p_two_sided, exact.p_two_sided, tolerance)
          << "ties " << ties << " trial " << trial << " W+ " << exact.w_plus;
    }
  }
}

TEST(WilcoxonSignedRank, ExactCanBeForcedUpToItsLimit) {
  std::vector<double> a(63), b(63, 0.0);
  for (int i = 0; i < 63; ++i) a[i] = i + 1.0;
  ExpectInvalid([&] { WilcoxonSignedRank(a, b, WilcoxonMethod::kExact); },
                {"WilcoxonSignedRank", "at most 62", "got 63"});
  a.pop_back();
  b.pop_back();
  // 62 positive differences: p = 2/2⁶², the count fits the 64-bit DP.
  EXPECT_EQ(WilcoxonSignedRank(a, b, WilcoxonMethod::kExact).p_two_sided, std::ldexp(1.0, -61));
}

TEST(WilcoxonSignedRank, RefusesBadInput) {
  ExpectInvalid([] { WilcoxonSignedRank({1, 2}, {1}); }, {"WilcoxonSignedRank", "a has 2", "b has 1"});
  ExpectInvalid([] { WilcoxonSignedRank({}, {}); }, {"WilcoxonSignedRank", "at least 1 pair,"});
  ExpectInvalid([] { WilcoxonSignedRank({1, kNaN}, {1, 2}); }, {"WilcoxonSignedRank", "a[1]", "not finite"});
  ExpectInvalid([] { WilcoxonSignedRank({1, 2}, {kInf, 2}); }, {"WilcoxonSignedRank", "b[0]", "not finite"});
  ExpectInvalid([] { WilcoxonSignedRank({-1e308}, {1e308}); }, {"WilcoxonSignedRank", "overflows"});
}

}  // namespace
}  // namespace hapnav::sim
