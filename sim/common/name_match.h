#pragma once
// The one rule by which a name a scenario gives (untouchable.labels, world.tissue_motion.labels)
// finds a name its files give (mesh labels, label-table names, 3D Slicer segment names), applied
// the same by `check`, `run`, `compare`, `study`, `snapshot` and `click` (docs/scenarios.md,
// "Names"):
//   1. a name equal to one of the names byte for byte matches it;
//   2. else a name equal to exactly one of them when ASCII letter case is ignored ('A'–'Z' as
//      'a'–'z'; every other byte, UTF-8 included, compared as it is) matches that one;
//   3. else a name equal ignoring case to several of them is ambiguous: refused, listing them;
//   4. else it matches nothing (refused with the nearest names, sim/common/name_hint.h).

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hapnav::sim {

/// a and b are equal when ASCII letters are compared without regard to case.
bool EqualIgnoringAsciiCase(std::string_view a, std::string_view b);

/// What MatchName found.
struct NameMatch {
  enum class Kind {
    kExact,         ///< rule 1: names[index] is the name byte for byte
    kIgnoringCase,  ///< rule 2: names[index] is the only name equal ignoring case
    kAmbiguous,     ///< rule 3: candidates (two or more) are equal ignoring case, none exactly
    kNone,          ///< rule 4
  };
  Kind kind = Kind::kNone;
  std::size_t index = 0;                ///< kExact, kIgnoringCase: the name matched
  std::vector<std::size_t> candidates;  ///< kAmbiguous: the names equal ignoring case, in order
  bool matched() const { return kind == Kind::kExact || kind == Kind::kIgnoringCase; }
};

/// Applies the rule (file comment) to `wanted` against `names` (in their order; duplicates
/// byte for byte count once, the first).
NameMatch MatchName(std::string_view wanted, std::span<const std::string> names);

/// The refusal of an ambiguous match, one line without the place: "'VESSEL' matches 2 names
/// when letter case is ignored and none exactly: 'Vessel', 'vessel'; write one of them as it is".
std::string AmbiguousNameMessage(std::string_view wanted, std::span<const std::string> names, const NameMatch& match);

}  // namespace hapnav::sim
