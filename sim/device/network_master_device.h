#pragma once
// A real master device on the network (docs/device.md "The network device bridge"): a
// haptics::HapticDevice whose readings come from the device's UDP datagrams and whose force goes
// back to it, in the contract of sim/device/device_messages.h.
//
// One Step (one bridge period, noexcept, no allocation):
//  1. every datagram waiting on the socket is read (at most kMaxDatagramsPerStep) and checked:
//     size, then ParseDeviceState (syntax, fields, types, finite, unit quaternion), then the
//     bridge's own checks — position within max_position_m of D's origin and speed within
//     max_speed_m_per_s (a device reporting millimetres as metres is refused, not obeyed), seq above
//     the last accepted one, and the sender the device's. Each refusal is counted by reason and the
//     last one's text kept; a refused datagram changes nothing (no reading, no watchdog refresh).
//     The newest accepted state becomes the readings.
//  2. the watchdog (sim/device/force_watchdog.h) updates from the age of the newest accepted state.
//  3. the force: the command — zero if it is not finite (counted) — saturated to the profile's
//     max_force_N (or what SetMaxForce set since) with its direction kept (counted when it was),
//     times the watchdog's gain. So |F| ≤ max_force_N always, and F is zero unless valid states
//     arrive.
//  4. sent, with the operating state and the newest accepted seq, to the device's address. Nothing
//     is sent before the first valid state (the device is not yet known).
// The device is the sender of the first valid state. While it is live (ENABLED or RAMPING) another
// sender is refused (kForeignSender); once the force is zero (DISABLED, FAULT) a valid state from
// a new sender makes it the device (a restarted adapter), its sequence numbers counted afresh.
//
// Readings (HapticDevice): position, orientation and velocity of the newest accepted state (the
// device frame's origin, identity and zero before any); applied_force() the force sent at the
// last Step (what the device was asked to render: the bridge cannot see what it did); time_s()
// the bridge clock at the last Step, s since construction. The hand force argument of Step is not
// used: the person's hand pushes the real handle.

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "haptics/device_profile.h"
#include "haptics/master_device.h"
#include "sim/device/device_messages.h"
#include "sim/device/force_watchdog.h"
#include "sim/device/message_parser.h"
#include "sim/device/udp_socket.h"

namespace hapnav::sim {

/// A monotonic clock in seconds, replaceable in tests.
class MonotonicClock {
 public:
  virtual ~MonotonicClock() = default;
  virtual double now_s() const noexcept = 0;
};

/// std::chrono::steady_clock (CLOCK_MONOTONIC), s.
class SteadyClock final : public MonotonicClock {
 public:
  double now_s() const noexcept override;
  static const SteadyClock& Instance() noexcept;
};

struct NetworkDeviceConfig {
  std::string host = "127.0.0.1";  ///< the address the bridge binds (0.0.0.0: every interface)
  int port = 47011;                ///< the UDP port it binds (0: a free one, see port())
  haptics::DeviceProfile profile = haptics::FindDeviceProfile("touch");  ///< max_force_N clamps the force
  double period_s = 1e-3;                                                ///< the bridge period T, s
  WatchdogConfig watchdog;
  double max_position_m = 1.0;      ///< |measured_cp.position| beyond this is refused, m
  double max_speed_m_per_s = 10.0;  ///< |measured_cv| beyond this is refused, m/s
  /// Throws std::invalid_argument naming the field (the profile through DeviceProfile::Validate).
  void Validate() const;
};

/// What the bridge has seen and done so far.
struct BridgeCounters {
  std::int64_t datagrams = 0;                         ///< datagrams read (accepted + refused)
  std::int64_t accepted = 0;                          ///< valid states taken
  std::array<std::int64_t, kRefusalKinds> refused{};  ///< by Refusal (index = its value)
  std::int64_t sent = 0;                              ///< commands sent
  std::int64_t send_failures = 0;                     ///< commands the socket did not take
  std::int64_t non_finite_commands = 0;               ///< Steps whose command was not finite (sent as zero)
  std::int64_t saturated_commands = 0;                ///< Steps whose command exceeded max_force_N
  std::int64_t peer_changes = 0;                      ///< a new sender became the device
  double longest_gap_s = 0.0;                         ///< longest time between accepted states, s
  Refusal last_refusal = Refusal::kNone;
  double last_refusal_s = 0.0;  ///< bridge time of the last refusal, s
  RefusalDetail last_detail;    ///< its text

