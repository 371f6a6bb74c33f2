#pragma once
// One check of one configuration field, for the Validate() methods of the configuration structs and
// the argument checks of setup-time functions. Every failure reads "OWNER: FIELD must be RULE, got VALUE"
// (OWNER the struct or the function, FIELD its member or argument). Setup time only: a failing check
// allocates and throws, so none of these belongs on the haptic path.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// Throws std::invalid_argument "OWNER: FIELD must be RULE, got VALUE" unless `ok`; VALUE as
/// std::ostream prints a double (6 significant digits).
inline void RequireField(bool ok, std::string_view owner, std::string_view field, std::string_view rule, double value) {
  if (ok) return;
  std::ostringstream msg;
  msg << owner << ": " << field << " must be " << rule << ", got " << value;
  throw std::invalid_argument(msg.str());
}

/// RequireField for an integer (a count, an index, a size), printed exactly.
template <typename Integer, std::enable_if_t<std::is_integral_v<Integer>, int> = 0>
void RequireField(bool ok, std::string_view owner, std::string_view field, std::string_view rule, Integer value) {
  if (ok) return;
  std::ostringstream msg;
  msg << owner << ": " << field << " must be " << rule << ", got " << +value;
  throw std::invalid_argument(msg.str());
}

/// RequireField for a value that is text (a name, a kind): "…, got 'VALUE'".
inline void RequireField(bool ok, std::string_view owner, std::string_view field, std::string_view rule,
                         std::string_view value) {
  if (ok) return;
  std::ostringstream msg;
  msg << owner << ": " << field << " must be " << rule << ", got '" << value << "'";
  throw std::invalid_argument(msg.str());
}

/// RequireField for a 3-vector: "…, got (x, y, z)".
inline void RequireField(bool ok, std::string_view owner, std::string_view field, std::string_view rule,
                         const Vec3& value) {
  if (ok) return;
  std::ostringstream msg;
  msg << owner << ": " << field << " must be " << rule << ", got (" << value.x() << ", " << value.y() << ", "
      << value.z() << ")";
  throw std::invalid_argument(msg.str());
}

/// RequireField for one owner, the check every Validate() of that type uses:
///   constexpr ConfigCheck Require("TremorConfig");  …  Require(ok, "band_hz", "> 0", band_hz);
/// The owner is viewed, not copied: it must outlive the check (a literal, or a local string).
class ConfigCheck {
 public:
  explicit constexpr ConfigCheck(std::string_view owner) : owner_(owner) {}

  /// RequireField(ok, owner, field, rule, value), for any value RequireField takes.
  template <typename Value>
  void operator()(bool ok, std::string_view field, std::string_view rule, const Value& value) const {
    RequireField(ok, owner_, field, rule, value);
  }
  /// The common rules: "finite and > 0", "finite and >= 0", "finite".
  void Positive(std::string_view field, double value) const {
    RequireField(std::isfinite(value) && value > 0.0, owner_, field, "finite and > 0", value);
  }
  void NonNegative(std::string_view field, double value) const {
    RequireField(std::isfinite(value) && value >= 0.0, owner_, field, "finite and >= 0", value);
  }
  void Finite(std::string_view field, double value) const {
    RequireField(std::isfinite(value), owner_, field, "finite", value);
  }
  void Finite(std::string_view field, const Vec3& value) const {
    RequireField(value.allFinite(), owner_, field, "finite", value);
  }

  std::string_view owner() const { return owner_; }

 private:
  std::string_view owner_;
};

}  // namespace hapnav::haptics
