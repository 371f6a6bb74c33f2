#include "sim/device/force_watchdog.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hapnav::sim {
namespace {

constexpr double kT = 1e-3;  // the bridge period the watchdog is updated at
// Gains are sums and differences of a few ratios of times of order 0.1 s: rounding ≤ 1e-15.
constexpr double kGainTol = 1e-12;

WatchdogConfig Config() {
  WatchdogConfig c;
  c.timeout_s = 0.05;
  c.ramp_s = 0.05;
  c.enable_ramp_s = 0.1;
  return c;
}

// Updates `w` every period from `from` to `to` (inclusive of `to`, to within rounding), the
// newest state having arrived at `last_valid`.
void RunStale(ForceWatchdog& w, double from, double to, double last_valid) {
  for (double t = from; t <= to + 1e-12; t += kT) w.Update(t, true, last_valid);
}

TEST(ForceWatchdog, DisabledWithoutAnyState) {
  ForceWatchdog w(Config());
  for (int k = 0; k < 100; ++k) w.Update(k * kT, false, 0.0);
  EXPECT_EQ(w.state(), BridgeState::kDisabled);
  EXPECT_EQ(w.gain(), 0.0);
}

TEST(ForceWatchdog, TheGainRisesLinearlyOverTheEnableRamp) {
  ForceWatchdog w(Config());
  w.Update(0.0, true, 0.0);
  EXPECT_EQ(w.state(), BridgeState::kEnabled);
  EXPECT_EQ(w.gain(), 0.0);
  for (int k = 1; k <= 150; ++k) {
    const double t = k * kT;
    w.Update(t, true, t);  // a fresh state every period
    EXPECT_NEAR(w.gain(), std::min(1.0, t / 0.1), kGainTol) << t;
  }
}

TEST(ForceWatchdog, NoStateForTheTimeoutRampsToZeroOverTheRampTime) {
  const WatchdogConfig c = Config();
  ForceWatchdog fresh(c);
  for (double t = 0.0; t <= 0.5 + 1e-12; t += kT) fresh.Update(t, true, t);
  ASSERT_EQ(fresh.gain(), 1.0);
  const double last = 0.5;
  // Age ≤ timeout: still ENABLED at full gain (the boundary itself is not stale).
  for (int k = 1; k <= 50; ++k) {
    fresh.Update(last + k * kT, true, last);
    EXPECT_EQ(fresh.state(), BridgeState::kEnabled) << k;
    EXPECT_EQ(fresh.gain(), 1.0);
  }
  // Then RAMPING, g = 1 − (t − t_trip)/ramp with t_trip = last + timeout, until it reaches 0.
  int ramping = 0;
  for (int k = 51; k <= 120; ++k) {
    const double t = last + k * kT;
    fresh.Update(t, true, last);
    const double expected = std::max(0.0, 1.0 - (t - (last + c.timeout_s)) / c.ramp_s);
    EXPECT_NEAR(fresh.gain(), expected, kGainTol) << k;
    if (expected > kGainTol) {
      EXPECT_EQ(fresh.state(), BridgeState::kRamping) << k;
      ++ramping;
    }
    // One period past the zero time (the boundary tick may round either way): FAULT, exactly zero.
    if (t >= last + c.timeout_s + c.ramp_s + kT / 2) {
      EXPECT_EQ(fresh.gain(), 0.0) << k;
      EXPECT_EQ(fresh.state(), BridgeState::kFault) << k;
    }
  }
  // The ramp lasted the ramp time: 49 periods strictly between full and zero (k = 51 … 99).
  EXPECT_EQ(ramping, 49);
  EXPECT_EQ(fresh.trips(), 1);
  EXPECT_NEAR(fresh.last_trip_s(), last + c.timeout_s, 1e-15);
}

TEST(ForceWatchdog, ATripNoticedLateIsStillAnchoredAtTheTimeout) {
  // The loop stalled: the next Update comes 80 ms after the last valid state. The gain is what a
  // ramp started at last + timeout reached by then: 1 − 30/50.
  const WatchdogConfig c = Config();
  ForceWatchdog w(c);
  for (double t = 0.0; t <= 0.3 + 1e-12; t += kT) w.Update(t, true, t);
  const double last = 0.3;
  w.Update(last + 0.08, true, last);
  EXPECT_EQ(w.state(), BridgeState::kRamping);
  EXPECT_NEAR(w.gain(), 1.0 - 0.03 / c.ramp_s, kGainTol);
  w.Update(last + c.timeout_s + c.ramp_s, true, last);
  EXPECT_EQ(w.gain(), 0.0);
  EXPECT_EQ(w.state(), BridgeState::kFault);
}

TEST(ForceWatchdog, ATripDuringTheEnableRampStartsFromTheGainThenAndEndsSooner) {
  const WatchdogConfig c = Config();
  ForceWatchdog w(c);
  // Fresh states for 40 ms: g = 0.4; then none. At t_trip = 0.04 + 0.05 the gain has risen to 0.9
  // (it rises until the timeout), and it falls to zero 0.9·ramp later.
  for (double t = 0.0; t <= 0.04 + 1e-12; t += kT) w.Update(t, true, t);
  RunStale(w, 0.041, 0.2, 0.04);
  EXPECT_EQ(w.state(), BridgeState::kFault);
  ForceWatchdog v(c);
  for (double t = 0.0; t <= 0.04 + 1e-12; t += kT) v.Update(t, true, t);
  double zero_at = -1;
  for (double t = 0.041; t <= 0.2; t += kT) {
    v.Update(t, true, 0.04);
    if (v.gain() == 0.0 && zero_at < 0) zero_at = t;
  }
  // Zero at 0.09 + 0.9·0.05 = 0.135 s, seen on the first period at or after it (≤ one period late).
  EXPECT_GE(zero_at, 0.135 - 1e-9);
  EXPECT_LE(zero_at, 0.135 + kT + 1e-9);
}

TEST(ForceWatchdog, FreshStatesAfterAFaultRampTheForceBackUp) {
  const WatchdogConfig c = Config();
  ForceWatchdog w(c);
  for (double t = 0.0; t <= 0.2 + 1e-12; t += kT) w.Update(t, true, t);
  RunStale(w, 0.201, 0.4, 0.2);
  ASSERT_EQ(w.state(), BridgeState::kFault);
  // The device comes back at 0.4: ENABLED again, the gain rising from 0, never a jump.
  double previous = 0.0;
  for (int k = 1; k <= 120; ++k) {
    const double t = 0.4 + k * kT;
    w.Update(t, true, t);
    EXPECT_EQ(w.state(), BridgeState::kEnabled);
    EXPECT_LE(w.gain() - previous, kT / c.enable_ramp_s + kGainTol);
    previous = w.gain();
  }
  EXPECT_EQ(w.gain(), 1.0);
  EXPECT_EQ(w.trips(), 1);
}

TEST(ForceWatchdog, ZeroRampTimesActAtOnce) {
  WatchdogConfig c = Config();
  c.ramp_s = 0.0;
  c.enable_ramp_s = 0.0;
  ForceWatchdog w(c);
  w.Update(0.0, true, 0.0);
  EXPECT_EQ(w.gain(), 1.0);
  w.Update(0.0505, true, 0.0);
  EXPECT_EQ(w.gain(), 0.0);
  EXPECT_EQ(w.state(), BridgeState::kFault);
}

TEST(ForceWatchdog, ConfigIsValidated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan}) {
    WatchdogConfig c;
    c.timeout_s = bad;
    EXPECT_THROW(ForceWatchdog{c}, std::invalid_argument);
  }
  for (double bad : {-0.1, nan}) {
    WatchdogConfig c;
    c.ramp_s = bad;
    EXPECT_THROW(ForceWatchdog{c}, std::invalid_argument);
    c = WatchdogConfig{};
    c.enable_ramp_s = bad;
    EXPECT_THROW(ForceWatchdog{c}, std::invalid_argument);
  }
}

}  // namespace
}  // namespace hapnav::sim