  std::int64_t refused_total() const noexcept;
};

class NetworkMasterDevice final : public haptics::HapticDevice {
 public:
  /// The most datagrams one Step reads; more wait for the next (a flood cannot stall the loop).
  static constexpr int kMaxDatagramsPerStep = 64;

  /// Validates `config` and binds the socket (throws what NetworkDeviceConfig::Validate and
  /// UdpSocket throw). `clock` must outlive the device (null: SteadyClock).
  explicit NetworkMasterDevice(const NetworkDeviceConfig& config, const MonotonicClock* clock = nullptr);

  /// One bridge period (see the file comment). `hand_force_N` is not used.
  void Step(const haptics::Vec3& hand_force_N, const haptics::Vec3& commanded_force_N) noexcept override;

  const haptics::Vec3& position() const noexcept override { return state_.p_DH_m; }
  const haptics::Vec3& velocity() const noexcept override { return state_.v_DH_m_per_s; }
  const Eigen::Quaterniond& orientation() const noexcept override { return state_.q_DH; }
  const haptics::Vec3& applied_force() const noexcept override { return sent_.force_N; }
  double time_s() const noexcept override { return now_s_; }
  double period_s() const noexcept override { return config_.period_s; }

  bool has_state() const noexcept { return has_state_; }
  const DeviceStateMessage& last_state() const noexcept { return state_; }  ///< the newest accepted state
  bool clutch() const noexcept { return state_.clutch; }
  bool coag() const noexcept { return state_.coag; }
  /// Bridge time since the newest accepted state arrived, s (+∞ before any).
  double state_age_s() const noexcept;
  BridgeState state() const noexcept { return watchdog_.state(); }
  const ForceWatchdog& watchdog() const noexcept { return watchdog_; }
  const DeviceCommandMessage& last_command() const noexcept { return sent_; }  ///< the last command built
  const BridgeCounters& counters() const noexcept { return counters_; }
  int port() const noexcept { return socket_.port(); }
  /// The socket's descriptor, for a caller that waits for datagrams with poll() (tests).
  int socket_fd() const noexcept { return socket_.fd(); }
  const NetworkDeviceConfig& config() const noexcept { return config_; }
  /// The force bound of step 3 from the next Step on (another profile's max_force_N, N);
  /// config().profile stays the one it was built with. A value not finite or not > 0 is ignored.
  void SetMaxForce(double max_force_N) noexcept {
    if (std::isfinite(max_force_N) && max_force_N > 0) max_force_N_ = max_force_N;
  }
  double max_force_N() const noexcept { return max_force_N_; }  ///< the force bound of step 3, N

 private:
  void Take(std::string_view datagram, const UdpPeer& from) noexcept;
  void Refuse(Refusal refusal) noexcept;

  NetworkDeviceConfig config_;
  const MonotonicClock& clock_;
  double t0_s_;
  UdpSocket socket_;
  ForceWatchdog watchdog_;
  double max_force_N_ = 0.0;
  double now_s_ = 0.0;

  bool has_state_ = false;
  bool has_peer_ = false;
  UdpPeer peer_;
  DeviceStateMessage state_;      // the newest accepted
  DeviceStateMessage candidate_;  // being parsed
  double last_valid_s_ = 0.0;
  std::uint64_t last_seq_ = 0;
  DeviceCommandMessage sent_;

  BridgeCounters counters_;
  RefusalDetail why_;
  std::array<char, kMaxDatagramBytes + 1> receive_{};
  std::array<char, kMaxDatagramBytes> send_{};
};

}  // namespace hapnav::sim
