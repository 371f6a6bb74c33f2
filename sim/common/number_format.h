#pragma once
// The fixed number format of hapnav's tables (CSV, JSON): equal runs give equal bytes.

#include <string>

namespace hapnav::sim {

/// `v` with 9 significant digits ("{:.9g}": enough to tell floats apart, short for doubles),
/// "0" for ±0 (never "-0"), "inf" / "-inf" and "nan" for the non-finite values.
std::string FormatNumber(double v);

/// FormatNumber for a JSON value: the finite values as FormatNumber, "null" for the others.
std::string JsonNumber(double v);

/// `text` as a JSON string literal (quotes, backslashes and control characters escaped).
std::string JsonString(const std::string& text);

}  // namespace hapnav::sim
