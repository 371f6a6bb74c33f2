#include "sim/common/csv_text.h"

#include <unordered_set>

namespace hapnav::sim {

std::string ColumnName(const std::string& prefix, const std::string& name) {
  std::string column = prefix;
  for (const char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    column.push_back(plain ? c : '_');
  }
  return column;
}

void MakeColumnsUnique(std::vector<std::string>& columns) {
  std::unordered_set<std::string> taken(columns.begin(), columns.end());
  std::unordered_set<std::string> seen;
  for (std::string& c : columns) {
    if (seen.insert(c).second) continue;
    std::string candidate;
    for (int n = 2;; ++n) {
      candidate = c + "_" + std::to_string(n);
      if (!taken.count(candidate)) break;
    }
    c = candidate;
    taken.insert(c);
    seen.insert(c);
  }
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted.push_back('"');
    quoted.push_back(c);
  }
  quoted.push_back('"');
  return quoted;
}

}  // namespace hapnav::sim
