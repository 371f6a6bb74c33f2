#include "sim/study/study_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace hapnav::sim {
namespace {

[[noreturn]] void Fail(std::string_view function, const std::string& what) {
  throw std::invalid_argument(std::string(function) + ": " + what);
}

std::string Number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void RequireFinite(std::string_view function, std::string_view name, const std::vector<double>& x) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      Fail(function, std::string(name) + "[" + std::to_string(i) + "] is not finite (" + Number(x[i]) + ")");
    }
  }
}

// d = a − b after the checks shared by the paired tests.
std::vector<double> Differences(std::string_view function, const std::vector<double>& a, const std::vector<double>& b,
                                std::size_t min_pairs) {
  if (a.size() != b.size()) {
    Fail(function, "a has " + std::to_string(a.size()) + " values and b has " + std::to_string(b.size()) +
                       "; paired samples must have the same size");
  }
  if (a.size() < min_pairs) {
    Fail(function, "needs at least " + std::to_string(min_pairs) + (min_pairs == 1 ? " pair" : " pairs") + ", got " +
                       std::to_string(a.size()));
  }
  RequireFinite(function, "a", a);
  RequireFinite(function, "b", b);
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    d[i] = a[i] - b[i];
    if (!std::isfinite(d[i])) {
      Fail(function, "a[" + std::to_string(i) + "] - b[" + std::to_string(i) + "] overflows (" + Number(a[i]) + " - " +
                         Number(b[i]) + ")");
    }
  }
  return d;
}

// Mean and sample SD (two passes); exactly (x, 0) when all values equal x.
void MeanAndSd(std::string_view function, std::string_view name, const std::vector<double>& x, double& mean,
               double& sd) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  if (*lo == *hi) {
    mean = *lo;
    sd = 0.0;
    return;
  }
  const double n = static_cast<double>(x.size());
  mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double ss = 0.0;
  for (const double v : x) ss += (v - mean) * (v - mean);
  if (!std::isfinite(mean) || !std::isfinite(ss)) Fail(function, "the sum of the " + std::string(name) + " overflows");
  sd = std::sqrt(ss / (n - 1.0));
}

// Ranks of |d| (d all non-zero), doubled so that average ranks of ties are integers: a group of
// tied values at sorted positions i…j (1-based) gets rank (i + j)/2, doubled i + j.
std::vector<std::int64_t> DoubledRanks(const std::vector<double>& d, std::vector<std::int64_t>& tie_sizes) {
  const std::size_t n = d.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return std::fabs(d[i]) < std::fabs(d[j]); });
  std::vector<std::int64_t> ranks(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
    const auto doubled = static_cast<std::int64_t>(i + 1 + j + 1);
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = doubled;
    tie_sizes.push_back(static_cast<std::int64_t>(j - i + 1));
    i = j + 1;
  }
  return ranks;
}

// Exact two-sided p of the doubled W+ `w2`, given the doubled ranks: counts of sign patterns per
// value of the doubled W+, by the subset-sum recursion c_k(s) = c_{k−1}(s) + c_{k−1}(s − r_k).
double ExactP(const std::vector<std::int64_t>& ranks, std::int64_t w2) {
  const std::int64_t total = std::accumulate(ranks.begin(), ranks.end(), std::int64_t{0});
  std::vector<std::uint64_t> count(static_cast<std::size_t>(total) + 1, 0);
  count[0] = 1;
  std::int64_t reach = 0;
  for (const std::int64_t r : ranks) {
    reach += r;
    for (std::int64_t s = reach; s >= r; --s)
      count[static_cast<std::size_t>(s)] += count[static_cast<std::size_t>(s - r)];
  }
  std::uint64_t lower = 0;  // patterns with W+ ≤ w+
  std::uint64_t upper = 0;  // patterns with W+ ≥ w+
  for (std::int64_t s = 0; s <= total; ++s) {
    if (s <= w2) lower += count[static_cast<std::size_t>(s)];
    if (s >= w2) upper += count[static_cast<std::size_t>(s)];
  }
  const std::uint64_t tail = std::min(lower, upper);  // ≤ 2ⁿ ≤ 2⁶², so 2·tail fits
  const double p = std::ldexp(static_cast<double>(2 * tail), -static_cast<int>(ranks.size()));
  return std::min(1.0, p);
}

