#pragma once
// One check of one configuration field, for the Validate() methods of the configuration structs.

#include <sstream>
#include <stdexcept>
#include <string_view>

namespace hapnav::haptics {

/// Throws std::invalid_argument "OWNER: FIELD must be RULE, got VALUE" unless `ok`.
inline void RequireField(bool ok, std::string_view owner, std::string_view field, std::string_view rule, double value) {
  if (ok) return;
  std::ostringstream msg;
  msg << owner << ": " << field << " must be " << rule << ", got " << value;
  throw std::invalid_argument(msg.str());
}

}  // namespace hapnav::haptics
