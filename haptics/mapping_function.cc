#include "haptics/mapping_function.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

constexpr ConfigCheck Require("MappingFunction");

}  // namespace

MappingFunction MappingFunction::Linear(double k_N_per_m) {
  Require.Positive("stiffness", k_N_per_m);
  return MappingFunction(Kind::kLinear, k_N_per_m, std::numeric_limits<double>::infinity(), {});
}

MappingFunction MappingFunction::SaturatingLinear(double k_N_per_m, double f_max_N) {
  Require.Positive("stiffness", k_N_per_m);
  Require.Positive("saturation force", f_max_N);
  return MappingFunction(Kind::kSaturatingLinear, k_N_per_m, f_max_N, {});
}

MappingFunction MappingFunction::Table(std::vector<std::pair<double, double>> points) {
  if (points.empty()) throw std::invalid_argument("MappingFunction: a table needs at least one point");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [x, f] = points[i];
    std::ostringstream where;
    where << "MappingFunction: table point " << i << " (" << x << ", " << f << ")";
    if (!std::isfinite(x) || !std::isfinite(f) || x < 0.0 || f < 0.0) {
      throw std::invalid_argument(where.str() + " must be finite and >= 0");
    }
    if (i > 0 && x <= points[i - 1].first) {
      throw std::invalid_argument(where.str() + ": x must be strictly increasing");
    }
    if (i > 0 && f < points[i - 1].second) {
      throw std::invalid_argument(where.str() + ": force must be non-decreasing");
    }
  }
  if (points.front().first == 0.0 && points.front().second != 0.0) {
    throw std::invalid_argument("MappingFunction: the table's force at x = 0 must be 0 (no jump at contact)");
  }
  if (points.front().first > 0.0) points.insert(points.begin(), {0.0, 0.0});
  if (points.size() < 2) {
    throw std::invalid_argument("MappingFunction: a table needs a point with x > 0");
  }
  const double k0 = (points[1].second - points[0].second) / (points[1].first - points[0].first);
  return MappingFunction(Kind::kTable, k0, std::numeric_limits<double>::infinity(), std::move(points));
}

double MappingFunction::operator()(double x_m) const noexcept {
  if (!(x_m > 0.0)) return 0.0;
  switch (kind_) {
    case Kind::kLinear:
      return k_ * x_m;
    case Kind::kSaturatingLinear:
      return std::min(k_ * x_m, f_max_);
    case Kind::kTable: {
      // First segment whose right end is at or beyond x; the last one extrapolates.
      std::size_t i = 1;
      while (i + 1 < table_.size() && table_[i].first < x_m) ++i;
      const auto& [x0, f0] = table_[i - 1];
      const auto& [x1, f1] = table_[i];
      return f0 + (f1 - f0) * (x_m - x0) / (x1 - x0);
    }
  }
  return 0.0;
}

double MappingFunction::initial_stiffness_N_per_m() const noexcept { return k_; }

MappingFunction MappingFunction::WithStiffness(double k_N_per_m) const {
  Require.Positive("stiffness", k_N_per_m);
  switch (kind_) {
    case Kind::kLinear:
      return Linear(k_N_per_m);
    case Kind::kSaturatingLinear:
      return SaturatingLinear(k_N_per_m, f_max_);
    case Kind::kTable: {
      std::vector<std::pair<double, double>> points = table_;
      for (auto& [x, f] : points) f *= k_N_per_m / k_;
      return Table(std::move(points));
    }
  }
  return Linear(k_N_per_m);
}

std::string MappingFunction::Describe() const {
  std::ostringstream out;
  switch (kind_) {
    case Kind::kLinear:
      out << "linear k=" << k_ << " N/m";
      break;
    case Kind::kSaturatingLinear:
      out << "saturating k=" << k_ << " N/m, max " << f_max_ << " N";
      break;
    case Kind::kTable:
      out << "table of " << table_.size() << " points";
      break;
  }
  return out.str();
}

}  // namespace hapnav::haptics
