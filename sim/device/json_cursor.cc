#include "sim/device/json_cursor.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <system_error>

namespace hapnav::sim {
namespace {

bool IsDigit(char c) noexcept { return c >= '0' && c <= '9'; }

int Width(std::string_view field) noexcept { return static_cast<int>(field.size()); }

}  // namespace

void JsonCursor::SkipSpace() noexcept {
  while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r'))
    ++at_;
}

bool JsonCursor::Consume(char c) noexcept {
  SkipSpace();
  if (at_ < text_.size() && text_[at_] == c) {
    ++at_;
    return true;
  }
  return false;
}

bool JsonCursor::Peek(char c) noexcept {
  SkipSpace();
  return at_ < text_.size() && text_[at_] == c;
}

bool JsonCursor::AtEnd() noexcept {
  SkipSpace();
  return at_ >= text_.size();
}

Refusal JsonCursor::Expected(const char* what, RefusalDetail& why) noexcept {
  if (at_ >= text_.size()) {
    why.Set("byte %zu: expected %s, the datagram ends", at_, what);
  } else {
    const unsigned char c = static_cast<unsigned char>(text_[at_]);
    if (c >= 0x20 && c < 0x7f) {
      why.Set("byte %zu: expected %s, got '%c'", at_, what, c);
    } else {
      why.Set("byte %zu: expected %s, got byte 0x%02x", at_, what, c);
    }
  }
  return Refusal::kSyntax;
}

Refusal JsonCursor::WrongType(RefusalDetail& why, std::string_view field, const char* wanted) noexcept {
  why.Set("%.*s: expected %s (byte %zu)", Width(field), field.data(), wanted, at_);
  return Refusal::kWrongType;
}

Refusal JsonCursor::String(std::string_view& out, RefusalDetail& why, std::string_view field) noexcept {
  SkipSpace();
  if (at_ >= text_.size() || text_[at_] != '"') {
    if (field.empty()) return Expected("a field name in quotes", why);
    return WrongType(why, field, "a string");
  }
  const std::size_t begin = ++at_;
  while (at_ < text_.size()) {
    const unsigned char c = static_cast<unsigned char>(text_[at_]);
    if (c == '"') {
      out = text_.substr(begin, at_ - begin);
      ++at_;
      return Refusal::kNone;
    }
    if (c == '\\') {
      why.Set("byte %zu: escape sequences are not accepted in strings", at_);
      return Refusal::kSyntax;
    }
    if (c < 0x20) return Expected("a string byte (control bytes are not allowed)", why);
    ++at_;
  }
  return Expected("the closing quote", why);
}

Refusal JsonCursor::Number(double& out, RefusalDetail& why, std::string_view field) noexcept {
  SkipSpace();
  const std::string_view rest = text_.substr(at_);
  for (std::string_view word : {"NaN", "Infinity", "-Infinity", "nan", "inf", "-inf"}) {
    if (rest.starts_with(word)) {
      why.Set("%.*s: %.*s is not a finite number", Width(field), field.data(), Width(word), word.data());
      return Refusal::kNonFinite;
    }
  }
  if (rest.empty()) return Expected("a number", why);
  if (rest[0] == '"' || rest[0] == '[' || rest[0] == '{' || rest.starts_with("true") || rest.starts_with("false") ||
      rest.starts_with("null")) {
    return WrongType(why, field, "a number");
  }
  // RFC 8259: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
  std::size_t i = 0;
  if (i < rest.size() && rest[i] == '-') ++i;
  if (i < rest.size() && rest[i] == '0') {
    ++i;
  } else if (i < rest.size() && IsDigit(rest[i])) {
    while (i < rest.size() && IsDigit(rest[i])) ++i;
  } else {
    return Expected("a number", why);
  }
  if (i < rest.size() && rest[i] == '.') {
    ++i;
    if (i >= rest.size() || !IsDigit(rest[i])) {
      at_ += i;
      return Expected("a digit after the decimal point", why);
    }
    while (i < rest.size() && IsDigit(rest[i])) ++i;
  }
  if (i < rest.size() && (rest[i] == 'e' || rest[i] == 'E')) {
    ++i;
    if (i < rest.size() && (rest[i] == '+' || rest[i] == '-')) ++i;
    if (i >= rest.size() || !IsDigit(rest[i])) {
      at_ += i;
      return Expected("a digit in the exponent", why);
    }
    while (i < rest.size() && IsDigit(rest[i])) ++i;
  }
  double value = 0.0;
  const auto [end, error] = std::from_chars(rest.data(), rest.data() + i, value);
  if (error == std::errc::result_out_of_range || (error == std::errc() && !std::isfinite(value))) {
    why.Set("%.*s: %.*s is beyond a double's range", Width(field), field.data(), static_cast<int>(i), rest.data());
    return Refusal::kNonFinite;
  }
  if (error != std::errc() || end != rest.data() + i) return Expected("a number", why);
  at_ += i;
  out = value;
  return Refusal::kNone;
}

Refusal JsonCursor::Bool(bool& out, RefusalDetail& why, std::string_view field) noexcept {
  SkipSpace();
  const std::string_view rest = text_.substr(at_);
  if (rest.starts_with("true")) {
    out = true;
    at_ += 4;
    return Refusal::kNone;
  }
  if (rest.starts_with("false")) {
    out = false;
    at_ += 5;
    return Refusal::kNone;
  }
  if (!rest.empty() && (rest[0] == '"' || rest[0] == '[' || rest[0] == '{' || rest[0] == '-' || IsDigit(rest[0]) ||
                        rest.starts_with("null"))) {
    return WrongType(why, field, "true or false");
  }
  return Expected("true or false", why);
}

Refusal JsonCursor::Numbers(double* out, int count, RefusalDetail& why, std::string_view field) noexcept {
  if (!Consume('[')) {
    SkipSpace();
    if (at_ < text_.size() && text_[at_] != '[') {
      why.Set("%.*s: expected an array of %d numbers (byte %zu)", Width(field), field.data(), count, at_);
      return Refusal::kWrongType;
    }
    return Expected("'['", why);
  }
  for (int i = 0; i < count; ++i) {
    if (i > 0 && !Consume(',')) {
      if (Peek(']')) {
        why.Set("%.*s: expected %d numbers, got %d", Width(field), field.data(), count, i);
        return Refusal::kWrongType;
      }
      return Expected("',' or ']'", why);
    }
    if (i == 0 && Peek(']')) {
      why.Set("%.*s: expected %d numbers, got 0", Width(field), field.data(), count);
      return Refusal::kWrongType;
    }
    if (const Refusal r = Number(out[i], why, field); r != Refusal::kNone) return r;
  }
  if (Peek(',')) {
    why.Set("%.*s: expected %d numbers, got more", Width(field), field.data(), count);
    return Refusal::kWrongType;
  }
  if (!Consume(']')) return Expected("']'", why);
  return Refusal::kNone;
}

Refusal JsonCursor::Sequence(std::uint64_t& out, RefusalDetail& why, std::string_view field) noexcept {
  SkipSpace();
  const std::size_t begin = at_;
  double value = 0.0;
  if (const Refusal r = Number(value, why, field); r != Refusal::kNone) return r;
  const std::string_view token = text_.substr(begin, at_ - begin);
  if (token.find_first_of(".eE") != std::string_view::npos || value < 0) {
    why.Set("%.*s: expected a non-negative integer, got %.*s", Width(field), field.data(),
            static_cast<int>(token.size()), token.data());
    return Refusal::kWrongType;
  }
  if (value > static_cast<double>(kMaxSequence)) {
    why.Set("%.*s: %.*s is beyond 2^53", Width(field), field.data(), static_cast<int>(token.size()), token.data());
    return Refusal::kOutOfRange;
  }
  out = static_cast<std::uint64_t>(value);
  return Refusal::kNone;
}

}  // namespace hapnav::sim
