#include "sim/common/name_match.h"

#include <fmt/format.h>

namespace hapnav::sim {
namespace {

char FoldAscii(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

}  // namespace

bool EqualIgnoringAsciiCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (FoldAscii(a[i]) != FoldAscii(b[i])) return false;
  }
  return true;
}

NameMatch MatchName(std::string_view wanted, std::span<const std::string> names) {
  NameMatch m;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == wanted) {
      m.kind = NameMatch::Kind::kExact;
      m.index = i;
      return m;
    }
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!EqualIgnoringAsciiCase(names[i], wanted)) continue;
    bool repeated = false;  // the same name byte for byte, listed earlier
    for (std::size_t j : m.candidates) repeated = repeated || names[j] == names[i];
    if (!repeated) m.candidates.push_back(i);
  }
  if (m.candidates.size() == 1) {
    m.kind = NameMatch::Kind::kIgnoringCase;
    m.index = m.candidates.front();
    m.candidates.clear();
  } else if (m.candidates.size() > 1) {
    m.kind = NameMatch::Kind::kAmbiguous;
  }
  return m;
}

std::string AmbiguousNameMessage(std::string_view wanted, std::span<const std::string> names, const NameMatch& match) {
  std::string listed;
  for (std::size_t i : match.candidates) listed += fmt::format("{}'{}'", listed.empty() ? "" : ", ", names[i]);
  return fmt::format(
      "'{}' matches {} names when letter case is ignored and none exactly: {}; write one of them as it "
      "is",
      wanted, match.candidates.size(), listed);
}

}  // namespace hapnav::sim
