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

/// RequireField for one owner, the check every Validate() of that type uses:
///   constexpr ConfigCheck Require("TremorConfig");  …  Require(ok, "band_hz", "> 0", band_hz);
class ConfigCheck {
 public:
  explicit constexpr ConfigCheck(std::string_view owner) : owner_(owner) {}
  void operator()(bool ok, std::string_view field, std::string_view rule, double value) const {
    RequireField(ok, owner_, field, rule, value);
  }

 private:
  std::string_view owner_;
};

}  // namespace hapnav::haptics
