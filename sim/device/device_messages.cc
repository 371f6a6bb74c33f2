#include "sim/device/device_messages.h"

#include <charconv>
#include <cstring>

namespace hapnav::sim {
namespace {

// Appends to a fixed buffer; remembers when something did not fit.
class Writer {
 public:
  explicit Writer(std::span<char> buffer) noexcept : buffer_(buffer) {}
  Writer& operator<<(std::string_view text) noexcept {
    if (!ok_ || text.size() > buffer_.size() - used_) {
      ok_ = false;
      return *this;
    }
    std::memcpy(buffer_.data() + used_, text.data(), text.size());
    used_ += text.size();
    return *this;
  }
  // The shortest decimal that reads back to `v` (std::to_chars); -0 as 0.
  Writer& Number(double v) noexcept {
    if (v == 0.0) v = 0.0;
    return Chars(v);
  }
  Writer& Integer(std::uint64_t v) noexcept { return Chars(v); }
  Writer& Vec3(const haptics::Vec3& v) noexcept {
    *this << "[";
    Number(v.x()) << ",";
    Number(v.y()) << ",";
    return Number(v.z()) << "]";
  }
  std::size_t size() const noexcept { return ok_ ? used_ : 0; }

 private:
  template <class T>
  Writer& Chars(T v) noexcept {
    if (!ok_) return *this;
    const auto [end, error] = std::to_chars(buffer_.data() + used_, buffer_.data() + buffer_.size(), v);
    if (error != std::errc()) {
      ok_ = false;
      return *this;
    }
    used_ = static_cast<std::size_t>(end - buffer_.data());
    return *this;
  }

  std::span<char> buffer_;
  std::size_t used_ = 0;
  bool ok_ = true;
};

}  // namespace

std::string_view ToString(BridgeState state) noexcept {
  switch (state) {
    case BridgeState::kDisabled:
      return "DISABLED";
    case BridgeState::kEnabled:
      return "ENABLED";
    case BridgeState::kRamping:
      return "RAMPING";
    case BridgeState::kFault:
      return "FAULT";
  }
  return "FAULT";
}

std::size_t EncodeDeviceState(const DeviceStateMessage& m, std::span<char> buffer) noexcept {
  Writer w(buffer);
  w << "{\"seq\":";
  w.Integer(m.seq) << ",\"t\":";
  w.Number(m.t_s) << ",\"measured_cp\":{\"position\":";
  w.Vec3(m.p_DH_m) << ",\"orientation\":[";
  w.Number(m.q_DH.x()) << ",";
  w.Number(m.q_DH.y()) << ",";
  w.Number(m.q_DH.z()) << ",";
  w.Number(m.q_DH.w()) << "]},\"measured_cv\":";
  w.Vec3(m.v_DH_m_per_s) << ",\"buttons\":{\"clutch\":" << (m.clutch ? "true" : "false")
                         << ",\"coag\":" << (m.coag ? "true" : "false") << "}}";
  return w.size();
}

std::size_t EncodeDeviceCommand(const DeviceCommandMessage& m, std::span<char> buffer) noexcept {
  Writer w(buffer);
  w << "{\"seq\":";
  w.Integer(m.seq) << ",\"t\":";
  w.Number(m.t_s) << ",\"answers\":";
  w.Integer(m.answers) << ",\"answers_t\":";
  w.Number(m.answers_t_s) << ",\"servo_cf\":{\"force\":";
  w.Vec3(m.force_N) << ",\"torque\":[0,0,0]},\"operating_state\":\"" << ToString(m.operating_state) << "\",\"gain\":";
  w.Number(m.gain) << "}";
  return w.size();
}

}  // namespace hapnav::sim
