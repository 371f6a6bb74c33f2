#include "apps/option_parsing.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "apps/usage_error.h"

namespace hapnav::apps {
namespace {

double ParseNumber(const std::string& flag, const std::string& token, const std::string& whole) {
  const char* begin = token.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (token.empty() || end == begin || *end != '\0' || !std::isfinite(v)) {
    throw UsageError(flag + ": '" + token + "' in '" + whole + "' is not a finite number");
  }
  return v;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::vector<std::string> SplitList(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(Trim(item));
  return out;
}

haptics::Vec3 ParseVec3(const std::string& flag, const std::string& text) {
  const auto parts = SplitList(text, ',');
  if (parts.size() != 3) throw UsageError(flag + ": expected x,y,z, got '" + text + "'");
  return {ParseNumber(flag, parts[0], text), ParseNumber(flag, parts[1], text), ParseNumber(flag, parts[2], text)};
}

std::vector<haptics::Vec3> ParsePoints(const std::string& flag, const std::string& text) {
  std::vector<haptics::Vec3> out;
  for (const std::string& p : SplitList(text, ';')) out.push_back(ParseVec3(flag, p));
  return out;
}

std::vector<std::pair<double, double>> ParsePairs(const std::string& flag, const std::string& text) {
  std::vector<std::pair<double, double>> out;
  for (const std::string& p : SplitList(text, ',')) {
    const auto xy = SplitList(p, ':');
    if (xy.size() != 2) throw UsageError(flag + ": expected x:f pairs, got '" + p + "'");
    out.emplace_back(ParseNumber(flag, xy[0], text), ParseNumber(flag, xy[1], text));
  }
  return out;
}

void RequireFinite(const std::string& flag, double v) {
  if (!std::isfinite(v)) {
    std::ostringstream m;
    m << flag << ": must be a finite number, got " << v;
    throw UsageError(m.str());
  }
}

void RequirePositive(const std::string& flag, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream m;
    m << flag << ": must be finite and > 0, got " << v;
    throw UsageError(m.str());
  }
}

void RequireNonNegative(const std::string& flag, double v) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream m;
    m << flag << ": must be finite and >= 0, got " << v;
    throw UsageError(m.str());
  }
}

void RequireAtLeast(const std::string& flag, int v, int min) {
  if (v < min) throw UsageError(flag + ": must be >= " + std::to_string(min) + ", got " + std::to_string(v));
}

}  // namespace hapnav::apps
