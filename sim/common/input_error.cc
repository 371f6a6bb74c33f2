#include "sim/common/input_error.h"

#include <algorithm>

namespace hapnav::sim {
namespace {

std::string OneLine(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string Message(const InputPlace& place, const std::string& reason, const std::string& function) {
  std::string out = function;
  const std::string where = place.ToString();
  if (!where.empty()) out += (out.empty() ? "" : ": ") + where;
  out += (out.empty() ? "" : ": ") + reason;
  return OneLine(out);
}

}  // namespace

std::string InputPlace::ToString() const {
  std::string out = file.string();
  if (line > 0) out += ':' + std::to_string(line) + ':' + std::to_string(column);
  if (!key.empty()) out += (out.empty() ? "" : ": ") + key;
  return out;
}

InputError::InputError(InputPlace place, const std::string& reason, const std::string& function)
    : std::runtime_error(Message(place, reason, function)), place_(std::move(place)), reason_(OneLine(reason)) {}

}  // namespace hapnav::sim
