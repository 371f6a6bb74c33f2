#pragma once
// Bad user input: anything traceable to a file or a value the user gave (a scenario or study
// file, a URDF, a mesh, a label volume, a label table). hapnav exits with status 2 on it and says
// where; any other exception is hapnav's own fault (status 1). docs/design.md §10.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace hapnav::sim {

/// Where bad input stands: a file, and within it a line, a column and a key path when known.
struct InputPlace {
  std::filesystem::path file;  ///< empty: not in a file (a command-line value)
  int line = 0;                ///< 1-based; 0: unknown
  int column = 0;              ///< 1-based; 0: unknown
  std::string key;             ///< key path such as "haptics.mapping.stiffness"; empty: none

  /// "FILE[:LINE:COLUMN][: KEY]", the prefix of every message about this place.
  std::string ToString() const;
};

/// The one error type for bad input. what() is a single line, "PLACE: reason", or with the
/// function that found it "FUNCTION: PLACE: reason" (newlines in the reason, e.g. from a
/// library's message, become spaces).
class InputError : public std::runtime_error {
 public:
  InputError(InputPlace place, const std::string& reason, const std::string& function = "");
  const InputPlace& place() const { return place_; }
  /// The message without the function and the place.
  const std::string& reason() const { return reason_; }

 private:
  InputPlace place_;
  std::string reason_;
};

}  // namespace hapnav::sim
