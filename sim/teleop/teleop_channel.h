#pragma once
// The teleoperation communication channel (docs/design.md §2, one tick): one direction of the link
// between master console and slave robot, carrying one fixed-size message per tick at the servo
// rate (1 kHz). The paper (§2) notes that a force vector is small enough to send every tick; the
// link (sim/teleop/teleop_link.h) uses two channels: master → slave the handle pose (PoseMessage),
// slave → master the force (ForceMessage).
//
// Model, per packet sent at tick n (a packet's sequence number is its send tick):
//  - lost with probability p (Bernoulli, seeded), else it arrives at tick n + L + j, with the
//    latency L and the jitter j uniform in {0, …, J} (seeded); L and J are whole ticks;
//  - in-order delivery: at a Receive(t) the receiver takes the newest packet (highest sequence
//    number) that has arrived by t, if it is newer than the one it holds; every other arrived
//    packet is dropped — a late packet older than the last delivered one is never delivered, and
//    of several arriving by the same tick only the newest is;
//  - hold: while no newer packet arrives (loss, latency, a reordered late packet) the receiver
//    keeps the last delivered message (before the first one, the initial message).
// Ideal by default (L = J = 0, p = 0): a packet sent at tick n is delivered by Receive(n).
//
// Every sent packet ends as exactly one of lost, delivered, dropped, or is still in flight:
// sent = lost + delivered + dropped + in_flight. The delay of a delivered packet is its arrival
// tick minus its send tick (∈ [L, L + J]), independent of how often Receive is called.
//
// Storage is a ring of L + J + 1 slots allocated at construction: a packet sent at tick n has
// arrived by n + L + J, so its slot (n mod (L + J + 1)) is free again by the time tick
// n + L + J + 1 sends; Send first settles arrivals up to the tick before, so this holds even when
// Receive is not called every tick. A latency changed while running (SetLatency, up to
// max_latency_ticks, for which the ring is sized at construction) moves toward the new value so
// that the delivered stream neither jumps nor stalls for longer than the change: going up a tick
// per Send — every other tick brings no packet (the receiver holds), ΔL ticks of holding in all;
// going down a tick every other Send — two packets sent a tick apart arrive in the same tick (the
// newer delivered), so the stream plays at twice its pace, at most two of its ticks a tick, for
// 2·ΔL ticks. (Down a tick per Send would have every packet of the change arrive at one tick: a
// jump of ΔL ticks of the stream.)
// Send and Receive allocate nothing and throw nothing; each
// costs O(L + J) (a scan of the ring). Deterministic: the same config (seed included) and the
// same calls give the same deliveries. Not thread-safe (lockstep use, docs/design.md §2).

#include <cstdint>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>

#include "haptics/geometry_types.h"
#include "sim/teleop/random.h"

namespace hapnav::sim {

/// Channel settings. Latency and jitter are given in ticks or in seconds (not both for the same
/// quantity); seconds are rounded up to whole periods — the receiver polls once per tick, so a
/// packet is read at the first tick at or after its arrival — with a tolerance of 1e-9 period so
/// that 0.005 s at 1 ms is 5 ticks, not 6.
struct TeleopChannelConfig {
  double period_s = 1e-3;         ///< T, the tick period, finite and > 0
  int latency_ticks = 0;          ///< L in ticks, ≥ 0
  double latency_s = 0.0;         ///< L in seconds, finite and ≥ 0 (with latency_ticks = 0)
  int jitter_ticks = 0;           ///< J in ticks, ≥ 0: each packet's extra delay is uniform in {0…J}
  double jitter_s = 0.0;          ///< J in seconds, finite and ≥ 0 (with jitter_ticks = 0)
  double loss_probability = 0.0;  ///< p, in [0, 1]: a lost packet never arrives (the receiver holds)
  std::uint64_t seed = 0;         ///< seeds the loss and jitter draws (SplitMix64, sim/teleop/random.h)
  /// The largest latency SetLatency may set, ticks, ≥ 0: the ring holds max(L, this) + J + 1
  /// slots (and Send and Receive cost as much); 0: L, the latency cannot be raised.
  int max_latency_ticks = 0;

  /// L + J must stay at or below this many ticks (100 s at 1 kHz): the ring holds L + J + 1 slots.
  static constexpr int kMaxDelayTicks = 100000;

