#pragma once
// Mapping functions g: satellite penetration x (m) → satellite force magnitude (N) (paper §3-3,
// Fig. 3(a)). The paper's is linear, y = 0.35·x with x in mm and y in N, i.e. k = 350 N/m.

#include <string>
#include <utility>
#include <vector>

namespace hapnav::haptics {

class MappingFunction {
 public:
  enum class Kind { kLinear, kSaturatingLinear, kTable };

  /// The paper's mapping: g(x) = 350 N/m · x.
  MappingFunction() : MappingFunction(Linear(kPaperStiffness_N_per_m)) {}

  /// g(x) = k·x. Throws std::invalid_argument unless k is finite and > 0.
  static MappingFunction Linear(double k_N_per_m);
  /// g(x) = min(k·x, f_max). Throws unless k and f_max are finite and > 0.
  static MappingFunction SaturatingLinear(double k_N_per_m, double f_max_N);
  /// Piecewise-linear through (x_m, f_N) points: x strictly increasing and ≥ 0, f ≥ 0 and
  /// non-decreasing (a decreasing g would reward deeper penetration); (0, 0) is prepended when
  /// the first x is > 0, and a first point at x = 0 must have f = 0 (no force jump at contact);
  /// beyond the last point g continues with the last segment's slope. Needs ≥ 1 point.
  static MappingFunction Table(std::vector<std::pair<double, double>> points);

  /// g(x) for x ≥ 0 (x ≤ 0 gives 0). noexcept, no allocation.
  double operator()(double x_m) const noexcept;
  /// Slope at x = 0⁺ (N/m): the contact stiffness a device must render stably.
  double initial_stiffness_N_per_m() const noexcept;
  /// The same kind of mapping with initial stiffness `k_N_per_m`: linear k·x; saturating
  /// min(k·x, f_max) with the same f_max; a table with every force scaled by k / k₀ (its shape
  /// kept). Throws std::invalid_argument unless k is finite and > 0.
  MappingFunction WithStiffness(double k_N_per_m) const;
  Kind kind() const { return kind_; }
  std::string Describe() const;

  static constexpr double kPaperStiffness_N_per_m = 350.0;

 private:
  MappingFunction(Kind kind, double k, double f_max, std::vector<std::pair<double, double>> table)
      : kind_(kind), k_(k), f_max_(f_max), table_(std::move(table)) {}

  Kind kind_;
  double k_;
  double f_max_;
  std::vector<std::pair<double, double>> table_;
};

}  // namespace hapnav::haptics
