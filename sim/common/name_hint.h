#pragma once
// "Did you mean" for a name that matches nothing (a tool link, an untouchable label): the nearest
// valid names by edit distance, a note when only the letter case differs, and the valid names.

#include <string>
#include <vector>

namespace hapnav::sim {

/// Levenshtein distance (insertions, deletions, substitutions, each 1) between a and b, compared
/// without regard to ASCII letter case.
int CaselessEditDistance(const std::string& a, const std::string& b);

/// The text to append to "no X named 'wrong'": "; names are case-sensitive: did you mean 'Vessel'?"
/// when a valid name differs only in case, else "; did you mean 'a' or 'b'?" for the valid names
/// nearest to `wrong` when they are within max(2, |wrong| / 3) edits, then " (the N names: a, b,
/// …)" listing `valid` in its order (the first `max_listed`, then "and K more"). Empty `valid`:
/// " (there are none)".
std::string NameHint(const std::string& wrong, const std::vector<std::string>& valid, std::size_t max_listed = 20);

}  // namespace hapnav::sim
