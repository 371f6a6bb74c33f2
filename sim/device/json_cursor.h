#pragma once
// A strict reader of small JSON texts for the bridge's parser (sim/device/message_parser.h): the
// tokens of RFC 8259 that the contract uses — objects, arrays of numbers, numbers, true/false and
// strings without escapes — read in place, left to right. No allocation, no exceptions, no locale.

#include <cstddef>
#include <string_view>

#include "sim/device/message_parser.h"

namespace hapnav::sim {

class JsonCursor {
 public:
  explicit JsonCursor(std::string_view text) noexcept : text_(text) {}

  /// Skips whitespace; true (and consumes it) when the next byte is `c`.
  bool Consume(char c) noexcept;
  /// Skips whitespace; true when the next byte is `c` (not consumed).
  bool Peek(char c) noexcept;
  /// Skips whitespace; true at the end of the text.
  bool AtEnd() noexcept;

  /// A string without escapes: its bytes between the quotes. kSyntax for anything else (an
  /// escape, a control byte, no closing quote).
  Refusal String(std::string_view& out, RefusalDetail& why, std::string_view field) noexcept;
  /// A number: RFC 8259's grammar exactly, then read as the nearest double (std::from_chars).
  /// NaN, Infinity and -Infinity (as Python writes them) and numbers beyond a double's range are
  /// kNonFinite; another value type (string, true, an array) kWrongType; garbage kSyntax.
  Refusal Number(double& out, RefusalDetail& why, std::string_view field) noexcept;
  /// true or false; another value type kWrongType.
  Refusal Bool(bool& out, RefusalDetail& why, std::string_view field) noexcept;
  /// An array of exactly `count` numbers.
  Refusal Numbers(double* out, int count, RefusalDetail& why, std::string_view field) noexcept;
  /// A non-negative integer ≤ kMaxSequence written without fraction or exponent.
  Refusal Sequence(std::uint64_t& out, RefusalDetail& why, std::string_view field) noexcept;

  /// Fails with kSyntax at the current offset: "byte N: expected WHAT".
  Refusal Expected(const char* what, RefusalDetail& why) noexcept;
  std::size_t offset() const noexcept { return at_; }

 private:
  void SkipSpace() noexcept;
  Refusal WrongType(RefusalDetail& why, std::string_view field, const char* wanted) noexcept;

  std::string_view text_;
  std::size_t at_ = 0;
};

}  // namespace hapnav::sim
