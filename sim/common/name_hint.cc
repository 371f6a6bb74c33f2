#include "sim/common/name_hint.h"

#include <algorithm>
#include <cctype>

namespace hapnav::sim {
namespace {

char Lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

std::string Quoted(const std::vector<std::string>& names, const char* last_joint) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? last_joint : ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

}  // namespace

int CaselessEditDistance(const std::string& a, const std::string& b) {
  // One row of the dynamic-programming table at a time.
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (Lower(a[i - 1]) == Lower(b[j - 1]) ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string NameHint(const std::string& wrong, const std::vector<std::string>& valid, std::size_t max_listed) {
  if (valid.empty()) return " (there are none)";
  std::string out;
  std::vector<std::string> same_but_case, nearest;
  const int limit = std::max(2, static_cast<int>(wrong.size() / 3));
  int best = limit + 1;
  for (const std::string& name : valid) {
    const int d = CaselessEditDistance(wrong, name);
    if (d == 0) same_but_case.push_back(name);
    if (d > 0 && d < best) {
      best = d;
      nearest.clear();
    }
    if (d > 0 && d == best && std::find(nearest.begin(), nearest.end(), name) == nearest.end()) nearest.push_back(name);
  }
  if (!same_but_case.empty()) {
    out = "; names are case-sensitive: did you mean " + Quoted(same_but_case, " or ") + "?";
  } else if (!nearest.empty() && nearest.size() <= 3) {
    out = "; did you mean " + Quoted(nearest, " or ") + "?";
  }
  const std::size_t shown = std::min(valid.size(), max_listed);
  out += " (the " + std::to_string(valid.size()) + " names: ";
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + valid[i];
  if (shown < valid.size()) out += ", and " + std::to_string(valid.size() - shown) + " more";
  return out + ")";
}

}  // namespace hapnav::sim
