#pragma once
// The strict parser of the bridge's datagrams (sim/device/device_messages.h). Accepted: exactly the
// documented object — every field present once, no other field, numbers finite (JSON has no NaN or
// infinity; Python's json.dumps writes them as NaN / Infinity unless allow_nan=False, and they are
// refused as non-finite), the orientation a unit quaternion to within kQuaternionNormTolerance
// (then normalised), sequence numbers integers in [0, kMaxSequence], strings without escapes.
// Everything else is refused with its Refusal and a one-line detail naming the field or the byte
// offset. Allocates nothing and throws nothing (fixed buffers only).

#include <array>
#include <cstddef>
#include <string_view>

#include "sim/device/device_messages.h"

namespace hapnav::sim {

/// |‖q‖ − 1| allowed for measured_cp.orientation: a float32 quaternion normalised by the device
/// (rounding ~1e-7) or printed to six digits (~1e-6) passes; an unnormalised or zero one does not.
inline constexpr double kQuaternionNormTolerance = 1e-4;

/// Why a datagram was refused. kStaleSequence, kForeignSender and kSocketError are the bridge's
/// (NetworkMasterDevice), as is kOutOfRange for positions and speeds; the parser's kOutOfRange is
/// a seq beyond kMaxSequence (and, in commands, a bad operating_state, gain or torque).
enum class Refusal {
  kNone,
  kOversize,        ///< longer than kMaxDatagramBytes
  kSyntax,          ///< not one JSON object of the contract's shape (garbage, truncated, trailing bytes)
  kUnknownField,    ///< a field the contract does not name
  kDuplicateField,  ///< a field given twice
  kMissingField,    ///< a required field absent
  kWrongType,       ///< a field of the wrong type (a string for a number, 2 numbers for 3, a fraction for seq)
  kNonFinite,       ///< NaN, Infinity, or a number beyond a double's range
  kBadQuaternion,   ///< measured_cp.orientation not a unit quaternion
  kOutOfRange,      ///< a finite value beyond the bridge's bounds (position, speed, sequence)
  kStaleSequence,   ///< seq not above the last accepted one (duplicated or reordered datagram)
  kForeignSender,   ///< from another address than the device's while that one is live
  kSocketError,     ///< the socket reported an error instead of a datagram
};
inline constexpr std::size_t kRefusalKinds = 13;  ///< values of Refusal, kNone included

/// "none", "oversize", "syntax", "unknown_field", … (snake_case, as summary.json keys).
std::string_view ToString(Refusal refusal) noexcept;

/// A refusal's one-line detail, in a fixed buffer.
class RefusalDetail {
 public:
  /// printf-style; truncated to the buffer. No allocation.
  void Set(const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));
  void Clear() noexcept { length_ = 0; }
  std::string_view text() const noexcept { return {text_.data(), length_}; }

 private:
  std::array<char, 160> text_{};
  std::size_t length_ = 0;
};

/// Parses a device → bridge datagram into `out` (left unspecified on refusal) and returns kNone,
/// or the refusal with `why` set. Checks syntax, fields, types, finiteness and the quaternion; the
/// value bounds and the sequence are the bridge's (kOutOfRange: only seq beyond kMaxSequence here).
Refusal ParseDeviceState(std::string_view datagram, DeviceStateMessage& out, RefusalDetail& why) noexcept;

/// Parses a bridge → device datagram (for device clients written in C++ and for the tests); the
/// same rules, operating_state one of ToString(BridgeState)'s names, gain in [0, 1].
Refusal ParseDeviceCommand(std::string_view datagram, DeviceCommandMessage& out, RefusalDetail& why) noexcept;

}  // namespace hapnav::sim
