#include "sim/teleop/teleop_channel.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "haptics/config_check.h"

namespace hapnav::sim {
namespace {

constexpr haptics::ConfigCheck Require("TeleopChannelConfig");

// Seconds → whole periods, rounded up with a tolerance of 1e-9 period (0.005 s at 1 ms is 5).
int ToTicks(double seconds, double period_s) noexcept { return static_cast<int>(std::ceil(seconds / period_s - 1e-9)); }

}  // namespace

int TeleopChannelConfig::LatencyTicks() const noexcept {
  return latency_ticks > 0 ? latency_ticks : (latency_s > 0.0 ? ToTicks(latency_s, period_s) : 0);
}

int TeleopChannelConfig::JitterTicks() const noexcept {
  return jitter_ticks > 0 ? jitter_ticks : (jitter_s > 0.0 ? ToTicks(jitter_s, period_s) : 0);
}

void TeleopChannelConfig::Validate() const {
  Require(std::isfinite(period_s) && period_s > 0.0, "period_s", "finite and > 0", period_s);
  Require(latency_ticks >= 0, "latency_ticks", ">= 0", latency_ticks);
  Require(std::isfinite(latency_s) && latency_s >= 0.0, "latency_s", "finite and >= 0", latency_s);
  Require(latency_ticks == 0 || latency_s == 0.0, "latency_s",
          "0 when latency_ticks is set (give the latency in ticks or in seconds)", latency_s);
  Require(jitter_ticks >= 0, "jitter_ticks", ">= 0", jitter_ticks);
  Require(std::isfinite(jitter_s) && jitter_s >= 0.0, "jitter_s", "finite and >= 0", jitter_s);
  Require(jitter_ticks == 0 || jitter_s == 0.0, "jitter_s",
          "0 when jitter_ticks is set (give the jitter in ticks or in seconds)", jitter_s);
  Require(loss_probability >= 0.0 && loss_probability <= 1.0, "loss_probability", "in [0, 1]", loss_probability);
  // In double, before any int conversion can overflow.
  const double latency = latency_ticks > 0 ? latency_ticks : std::ceil(latency_s / period_s - 1e-9);
  const double jitter = jitter_ticks > 0 ? jitter_ticks : std::ceil(jitter_s / period_s - 1e-9);
  Require(latency + jitter <= kMaxDelayTicks, "latency + jitter (latency_ticks or latency_s, jitter_ticks or jitter_s)",
          "<= " + std::to_string(kMaxDelayTicks) + " ticks", latency + jitter);
  Require(max_latency_ticks >= 0, "max_latency_ticks", ">= 0", max_latency_ticks);
  Require(static_cast<double>(max_latency_ticks) + jitter <= kMaxDelayTicks, "max_latency_ticks + jitter",
          "<= " + std::to_string(kMaxDelayTicks) + " ticks", static_cast<double>(max_latency_ticks) + jitter);
}

// Compiled once here, in full (every member), for the link's two message types.
template class TeleopChannel<PoseMessage>;
template class TeleopChannel<ForceMessage>;

}  // namespace hapnav::sim
