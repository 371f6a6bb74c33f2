#include "sim/teleop/teleop_channel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hapnav::sim {
namespace {

using haptics::Vec3;

// A force message that encodes its send tick, so that what is received tells when it was sent.
ForceMessage Stamped(std::int64_t tick) { return ForceMessage{Vec3(static_cast<double>(tick), 1.0, -2.0)}; }
std::int64_t SentAt(const ForceMessage& m) { return static_cast<std::int64_t>(m.force_W.x()); }

void ExpectBalanced(const TeleopChannelStats& s) {
  EXPECT_EQ(s.sent, s.lost + s.delivered + s.dropped + s.in_flight());
  EXPECT_GE(s.in_flight(), 0);
}

TEST(TeleopChannel, IdealChannelDeliversEveryPacketTheSameTick) {
  ForceChannel channel;  // the default: no latency, no jitter, no loss
  EXPECT_EQ(channel.latency_ticks(), 0);
  EXPECT_EQ(channel.jitter_ticks(), 0);
  for (std::int64_t n = 0; n < 1000; ++n) {
    ASSERT_TRUE(channel.Send(n, Stamped(n)));
    const ForceMessage& m = channel.Receive(n);
    ASSERT_EQ(m.force_W, Stamped(n).force_W) << n;
    ASSERT_TRUE(channel.fresh());
    ASSERT_EQ(channel.held_sent_tick(), n);
  }
  const TeleopChannelStats& s = channel.stats();
  EXPECT_EQ(s.sent, 1000);
  EXPECT_EQ(s.delivered, 1000);
  EXPECT_EQ(s.lost + s.dropped + s.rejected, 0);
  EXPECT_EQ(s.max_delay_ticks, 0);
  ExpectBalanced(s);
}

TEST(TeleopChannel, LatencyOfLTicksDeliversExactlyLTicksLater) {
  for (const int L : {1, 7, 250}) {
    TeleopChannelConfig c;
    c.latency_ticks = L;
    const ForceMessage initial{Vec3(-1.0, -1.0, -1.0)};
    ForceChannel channel(c, initial);
    for (std::int64_t n = 0; n < 2000; ++n) {
      channel.Send(n, Stamped(n));
      const ForceMessage& m = channel.Receive(n);
      if (n < L) {
        ASSERT_EQ(m.force_W, initial.force_W) << "L " << L << " tick " << n;  // nothing has arrived: the initial one
        ASSERT_EQ(channel.held_sent_tick(), -1);
        ASSERT_FALSE(channel.fresh());
      } else {
        ASSERT_EQ(SentAt(m), n - L) << "L " << L << " tick " << n;
        ASSERT_TRUE(channel.fresh());
      }
    }
    EXPECT_EQ(channel.stats().max_delay_ticks, L);
    EXPECT_EQ(channel.stats().in_flight(), L);  // the last L packets are still on their way
    ExpectBalanced(channel.stats());
  }
}

TEST(TeleopChannel, LatencyInSecondsIsRoundedUpToWholeTicks) {
  TeleopChannelConfig c;
  c.latency_s = 0.005;  // 5 periods up to rounding of 0.005/0.001: 5, not 6
  EXPECT_EQ(ForceChannel(c).latency_ticks(), 5);
  c.latency_s = 0.0025;  // read at the first tick at or after the arrival: 3
  EXPECT_EQ(ForceChannel(c).latency_ticks(), 3);
  c.latency_s = 0.0;
  c.jitter_s = 0.0021;
  EXPECT_EQ(ForceChannel(c).jitter_ticks(), 3);
  c.period_s = 0.5e-3;  // 2 kHz
  c.jitter_s = 0.0;
  c.latency_s = 0.01;
  EXPECT_EQ(ForceChannel(c).latency_ticks(), 20);
}

TEST(TeleopChannel, LossRateIsWithinABinomialBoundAndTheReceiverHolds) {
  // Each packet is lost independently with probability p, so the number lost in N sends is
  // Binomial(N, p): mean N·p, standard deviation σ = √(N·p·(1 − p)). With N = 200 000 and
  // p = 0.1, σ ≈ 134 and N·p·(1 − p) = 18 000 ≫ 1, so the normal approximation is tight and a
  // correct generator falls outside ±5σ with probability below 6e-7 (Chebyshev alone: ≤ 1/25). The
  // run is seeded, hence deterministic: the bound guards the generator and the loss logic, it
  // cannot flake.
  for (const double p : {0.01, 0.1, 0.5}) {
    TeleopChannelConfig c;
    c.loss_probability = p;
    c.seed = 12345;
    ForceChannel channel(c);
    const std::int64_t N = 200000;
    std::int64_t previous_delivered = 0;
    std::int64_t held_tick = -1;
    for (std::int64_t n = 0; n < N; ++n) {
      channel.Send(n, Stamped(n));
      const ForceMessage& m = channel.Receive(n);
      const bool delivered = channel.stats().delivered > previous_delivered;
      previous_delivered = channel.stats().delivered;
      if (delivered) held_tick = n;
      // Delivered now (no latency) or lost: then the receiver still holds the last delivered one.
      ASSERT_EQ(channel.held_sent_tick(), held_tick);
      if (held_tick >= 0) {
        ASSERT_EQ(SentAt(m), held_tick);
      }
    }
    const TeleopChannelStats& s = channel.stats();
    const double sigma = std::sqrt(N * p * (1.0 - p));
    EXPECT_NEAR(static_cast<double>(s.lost), N * p, 5.0 * sigma) << "p = " << p;
    EXPECT_EQ(s.lost + s.delivered, N);  // no latency: nothing in flight, nothing reordered
    EXPECT_EQ(s.dropped, 0);
    ExpectBalanced(s);
  }
  // p = 1: nothing ever arrives; the receiver holds the initial message.
  TeleopChannelConfig c;
  c.loss_probability = 1.0;
  ForceChannel channel(c, ForceMessage{Vec3(3, 2, 1)});
  for (std::int64_t n = 0; n < 100; ++n) {
    channel.Send(n, Stamped(n));
    EXPECT_EQ(channel.Receive(n).force_W, Vec3(3, 2, 1));
  }
  EXPECT_EQ(channel.stats().lost, 100);
}

TEST(TeleopChannel, JitterIsBoundedAndDeliveryStaysInOrder) {
  // L = 3, J = 4: every arrival is 3 to 7 ticks after its send, each delay with probability 1/5.
  // Both extremes must be seen among the deliveries. A 3-tick packet is always delivered (no later
  // packet can arrive before it). A 7-tick packet n is delivered iff none of n+1…n+4 arrives by
  // n + 7, i.e. d_{n+k} > 7 − k: probability (1/5)·(1/5)(2/5)(3/5)(4/5) = 24/3125 ≈ 1/130. Packets
  // 5 apart depend on disjoint draws, so over N = 20 000 sends the chance of never seeing it is
  // below (1 − 24/3125)^4000 ≈ 4e-14 (and the run is seeded).
  TeleopChannelConfig c;
  c.latency_ticks = 3;
  c.jitter_ticks = 4;
  c.seed = 7;
  ForceChannel channel(c);
  const std::int64_t N = 20000;
  std::int64_t last_held = -1;
  int min_delay = std::numeric_limits<int>::max();
  int max_delay = 0;
  for (std::int64_t n = 0; n < N; ++n) {
    channel.Send(n, Stamped(n));
    const ForceMessage& m = channel.Receive(n);
    ASSERT_GE(channel.held_sent_tick(), last_held) << n;  // never goes back to an older packet
    if (channel.fresh()) {
      // Received every tick, so a delivery happens at its arrival tick: delay = n − send tick.
      const int delay = static_cast<int>(n - SentAt(m));
      ASSERT_GE(delay, 3) << n;
      ASSERT_LE(delay, 7) << n;
      min_delay = std::min(min_delay, delay);
      max_delay = std::max(max_delay, delay);
    }
    last_held = channel.held_sent_tick();
  }
  EXPECT_EQ(min_delay, 3);
  EXPECT_EQ(max_delay, 7);
  const TeleopChannelStats& s = channel.stats();
  EXPECT_EQ(s.max_delay_ticks, 7);
  EXPECT_GT(s.dropped, 0);  // reordering happens (a 7-tick packet overtaken by a later 3-tick one)
  EXPECT_EQ(s.lost, 0);
  EXPECT_LE(s.in_flight(), 7);
  ExpectBalanced(s);
}

TEST(TeleopChannel, SameSeedSameSequenceOtherSeedAnother) {
  auto run = [](std::uint64_t seed) {
    TeleopChannelConfig c;
    c.latency_ticks = 2;
    c.jitter_ticks = 5;
    c.loss_probability = 0.2;
    c.seed = seed;
    ForceChannel channel(c);
    std::vector<std::int64_t> held;
    for (std::int64_t n = 0; n < 5000; ++n) {
      channel.Send(n, Stamped(n));
      channel.Receive(n);
      held.push_back(channel.held_sent_tick());
    }
    return held;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(TeleopChannel, ReceivingSeldomKeepsTheNewestArrivedAndTheBooksBalanced) {
  // Sends every tick, receives every 10th: the held packet is the newest arrived by then, the
  // ring's slots are reused safely (Send settles arrivals before overwriting), the stats balance.
  TeleopChannelConfig c;
  c.latency_ticks = 4;
  c.jitter_ticks = 3;
  c.seed = 3;
  ForceChannel seldom(c);
  ForceChannel every(c);  // the same draws, received every tick
  for (std::int64_t n = 0; n < 3000; ++n) {
    seldom.Send(n, Stamped(n));
    every.Send(n, Stamped(n));
    every.Receive(n);
    if (n % 10 == 9) {
      // In-order delivery makes the held packet the newest arrived, however often one looks.
      ASSERT_EQ(seldom.Receive(n).force_W, every.held().force_W) << n;
    }
  }
  ExpectBalanced(seldom.stats());
  EXPECT_EQ(seldom.stats().lost, 0);
  EXPECT_LE(seldom.stats().max_delay_ticks, 7);
}

TEST(TeleopChannel, CallsBackInTimeAreRefusedAndCounted) {
  ForceChannel channel;
  EXPECT_TRUE(channel.Send(5, Stamped(5)));
  EXPECT_FALSE(channel.Send(5, Stamped(99)));  // a second packet in the same tick
  EXPECT_FALSE(channel.Send(4, Stamped(4)));   // back in time
  EXPECT_EQ(SentAt(channel.Receive(5)), 5);
  EXPECT_FALSE(channel.Receive(3).force_W.isZero());  // refused: the held message is returned
  EXPECT_FALSE(channel.fresh());
  EXPECT_TRUE(channel.Send(6, Stamped(6)));
  EXPECT_EQ(SentAt(channel.Receive(6)), 6);
  EXPECT_EQ(channel.stats().rejected, 3);
  EXPECT_EQ(channel.stats().sent, 2);
}

TEST(TeleopChannel, PoseMessagesTravelWhole) {
  TeleopChannelConfig c;
  c.latency_ticks = 2;
  PoseChannel channel(c);
  PoseMessage m;
  m.p_DH = Vec3(0.01, -0.02, 0.03);
  m.q_DH = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  m.clutch_engaged = false;
  channel.Send(0, m);
  channel.Receive(0);
  channel.Receive(1);
  EXPECT_TRUE(channel.held().clutch_engaged);  // still the default initial message
  const PoseMessage& r = channel.Receive(2);
  EXPECT_EQ(r.p_DH, m.p_DH);
  EXPECT_EQ(r.q_DH.coeffs(), m.q_DH.coeffs());
  EXPECT_FALSE(r.clutch_engaged);
}

TEST(TeleopChannel, ValidateNamesTheBadField) {
  auto expect_field = [](const TeleopChannelConfig& c, const std::string& field) {
    try {
      ForceChannel channel(c);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("TeleopChannelConfig"), std::string::npos) << e.what();
    }
  };
  TeleopChannelConfig c;
  c.period_s = 0.0;
  expect_field(c, "period_s");
  c = {};
  c.latency_ticks = -1;
  expect_field(c, "latency_ticks");
  c = {};
  c.latency_s = std::numeric_limits<double>::quiet_NaN();
  expect_field(c, "latency_s");
  c = {};
  c.latency_ticks = 2;
  c.latency_s = 0.002;
  expect_field(c, "latency_s");  // both given
  c = {};
  c.jitter_ticks = -3;
  expect_field(c, "jitter_ticks");
  c = {};
  c.jitter_ticks = 1;
  c.jitter_s = 0.001;
  expect_field(c, "jitter_s");
  c = {};
  c.loss_probability = 1.5;
  expect_field(c, "loss_probability");
  c = {};
  c.latency_s = 1e6;  // 1e9 ticks: more than the ring may hold
  expect_field(c, "latency + jitter");
  c = {};
  c.max_latency_ticks = -1;
  expect_field(c, "max_latency_ticks");
  c = {};
  c.max_latency_ticks = TeleopChannelConfig::kMaxDelayTicks;
  c.jitter_ticks = 1;
  expect_field(c, "max_latency_ticks + jitter");
}

TEST(TeleopChannel, ALatencyChangedWhileRunningNeitherSkipsNorStalls) {
  TeleopChannelConfig c;
  c.max_latency_ticks = 30;
  ForceChannel channel(c);
  EXPECT_EQ(channel.latency_ticks(), 0);
  EXPECT_EQ(channel.max_latency_ticks(), 30);
  EXPECT_FALSE(channel.SetLatency(31));  // beyond the ring it was sized for
  EXPECT_FALSE(channel.SetLatency(-1));
  std::int64_t n = 0;
  const auto step = [&] {
    EXPECT_TRUE(channel.Send(n, Stamped(n)));
    channel.Receive(n);
    ++n;
    return channel.held_sent_tick();
  };
  for (int i = 0; i < 10; ++i) {
    const std::int64_t now = step();
    EXPECT_EQ(now, n - 1);
  }
  // Up to 20 ticks: a packet every other tick at most 1 newer than the last (the receiver holds in
  // between: never a gap in the stream), until the delay is 20, after 20 packets.
  ASSERT_TRUE(channel.SetLatency(20));
  std::int64_t held = channel.held_sent_tick();
  // `ticks` steps, each advancing the held packet by `least` to `most` ticks of the stream.
  auto expect_stream_advances = [&](int ticks, std::int64_t least, std::int64_t most) {
    for (int i = 0; i < ticks; ++i) {
      const std::int64_t now = step();
      EXPECT_GE(now - held, least) << i;
      EXPECT_LE(now - held, most) << i;
      held = now;
    }
  };
  expect_stream_advances(60, 0, 1);
  EXPECT_EQ(channel.latency_ticks(), 20);
  EXPECT_EQ(n - 1 - channel.held_sent_tick(), 20);
  // Down to 5, a tick every other packet: at least one and at most two ticks of the stream a tick
  // (of two packets arriving together the older dropped), until the delay is 5, after 30 packets.
  ASSERT_TRUE(channel.SetLatency(5));
  EXPECT_EQ(channel.latency_target_ticks(), 5);
  expect_stream_advances(40, 1, 2);
  EXPECT_EQ(channel.latency_ticks(), 5);
  EXPECT_EQ(n - 1 - channel.held_sent_tick(), 5);
  // Up to the most the ring holds, then down to none: every packet accounted for.
  ASSERT_TRUE(channel.SetLatency(30));
  for (int i = 0; i < 80; ++i) step();
  EXPECT_EQ(n - 1 - channel.held_sent_tick(), 30);
  ASSERT_TRUE(channel.SetLatency(0));
  for (int i = 0; i < 80; ++i) step();
  EXPECT_EQ(channel.held_sent_tick(), n - 1);
  ExpectBalanced(channel.stats());
  EXPECT_EQ(channel.stats().in_flight(), 0);
  EXPECT_EQ(channel.stats().max_delay_ticks, 30);
}

}  // namespace
}  // namespace hapnav::sim
