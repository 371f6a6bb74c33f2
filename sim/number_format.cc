#include "sim/number_format.h"

#include <cmath>

#include <fmt/format.h>

namespace hapnav::sim {

std::string FormatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  if (v == 0.0) return "0";  // no "-0"
  return fmt::format("{:.9g}", v);
}

}  // namespace hapnav::sim
