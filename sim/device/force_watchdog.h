#pragma once
// The bridge's watchdog (docs/device.md "Watchdog"): the gain in [0, 1] that multiplies the force
// sent to the device, from how long ago the newest valid state arrived.
//
//   no valid state yet                   DISABLED, g = 0
//   age ≤ timeout                        ENABLED,  g rises at 1/enable_ramp_s per second to 1
//   age > timeout (tripped at t_trip =   RAMPING,  g = g_trip − (now − t_trip)/ramp_s, linear,
//     last valid + timeout)                        g_trip the gain at t_trip
//   g reached 0                          FAULT,    g = 0 until a valid state arrives, then ENABLED
//                                                  with g rising from 0 again
// So the force is zero at most timeout_s + ramp_s after the last valid state (exactly then from
// full gain; the ramp is anchored on t_trip, not on the Update that noticed it), and after the
// device comes back it returns over enable_ramp_s, never at once. Times are the caller's monotonic
// clock, s. Update allocates nothing and throws nothing.

#include <cstdint>

#include "sim/device/device_messages.h"

namespace hapnav::sim {

struct WatchdogConfig {
  double timeout_s = 0.05;     ///< no valid state for longer than this trips the watchdog, s
  double ramp_s = 0.05;        ///< then the gain falls from 1 to 0 linearly over this, s
  double enable_ramp_s = 0.1;  ///< the gain rises from 0 to 1 over this after enabling, s (0: at once)
  /// Throws std::invalid_argument naming the field: timeout finite and > 0, ramps finite and ≥ 0.
  void Validate() const;
};

class ForceWatchdog {
 public:
  /// Validates the config (throws std::invalid_argument).
  explicit ForceWatchdog(const WatchdogConfig& config);

  /// The gain at `now_s` when the newest valid state arrived at `last_valid_s` (`has_state`: one
  /// has arrived at all). `now_s` must not decrease between calls.
  void Update(double now_s, bool has_state, double last_valid_s) noexcept;

  double gain() const noexcept { return gain_; }
  BridgeState state() const noexcept { return state_; }
  std::int64_t trips() const noexcept { return trips_; }   ///< entries into RAMPING
  double last_trip_s() const noexcept { return trip_s_; }  ///< t_trip of the last trip (0 before one)
  const WatchdogConfig& config() const noexcept { return config_; }

 private:
  WatchdogConfig config_;
  BridgeState state_ = BridgeState::kDisabled;
  double gain_ = 0.0;
  double previous_s_ = 0.0;
  bool started_ = false;
  double trip_s_ = 0.0;
  double trip_gain_ = 0.0;
  std::int64_t trips_ = 0;
};

}  // namespace hapnav::sim
