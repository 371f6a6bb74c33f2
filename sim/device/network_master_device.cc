#include "sim/device/network_master_device.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "haptics/config_check.h"

namespace hapnav::sim {

double SteadyClock::now_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const SteadyClock& SteadyClock::Instance() noexcept {
  static const SteadyClock clock;
  return clock;
}

void NetworkDeviceConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("NetworkDeviceConfig");
  profile.Validate("NetworkDeviceConfig.profile");
  Require(port >= 0 && port <= 65535, "port", "in [0, 65535]", port);
  Require(std::isfinite(period_s) && period_s > 0, "period_s", "finite and > 0", period_s);
  Require(std::isfinite(max_position_m) && max_position_m > 0, "max_position_m", "finite and > 0", max_position_m);
  Require(std::isfinite(max_speed_m_per_s) && max_speed_m_per_s > 0, "max_speed_m_per_s", "finite and > 0",
          max_speed_m_per_s);
  watchdog.Validate();
}

std::int64_t BridgeCounters::refused_total() const noexcept {
  return std::accumulate(refused.begin(), refused.end(), std::int64_t{0});
}

NetworkMasterDevice::NetworkMasterDevice(const NetworkDeviceConfig& config, const MonotonicClock* clock)
    : config_((config.Validate(), config)),
      clock_(clock ? *clock : SteadyClock::Instance()),
      t0_s_(clock_.now_s()),
      socket_(config_.host, config_.port),
      watchdog_(config_.watchdog),
      max_force_N_(config_.profile.max_force_N) {}

double NetworkMasterDevice::state_age_s() const noexcept {
  return has_state_ ? now_s_ - last_valid_s_ : std::numeric_limits<double>::infinity();
}

void NetworkMasterDevice::Refuse(Refusal refusal) noexcept {
  ++counters_.refused[static_cast<std::size_t>(refusal)];
  counters_.last_refusal = refusal;
  counters_.last_refusal_s = now_s_;
  counters_.last_detail = why_;
}

void NetworkMasterDevice::Take(std::string_view datagram, const UdpPeer& from) noexcept {
  const bool live = watchdog_.state() == BridgeState::kEnabled || watchdog_.state() == BridgeState::kRamping;
  if (has_peer_ && !(from == peer_) && live) {
    why_.Set("from another sender than the device's while it is live");
    return Refuse(Refusal::kForeignSender);
  }
  if (const Refusal r = ParseDeviceState(datagram, candidate_, why_); r != Refusal::kNone) return Refuse(r);
  const double p = candidate_.p_DH_m.norm(), v = candidate_.v_DH_m_per_s.norm();
  if (!(p <= config_.max_position_m)) {
    why_.Set("measured_cp.position: %.6g m from the origin, beyond max_position_m %g (millimetres sent as metres?)", p,
             config_.max_position_m);
    return Refuse(Refusal::kOutOfRange);
  }
  if (!(v <= config_.max_speed_m_per_s)) {
    why_.Set("measured_cv: %.6g m/s, beyond max_speed_m_per_s %g", v, config_.max_speed_m_per_s);
    return Refuse(Refusal::kOutOfRange);
  }
  const bool new_peer = !has_peer_ || !(from == peer_);
  if (!new_peer && has_state_ && candidate_.seq <= last_seq_) {
    why_.Set("seq %llu not above the last accepted %llu", static_cast<unsigned long long>(candidate_.seq),
             static_cast<unsigned long long>(last_seq_));
    return Refuse(Refusal::kStaleSequence);
  }
  if (new_peer) {
    if (has_peer_) ++counters_.peer_changes;
    peer_ = from;
    has_peer_ = true;
  }
  if (has_state_) counters_.longest_gap_s = std::max(counters_.longest_gap_s, now_s_ - last_valid_s_);
  state_ = candidate_;
  last_seq_ = candidate_.seq;
  last_valid_s_ = now_s_;
  has_state_ = true;
  ++counters_.accepted;
}

void NetworkMasterDevice::Step(const haptics::Vec3& /*hand_force_N*/, const haptics::Vec3& commanded_force_N) noexcept {
  now_s_ = clock_.now_s() - t0_s_;
  for (int i = 0; i < kMaxDatagramsPerStep; ++i) {
    UdpPeer from;
    const long n = socket_.Receive(std::span<char>(receive_.data(), receive_.size()), from);
    if (n == -1) break;
    ++counters_.datagrams;
    if (n < 0) {
      why_.Set("the socket reported error %d", socket_.last_errno());
      Refuse(Refusal::kSocketError);
      break;
    }
    if (static_cast<std::size_t>(n) > kMaxDatagramBytes) {
      why_.Set("%ld bytes, more than the %zu accepted", n, kMaxDatagramBytes);
      Refuse(Refusal::kOversize);
      continue;
    }
    Take(std::string_view(receive_.data(), static_cast<std::size_t>(n)), from);
  }
  watchdog_.Update(now_s_, has_state_, last_valid_s_);

  haptics::Vec3 force = commanded_force_N;
  if (!force.allFinite()) {
    ++counters_.non_finite_commands;
    force.setZero();
  }
  const double magnitude = force.norm();
  if (magnitude > max_force_N_) {
    ++counters_.saturated_commands;
    force *= max_force_N_ / magnitude;
  }
  sent_.force_N = watchdog_.gain() * force;
  sent_.gain = watchdog_.gain();
  sent_.operating_state = watchdog_.state();
  sent_.t_s = now_s_;
  sent_.answers = state_.seq;
  sent_.answers_t_s = state_.t_s;
  if (!has_peer_) return;
  ++sent_.seq;
  const std::size_t bytes = EncodeDeviceCommand(sent_, std::span<char>(send_.data(), send_.size()));
  if (bytes > 0 && socket_.Send(std::span<const char>(send_.data(), bytes), peer_)) {
    ++counters_.sent;
  } else {
    ++counters_.send_failures;
  }
}

}  // namespace hapnav::sim