double NormalP(std::int64_t n, double w_plus, const std::vector<std::int64_t>& tie_sizes) {
  const double nn = static_cast<double>(n);
  const double mu = nn * (nn + 1.0) / 4.0;
  double ties = 0.0;
  for (const std::int64_t t : tie_sizes) {
    const double tt = static_cast<double>(t);
    ties += tt * tt * tt - tt;
  }
  const double sigma = std::sqrt(nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0 - ties / 48.0);  // > 0 for n ≥ 1
  const double z = std::max(0.0, std::fabs(w_plus - mu) - 0.5) / sigma;
  const boost::math::normal standard(0.0, 1.0);
  return std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(standard, z)));
}

}  // namespace

SampleSummary Summarise(const std::vector<double>& values) {
  if (values.empty()) Fail("Summarise", "needs at least one value, got an empty sample");
  RequireFinite("Summarise", "values", values);
  SampleSummary s;
  s.n = static_cast<int>(values.size());
  MeanAndSd("Summarise", "values", values, s.mean, s.sd);
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  s.min = *lo;
  s.max = *hi;
  s.standard_error = s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

PairedTTestResult PairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> d = Differences("PairedTTest", a, b, 2);
  PairedTTestResult r;
  r.n = static_cast<int>(d.size());
  r.df = r.n - 1;
  MeanAndSd("PairedTTest", "differences", d, r.mean_difference, r.sd_difference);
  if (r.sd_difference == 0.0) {
    // All differences equal: none → no evidence (t = 0, p = 1); a constant shift → certain (p = 0).
    if (r.mean_difference == 0.0) {
      r.t = 0.0;
      r.p_two_sided = 1.0;
    } else {
      r.t = std::copysign(std::numeric_limits<double>::infinity(), r.mean_difference);
      r.p_two_sided = 0.0;
    }
    return r;
  }
  r.t = r.mean_difference / (r.sd_difference / std::sqrt(static_cast<double>(r.n)));
  const boost::math::students_t dist(static_cast<double>(r.df));
  r.p_two_sided = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(dist, std::fabs(r.t))));
  return r;
}

std::string_view ToString(WilcoxonMethod method) noexcept {
  return method == WilcoxonMethod::kExact ? "exact" : "normal";
}

namespace {

WilcoxonResult Wilcoxon(const std::vector<double>& a, const std::vector<double>& b, const WilcoxonMethod* forced) {
  const std::vector<double> all = Differences("WilcoxonSignedRank", a, b, 1);
  std::vector<double> d;
  for (const double v : all) {
    if (v != 0.0) d.push_back(v);
  }
  WilcoxonResult r;
  r.n = static_cast<int>(d.size());
  r.n_zero = static_cast<int>(all.size() - d.size());
  r.method = forced != nullptr
                 ? *forced
                 : (r.n <= kWilcoxonExactMaxN ? WilcoxonMethod::kExact : WilcoxonMethod::kNormalApproximation);
  if (r.method == WilcoxonMethod::kExact && r.n > kWilcoxonExactLimitN) {
    Fail("WilcoxonSignedRank", "the exact method takes at most " + std::to_string(kWilcoxonExactLimitN) +
                                   " non-zero differences, got " + std::to_string(r.n));
  }
  if (r.n == 0) {
    r.method = WilcoxonMethod::kExact;
    r.p_two_sided = 1.0;
    return r;
  }
  std::vector<std::int64_t> tie_sizes;
  const std::vector<std::int64_t> ranks = DoubledRanks(d, tie_sizes);
  std::int64_t w2_plus = 0;
  std::int64_t w2_minus = 0;
  for (std::size_t i = 0; i < d.size(); ++i) (d[i] > 0.0 ? w2_plus : w2_minus) += ranks[i];
  r.w_plus = static_cast<double>(w2_plus) / 2.0;  // halves are exact in double
  r.w_minus = static_cast<double>(w2_minus) / 2.0;
  r.statistic = std::min(r.w_plus, r.w_minus);
  r.p_two_sided = r.method == WilcoxonMethod::kExact ? ExactP(ranks, w2_plus) : NormalP(r.n, r.w_plus, tie_sizes);
  return r;
}

}  // namespace

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b) {
  return Wilcoxon(a, b, nullptr);
}

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b, WilcoxonMethod method) {
  return Wilcoxon(a, b, &method);
}

}  // namespace hapnav::sim