  /// L in ticks (latency_ticks, or latency_s rounded up to periods). Call after Validate.
  int LatencyTicks() const noexcept;
  /// J in ticks (jitter_ticks, or jitter_s rounded up to periods). Call after Validate.
  int JitterTicks() const noexcept;
  /// Throws std::invalid_argument naming "TeleopChannelConfig", the field and the value: period
  /// finite and > 0; ticks ≥ 0; seconds finite and ≥ 0; ticks and seconds not both non-zero for
  /// latency or for jitter; loss probability in [0, 1]; max_latency_ticks ≥ 0; max(L,
  /// max_latency_ticks) + J ≤ kMaxDelayTicks.
  void Validate() const;
};

/// What a channel has done so far. sent = lost + delivered + dropped + in_flight().
struct TeleopChannelStats {
  std::int64_t sent = 0;       ///< packets accepted by Send
  std::int64_t lost = 0;       ///< lost in the channel (probability p)
  std::int64_t delivered = 0;  ///< became the receiver's held message
  std::int64_t dropped = 0;    ///< arrived, but older than the held message or than another arriving by the same tick
  /// Calls refused: Send at a tick not after the last Send or before the last Receive, Receive at a
  /// tick before the latest seen.
  std::int64_t rejected = 0;
  int max_delay_ticks = 0;  ///< largest arrival − send tick of a delivered packet (0 before any)

  std::int64_t in_flight() const noexcept { return sent - lost - delivered - dropped; }
};

/// Master → slave: the handle pose in the device frame D and the clutch state, sampled at the
/// send tick. The clutch state travels with the pose so that the slave re-anchors on the first
/// engaged pose it receives, whatever the delay (sim/teleop/teleop_mapping.h).
struct PoseMessage {
  haptics::Vec3 p_DH = haptics::Vec3::Zero();                ///< handle position (m, in D)
  Eigen::Quaterniond q_DH = Eigen::Quaterniond::Identity();  ///< handle orientation R_DH (unit)
  bool clutch_engaged = true;                                ///< false: the slave holds, the master repositions
};

/// Slave → master: the force on the slave tool in the world frame W (N), as the slave's force
/// model (after its stabiliser) computed it at the send tick.
struct ForceMessage {
  haptics::Vec3 force_W = haptics::Vec3::Zero();
};

/// One direction of the channel, carrying `Message`: a fixed-size value, default constructible,
/// whose copy neither throws nor allocates (e.g. PoseMessage, ForceMessage).
///
/// Ticks are the caller's clock (tick n at time n·T). Calls must not go back in time: Send ticks
/// strictly increase and are ≥ the latest Receive tick; Receive ticks do not decrease. A call that
/// breaks this is refused (Send returns false, Receive returns the held message unchanged) and
/// counted in stats().rejected — never undefined.
template <class Message>
class TeleopChannel {
  // Eigen's fixed-size copies do not throw but are not declared noexcept: copyability is checked,
  // not throwing is the documented requirement.
  static_assert(std::is_copy_assignable_v<Message> && std::is_default_constructible_v<Message>,
                "TeleopChannel: the message must be copy-assignable and default constructible");

 public:
  /// Validates the config (throws std::invalid_argument, see TeleopChannelConfig::Validate) and
  /// allocates the ring. The receiver holds `initial` until the first delivery.
  explicit TeleopChannel(const TeleopChannelConfig& config = {}, const Message& initial = Message{});

  /// Sends `message` at `tick`: drawn lost, or queued to arrive at tick + L + j. Returns false
  /// (and sends nothing, draws nothing) when refused: tick ≤ the last Send tick or < the latest
  /// Receive tick. noexcept, no allocation.
  bool Send(std::int64_t tick, const Message& message) noexcept;

  /// The message the receiver holds at `tick`: the newest packet arrived by `tick` if it is newer
  /// than the one held (then fresh() is true), else the held one. Refused (held message returned,
  /// fresh() false) when tick is before the latest tick seen. The reference stays valid until the
  /// next Send or Receive. noexcept, no allocation.
  const Message& Receive(std::int64_t tick) noexcept;

  /// The latency L from the next Send on, moving from the current one to `ticks`, up a tick per
  /// Send, down a tick every other Send (see the file comment); packets in flight keep their arrival. False (nothing
  /// changes) unless 0 ≤ ticks ≤ max(the configured L, max_latency_ticks). noexcept, no allocation.
  bool SetLatency(int ticks) noexcept;

  const Message& held() const noexcept { return held_; }
  /// Send tick of the held message; −1 while the initial message is held.
  std::int64_t held_sent_tick() const noexcept { return held_seq_; }
  /// True when the last Receive returned a newer message than the Receive before it (always the
  /// case for a delivery when Receive is called every tick).
  bool fresh() const noexcept { return fresh_; }
  const TeleopChannelStats& stats() const noexcept { return stats_; }
  int latency_ticks() const noexcept { return latency_; }                ///< L of the next Send
  int latency_target_ticks() const noexcept { return latency_target_; }  ///< L once SetLatency's change is done
  int max_latency_ticks() const noexcept { return max_latency_; }        ///< the largest L SetLatency takes
  int jitter_ticks() const noexcept { return jitter_; }                  ///< J
  const TeleopChannelConfig& config() const noexcept { return config_; }

