#pragma once
// The error of a bad configuration value, thrown by every reader of scenario, study and table files.

#include "sim/common/input_error.h"

namespace hapnav::sim {

/// Bad configuration; what() is "FILE:LINE:COLUMN: KEY: reason" (an InputError: exit status 2).
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace hapnav::sim
