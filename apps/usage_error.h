#pragma once
// Bad user input on the command line: main prints the message and exits with status 2.

#include <stdexcept>

namespace hapnav::apps {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitUsage = 2;

}  // namespace hapnav::apps