 private:
  struct Slot {
    Message message{};
    std::int64_t seq = 0;
    std::int64_t arrival = 0;
    bool occupied = false;
  };

  void Settle(std::int64_t tick) noexcept;  // deliver/drop every packet arrived by `tick`

  TeleopChannelConfig config_;
  int latency_ = 0;
  int latency_target_ = 0;
  bool down_phase_ = false;  // going down: the first of the two packets at each latency
  int max_latency_ = 0;
  int jitter_ = 0;
  SplitMix64 rng_;
  std::vector<Slot> ring_;
  Message held_;
  std::int64_t held_seq_ = -1;
  std::int64_t last_send_ = -1;  // ticks start at 0
  std::int64_t now_ = 0;         // latest Receive tick, or 0
  std::int64_t seen_seq_ = -1;   // held_seq_ at the last Receive
  bool fresh_ = false;
  TeleopChannelStats stats_;
};

template <class Message>
TeleopChannel<Message>::TeleopChannel(const TeleopChannelConfig& config, const Message& initial)
    : config_(config), held_(initial) {
  config_.Validate();
  latency_ = latency_target_ = config_.LatencyTicks();
  max_latency_ = latency_ > config_.max_latency_ticks ? latency_ : config_.max_latency_ticks;
  jitter_ = config_.JitterTicks();
  rng_ = SplitMix64(config_.seed);
  ring_.resize(static_cast<std::size_t>(max_latency_) + static_cast<std::size_t>(jitter_) + 1);
}

template <class Message>
bool TeleopChannel<Message>::SetLatency(int ticks) noexcept {
  if (ticks < 0 || ticks > max_latency_) return false;
  latency_target_ = ticks;
  return true;
}

template <class Message>
bool TeleopChannel<Message>::Send(std::int64_t tick, const Message& message) noexcept {
  if (tick <= last_send_ || tick < now_) {
    ++stats_.rejected;
    return false;
  }
  last_send_ = tick;
  ++stats_.sent;
  // Both draws every time, so the jitter sequence does not depend on the loss probability.
  const bool lost = rng_.Uniform01() < config_.loss_probability;  // u ∈ [0, 1): never for p = 0, always for p = 1
  const auto extra = static_cast<std::int64_t>(rng_.UniformInt(static_cast<std::uint64_t>(jitter_)));
  if (lost) {
    ++stats_.lost;
    return true;
  }
  Slot& slot = ring_[static_cast<std::size_t>(tick % static_cast<std::int64_t>(ring_.size()))];
  // Its previous packet was sent at least max L + J + 1 ticks ago (every L ≤ max L): it has
  // arrived by tick − 1.
  if (slot.occupied) Settle(tick - 1);
  slot.message = message;
  slot.seq = tick;
  slot.arrival = tick + latency_ + extra;
  slot.occupied = true;
  // A latency being changed moves up a tick a packet (every other tick brings none), down a tick
  // every other packet (two packets a tick arrive): the stream holds or plays at twice its pace.
  if (latency_ < latency_target_) {
    ++latency_;
  } else if (latency_ > latency_target_) {
    down_phase_ = !down_phase_;
    if (!down_phase_) --latency_;
  }
  return true;
}

template <class Message>
const Message& TeleopChannel<Message>::Receive(std::int64_t tick) noexcept {
  fresh_ = false;
  if (tick < now_) {
    ++stats_.rejected;
    return held_;
  }
  now_ = tick;
  Settle(tick);
  fresh_ = held_seq_ != seen_seq_;
  seen_seq_ = held_seq_;
  return held_;
}

template <class Message>
void TeleopChannel<Message>::Settle(std::int64_t tick) noexcept {
  Slot* newest = nullptr;
  for (Slot& slot : ring_) {
    if (!slot.occupied || slot.arrival > tick) continue;
    if (slot.seq > held_seq_ && (newest == nullptr || slot.seq > newest->seq)) newest = &slot;
  }
  for (Slot& slot : ring_) {
    if (!slot.occupied || slot.arrival > tick) continue;
    slot.occupied = false;
    if (&slot != newest) ++stats_.dropped;
  }
  if (newest != nullptr) {
    held_ = newest->message;
    held_seq_ = newest->seq;
    ++stats_.delivered;
    const int delay = static_cast<int>(newest->arrival - newest->seq);
    if (delay > stats_.max_delay_ticks) stats_.max_delay_ticks = delay;
  }
}

using PoseChannel = TeleopChannel<PoseMessage>;
using ForceChannel = TeleopChannel<ForceMessage>;

}  // namespace hapnav::sim
