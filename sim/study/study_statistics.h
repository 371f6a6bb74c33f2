#pragma once
// Statistics of the in-silico user study (issue 5, the paper's Table 2): per-sample summaries and
// the two paired tests between the conditions "without support" (a) and "with support" (b) — the
// paper's paired t-test and, since error counts are small integers far from normal, the Wilcoxon
// signed-rank test.
//
// Paired data: a[i] and b[i] are the same operator's measurement (errors count, elapsed time in s)
// under the two conditions; the differences are d[i] = a[i] − b[i], so a positive mean difference
// means fewer errors / less time with support when a is "without".
//
// All functions are deterministic (same input → same bits), allocate freely (they are not on the
// haptic path) and throw std::invalid_argument naming the function, the argument and the bad value
// on bad input (docs/design.md §11).

#include <string_view>
#include <vector>

namespace hapnav::sim {

/// Summary of one sample x[0…n−1].
struct SampleSummary {
  int n = 0;          ///< number of values, ≥ 1
  double mean = 0.0;  ///< x̄ = Σx/n
  double sd = 0.0;    ///< sample SD s = √(Σ(x − x̄)²/(n − 1)); 0 for n = 1 or when all values are equal
  double min = 0.0;   ///< smallest value
  double max = 0.0;   ///< largest value
  double standard_error = 0.0;  ///< s/√n, the standard error of the mean
};

/// n, mean, sample SD (n − 1 denominator), min, max and standard error of `values`. When all
/// values are equal the mean is that value and the SD exactly 0 (no rounding residue).
/// Throws std::invalid_argument ("Summarise: …") for an empty sample, a non-finite value (naming
/// its index) or a sum that overflows.
SampleSummary Summarise(const std::vector<double>& values);

/// Paired (dependent-samples) t-test of H0: E[a − b] = 0 against the two-sided alternative
/// (Student 1908).
struct PairedTTestResult {
  int n = 0;                     ///< number of pairs, ≥ 2
  double mean_difference = 0.0;  ///< d̄ = Σ(a − b)/n
  double sd_difference = 0.0;    ///< s_d = √(Σ(d − d̄)²/(n − 1)), exactly 0 when all d are equal
  double t = 0.0;                ///< t = d̄ / (s_d/√n)
  int df = 0;                    ///< degrees of freedom, n − 1
  double p_two_sided = 1.0;      ///< P(|T_df| ≥ |t|) under H0, Student's t with df degrees of freedom
};

/// The paired t-test of `a` against `b` (d = a − b); the t CDF is Boost.Math's students_t.
/// Degenerate cases (all d equal, so s_d = 0):
///  - all differences zero: t = 0, p = 1 (no evidence of a difference);
///  - all differences equal and non-zero: t = ±∞ (the sign of d̄), p = 0.
/// Throws std::invalid_argument ("PairedTTest: …") when a and b differ in size (naming both
/// sizes), when there are fewer than 2 pairs, when a value is not finite (naming "a[i]" or "b[i]"),
/// or when a[i] − b[i] or the sum of the differences overflows.
PairedTTestResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b);

/// How the Wilcoxon p-value was computed.
enum class WilcoxonMethod {
  kExact,                ///< the exact null distribution of W+ (all 2ⁿ sign patterns), by dynamic programming
  kNormalApproximation,  ///< normal approximation with tie and continuity corrections
};

/// "exact" or "normal".
std::string_view ToString(WilcoxonMethod method) noexcept;

/// Up to this many non-zero differences the automatic choice is the exact p-value, above it the
/// normal approximation.
inline constexpr int kWilcoxonExactMaxN = 50;
/// The exact method can be forced up to this many non-zero differences: the DP counts sign
/// patterns in 64-bit integers (2⁶² of them at most).
inline constexpr int kWilcoxonExactLimitN = 62;

/// Wilcoxon signed-rank test (Wilcoxon 1945) of H0: the differences d = a − b are symmetric about 0,
/// two-sided.
///
/// Zero differences are dropped before ranking (Wilcoxon's convention, as R's wilcox.test), so n
/// counts the non-zero differences only. The |d| are ranked 1…n with ties (|d| equal as doubles)
/// given their average rank.
/// W+ = Σ ranks of d > 0, W− = Σ ranks of d < 0, W+ + W− = n(n + 1)/2; the statistic is
/// T = min(W+, W−).
///
/// p-value, two-sided, p = min(1, 2·min(P(W+ ≤ w+), P(W+ ≥ w+))) under H0, where each sign is + or −
/// with probability ½ independently:
///  - exact (n ≤ kWilcoxonExactMaxN): the distribution of W+ over the 2ⁿ sign patterns, counted by
///    dynamic programming over the ranks. Ranks are doubled (average ranks are multiples of ½, so
///    doubled ranks are integers), which keeps the distribution exact with ties: it is the
///    conditional null distribution given the tie pattern.
///  - normal (n > kWilcoxonExactMaxN): z = (|W+ − μ| − ½)/σ with μ = n(n + 1)/4 and
///    σ² = n(n + 1)(2n + 1)/24 − Σ(t³ − t)/48 over the groups of t tied |d| (the tie correction),
///    ½ the continuity correction (|W+ − μ| − ½ clamped at 0); p = 2(1 − Φ(z)) with Boost.Math's
///    normal distribution.
/// All differences zero (n = 0): W+ = W− = T = 0, p = 1, method kExact (the null distribution of an
/// empty sum is the point mass at 0).
struct WilcoxonResult {
  int n = 0;                 ///< non-zero differences used
  int n_zero = 0;            ///< zero differences dropped
  double w_plus = 0.0;       ///< W+, the sum of the ranks of the positive differences
  double w_minus = 0.0;      ///< W−, the sum of the ranks of the negative differences
  double statistic = 0.0;    ///< T = min(W+, W−)
  double p_two_sided = 1.0;  ///< the two-sided p-value above
  WilcoxonMethod method = WilcoxonMethod::kExact;
};

/// The signed-rank test of `a` against `b`, exact for n ≤ kWilcoxonExactMaxN non-zero differences,
/// normal approximation above. Throws std::invalid_argument ("WilcoxonSignedRank: …") when a and b
/// differ in size, are empty, hold a non-finite value (naming "a[i]" or "b[i]") or a[i] − b[i]
/// overflows.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b);

/// The same with the method forced (to compare the two, e.g. in tests). Also throws
/// std::invalid_argument when kExact is forced with more than kWilcoxonExactLimitN non-zero
/// differences.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b, WilcoxonMethod method);

}  // namespace hapnav::sim
