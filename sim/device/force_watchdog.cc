#include "sim/device/force_watchdog.h"

#include <algorithm>
#include <cmath>

#include "haptics/config_check.h"

namespace hapnav::sim {

void WatchdogConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("WatchdogConfig");
  Require(std::isfinite(timeout_s) && timeout_s > 0, "timeout_s", "finite and > 0", timeout_s);
  Require(std::isfinite(ramp_s) && ramp_s >= 0, "ramp_s", "finite and >= 0", ramp_s);
  Require(std::isfinite(enable_ramp_s) && enable_ramp_s >= 0, "enable_ramp_s", "finite and >= 0", enable_ramp_s);
}

ForceWatchdog::ForceWatchdog(const WatchdogConfig& config) : config_(config) { config_.Validate(); }

void ForceWatchdog::Update(double now_s, bool has_state, double last_valid_s) noexcept {
  const double dt = started_ ? std::max(0.0, now_s - previous_s_) : 0.0;
  started_ = true;
  previous_s_ = now_s;
  if (!has_state) {
    state_ = BridgeState::kDisabled;
    gain_ = 0.0;
    return;
  }
  const double trip_at = last_valid_s + config_.timeout_s;
  if (now_s <= trip_at) {
    if (state_ != BridgeState::kEnabled) state_ = BridgeState::kEnabled;  // from DISABLED, RAMPING or FAULT
    gain_ = config_.enable_ramp_s > 0 ? std::min(1.0, gain_ + dt / config_.enable_ramp_s) : 1.0;
    return;
  }
  if (state_ == BridgeState::kEnabled) {
    // The gain at t_trip: it rose until then (at most dt ago it was gain_ − rise, so take what it
    // was at the previous Update plus the rise up to t_trip).
    const double before = now_s - dt;
    const double rise = config_.enable_ramp_s > 0 ? std::max(0.0, trip_at - before) / config_.enable_ramp_s : 1.0;
    trip_gain_ = std::min(1.0, gain_ + rise);
    trip_s_ = trip_at;
    state_ = BridgeState::kRamping;
    ++trips_;
  }
  if (state_ == BridgeState::kRamping) {
    gain_ = config_.ramp_s > 0 ? trip_gain_ - (now_s - trip_s_) / config_.ramp_s : 0.0;
    // Zero at t_trip + g_trip·ramp_s, to rounding: the time sums carry a few ε.
    if (gain_ <= 1e-12) {
      gain_ = 0.0;
      state_ = BridgeState::kFault;
    }
    return;
  }
  gain_ = 0.0;  // FAULT (or DISABLED with a state long gone)
  state_ = BridgeState::kFault;
}

}  // namespace hapnav::sim
