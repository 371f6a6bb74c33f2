#pragma once
// Parsing and checking of command-line values. Every failure throws UsageError naming the flag
// and the value (exit status 2).

#include <string>
#include <vector>

#include "haptics/geometry_types.h"

namespace hapnav::apps {

/// "x,y,z" → vector (finite numbers only).
haptics::Vec3 ParseVec3(const std::string& flag, const std::string& text);
/// "x,y,z;x,y,z;..." → points.
std::vector<haptics::Vec3> ParsePoints(const std::string& flag, const std::string& text);
/// "x:f,x:f,..." → pairs.
std::vector<std::pair<double, double>> ParsePairs(const std::string& flag, const std::string& text);
/// Comma-separated names.
std::vector<std::string> SplitList(const std::string& text, char sep = ',');

void RequireFinite(const std::string& flag, double v);
void RequirePositive(const std::string& flag, double v);
void RequireNonNegative(const std::string& flag, double v);
void RequireAtLeast(const std::string& flag, int v, int min);

}  // namespace hapnav::apps
