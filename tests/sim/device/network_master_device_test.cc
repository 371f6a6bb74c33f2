#include "sim/device/network_master_device.h"

#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace hapnav::sim {
namespace {

using haptics::Vec3;

// The bridge's clock, set by the test: every time below is exact.
class ManualClock final : public MonotonicClock {
 public:
  double now_s() const noexcept override { return t; }
  double t = 100.0;
};

// Waits up to 1 s for `fd` to be readable: loopback delivers at once, this only guards the test.
bool WaitReadable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 1000) == 1;
}

// The device's side: a socket on loopback that sends states to the bridge and reads its commands.
class FakeDevice {
 public:
  explicit FakeDevice(int bridge_port) : socket_("127.0.0.1", 0), bridge_(UdpSocket::Peer("127.0.0.1", bridge_port)) {}

  void Send(const std::string& bytes, const NetworkMasterDevice& bridge) {
    ASSERT_TRUE(socket_.Send(std::span<const char>(bytes.data(), bytes.size()), bridge_));
    ASSERT_TRUE(WaitReadable(bridge.socket_fd()));
  }
  void SendState(std::uint64_t seq, const Vec3& p, const NetworkMasterDevice& bridge, double t_s = 0.0) {
    DeviceStateMessage m;
    m.seq = seq;
    m.t_s = t_s;
    m.p_DH_m = p;
    std::array<char, kMaxDatagramBytes> buffer{};
    const std::size_t n = EncodeDeviceState(m, buffer);
    Send(std::string(buffer.data(), n), bridge);
  }
  // Every command waiting, in order.
  std::vector<DeviceCommandMessage> Commands() {
    std::vector<DeviceCommandMessage> out;
    std::array<char, 2048> buffer{};
    UdpPeer from;
    for (long n; (n = socket_.Receive(buffer, from)) >= 0;) {
      DeviceCommandMessage m;
      RefusalDetail why;
      EXPECT_EQ(ParseDeviceCommand(std::string_view(buffer.data(), static_cast<std::size_t>(n)), m, why),
                Refusal::kNone)
          << why.text();
      out.push_back(m);
    }
    return out;
  }
  UdpSocket& socket() { return socket_; }

 private:
  UdpSocket socket_;
  UdpPeer bridge_;
};

NetworkDeviceConfig Config(double enable_ramp_s = 0.0) {
  NetworkDeviceConfig c;
  c.port = 0;  // a free port: tests may run in parallel
  c.watchdog.enable_ramp_s = enable_ramp_s;
  return c;
}

TEST(NetworkMasterDevice, NothingIsSentBeforeTheFirstValidState) {
  ManualClock clock;
  NetworkMasterDevice bridge(Config(), &clock);
  FakeDevice device(bridge.port());
  bridge.Step(Vec3::Zero(), Vec3(1, 0, 0));
  EXPECT_FALSE(bridge.has_state());
  EXPECT_EQ(bridge.state(), BridgeState::kDisabled);
  EXPECT_EQ(bridge.applied_force(), Vec3::Zero());
  EXPECT_EQ(bridge.position(), Vec3::Zero());
  EXPECT_TRUE(std::isinf(bridge.state_age_s()));
  EXPECT_EQ(bridge.counters().sent, 0);
  EXPECT_TRUE(device.Commands().empty());
}

TEST(NetworkMasterDevice, TheNewestValidStateBecomesTheReadingsAndIsAnswered) {
  ManualClock clock;
  NetworkMasterDevice bridge(Config(0.1), &clock);
  FakeDevice device(bridge.port());
  for (std::uint64_t seq = 1; seq <= 3; ++seq) device.SendState(seq, Vec3(0.01 * seq, 0, 0), bridge, 0.5 * seq);
  bridge.Step(Vec3::Zero(), Vec3(1, 0, 0));
  EXPECT_EQ(bridge.counters().accepted, 3);
  EXPECT_EQ(bridge.position(), Vec3(0.03, 0, 0));
  const std::vector<DeviceCommandMessage> commands = device.Commands();
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0].answers, 3u);
  EXPECT_EQ(commands[0].answers_t_s, 1.5);
  EXPECT_EQ(commands[0].operating_state, BridgeState::kEnabled);
  // The first period after enabling: gain 0, the force follows the enable ramp.
  EXPECT_EQ(commands[0].gain, 0.0);
  EXPECT_EQ(commands[0].force_N, Vec3::Zero());
  clock.t += 0.05;
  device.SendState(4, Vec3(0.03, 0, 0), bridge);
  bridge.Step(Vec3::Zero(), Vec3(1, 0, 0));
  EXPECT_NEAR(bridge.applied_force().x(), 0.5, 1e-12);  // 50 ms into the 100 ms ramp
}

TEST(NetworkMasterDevice, TheForceIsClampedToTheProfileWithItsDirectionKept) {
  ManualClock clock;
  NetworkMasterDevice bridge(Config(), &clock);
  FakeDevice device(bridge.port());
  const double max = bridge.config().profile.max_force_N;  // touch: 3.3 N
  std::uint64_t seq = 0;
  const auto step = [&](const Vec3& command) {
    clock.t += 1e-3;
    device.SendState(++seq, Vec3::Zero(), bridge);
    bridge.Step(Vec3::Zero(), command);
    return device.Commands().back().force_N;
  };
  const Vec3 big(10, -20, 5);
  const Vec3 sent = step(big);
  // Scaled by max/|F|: the norm is max within a few roundings, the direction that of the command.
  EXPECT_NEAR(sent.norm(), max, 1e-12);
  EXPECT_NEAR((sent.normalized() - big.normalized()).norm(), 0.0, 1e-15);
  EXPECT_EQ(bridge.counters().saturated_commands, 1);
  EXPECT_EQ(step(Vec3(1, 2, -0.5)), Vec3(1, 2, -0.5));  // within the limit: unchanged, bit for bit
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(step(Vec3(nan, 0, 0)), Vec3::Zero());
  EXPECT_EQ(step(Vec3(0, inf, 0)), Vec3::Zero());
  EXPECT_EQ(bridge.counters().non_finite_commands, 2);
  EXPECT_EQ(bridge.counters().saturated_commands, 1);
}

TEST(NetworkMasterDevice, RefusedDatagramsAreCountedByReasonAndChangeNothing) {
  ManualClock clock;
  NetworkMasterDevice bridge(Config(), &clock);
  FakeDevice device(bridge.port());
  device.SendState(5, Vec3(0.01, 0.02, 0.03), bridge);
  bridge.Step(Vec3::Zero(), Vec3(0, 0, 1));
  ASSERT_EQ(bridge.counters().accepted, 1);
  const auto refuse = [&](const std::string& bytes, Refusal expected) {
    clock.t += 1e-3;
    device.Send(bytes, bridge);
    bridge.Step(Vec3::Zero(), Vec3(0, 0, 1));
    EXPECT_EQ(bridge.counters().last_refusal, expected) << bytes.substr(0, 80);
    EXPECT_FALSE(bridge.counters().last_detail.text().empty());
    EXPECT_EQ(bridge.position(), Vec3(0.01, 0.02, 0.03)) << "a refused datagram moved the handle";
    EXPECT_EQ(bridge.last_state().seq, 5u);
  };
  const std::string good =
      R"({"seq":9,"t":0,"measured_cp":{"position":[0,0,0],"orientation":[0,0,0,1]},"measured_cv":[0,0,0],)"
      R"("buttons":{"clutch":false,"coag":false}})";
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    return s.replace(s.find(from), from.size(), to);
  };
  refuse("garbage", Refusal::kSyntax);
  refuse(with("[0,0,0],\"orientation\"", "[NaN,0,0],\"orientation\""), Refusal::kNonFinite);
  refuse(with("\"coag\":false", "\"coag\":false,\"x\":1"), Refusal::kUnknownField);
  refuse(with(",\"measured_cv\":[0,0,0]", ""), Refusal::kMissingField);
  refuse(with("[0,0,0,1]", "[0,0,0,2]"), Refusal::kBadQuaternion);
  // A device sending millimetres as metres: 30 "m" from the origin.
  refuse(with("[0,0,0],\"orientation\"", "[30,0,0],\"orientation\""), Refusal::kOutOfRange);
  refuse(with("\"measured_cv\":[0,0,0]", "\"measured_cv\":[100,0,0]"), Refusal::kOutOfRange);
  refuse(with("\"seq\":9", "\"seq\":5"), Refusal::kStaleSequence);  // a duplicate of the accepted one
  refuse(with("\"seq\":9", "\"seq\":4"), Refusal::kStaleSequence);  // reordered
  refuse(std::string(2000, '{'), Refusal::kOversize);               // cut by the receive buffer: seen whole
  const BridgeCounters& c = bridge.counters();
  EXPECT_EQ(c.refused[static_cast<std::size_t>(Refusal::kSyntax)], 1);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(Refusal::kOutOfRange)], 2);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(Refusal::kStaleSequence)], 2);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(Refusal::kOversize)], 1);
  EXPECT_EQ(c.refused_total(), 10);
  EXPECT_EQ(c.datagrams, 11);
  EXPECT_EQ(c.accepted, 1);
  // Only refused datagrams since the valid one, 10 ms ago: not yet the 50 ms timeout …
  EXPECT_EQ(bridge.state(), BridgeState::kEnabled);
  // … and they do not refresh the watchdog: 51 ms after the valid state the force ramps down.
  clock.t += 0.041;
  device.Send("garbage", bridge);
  bridge.Step(Vec3::Zero(), Vec3(0, 0, 1));
  EXPECT_EQ(bridge.state(), BridgeState::kRamping);
  EXPECT_LT(bridge.applied_force().norm(), 1.0);
}

TEST(NetworkMasterDevice, AnotherSenderIsRefusedWhileTheDeviceIsLiveAndTakesOverOnceTheForceIsZero) {
  ManualClock clock;
  NetworkMasterDevice bridge(Config(), &clock);
  FakeDevice device(bridge.port()), intruder(bridge.port());
  device.SendState(1, Vec3(0.01, 0, 0), bridge);
  bridge.Step(Vec3::Zero(), Vec3::Zero());
  clock.t += 1e-3;
  intruder.SendState(100, Vec3(-0.01, 0, 0), bridge);
  bridge.Step(Vec3::Zero(), Vec3::Zero());
  EXPECT_EQ(bridge.counters().last_refusal, Refusal::kForeignSender);
  EXPECT_EQ(bridge.position(), Vec3(0.01, 0, 0));
  EXPECT_TRUE(intruder.Commands().empty());
  // The device goes silent: after timeout + ramp the force is zero (FAULT) and a new sender — a
  // restarted adapter, its sequence from 1 again — becomes the device.
  clock.t += 0.2;
  bridge.Step(Vec3::Zero(), Vec3::Zero());
  ASSERT_EQ(bridge.state(), BridgeState::kFault);
  intruder.SendState(1, Vec3(-0.01, 0, 0), bridge);
  bridge.Step(Vec3::Zero(), Vec3::Zero());
  EXPECT_EQ(bridge.state(), BridgeState::kEnabled);
  EXPECT_EQ(bridge.position(), Vec3(-0.01, 0, 0));
  EXPECT_EQ(bridge.counters().peer_changes, 1);
  EXPECT_EQ(intruder.Commands().size(), 1u);
}

TEST(NetworkMasterDevice, WithoutStatesTheSentForceRampsToZeroWithinTimeoutPlusRamp) {
  ManualClock clock;
  NetworkDeviceConfig config = Config();
  NetworkMasterDevice bridge(config, &clock);
  FakeDevice device(bridge.port());
  const Vec3 command(0, 0, 2.0);  // within touch's 3.3 N
  const double T = config.period_s;
  double last_state_s = 0;
  for (int k = 0; k < 200; ++k) {  // 0.2 s of fresh states at 1 kHz
    device.SendState(static_cast<std::uint64_t>(k + 1), Vec3::Zero(), bridge);
    bridge.Step(Vec3::Zero(), command);
    last_state_s = bridge.time_s();
    clock.t += T;
  }
  ASSERT_EQ(bridge.applied_force(), command);
  device.Commands();
  const WatchdogConfig& w = config.watchdog;
  double zero_at = -1, ramping_at = -1;
  for (int k = 0; k < 200; ++k) {
    bridge.Step(Vec3::Zero(), command);
    const double age = bridge.time_s() - last_state_s;
    const double gain = bridge.watchdog().gain();
    // The force is the command times the gain, the gain linear in time from the trip on.
    EXPECT_NEAR((bridge.applied_force() - gain * command).norm(), 0.0, 1e-15);
    EXPECT_NEAR(gain, std::clamp(1.0 - (age - w.timeout_s) / w.ramp_s, 0.0, 1.0), 1e-9) << age;
    if (ramping_at < 0 && bridge.state() == BridgeState::kRamping) ramping_at = age;
    if (zero_at < 0 && bridge.applied_force().norm() == 0.0) zero_at = age;
    clock.t += T;
  }
  // The ramp begins after the timeout, and the force is zero by timeout + ramp, both seen on the
  // first period at or after the instant (a period late at most; 1e-9 s for the sums of T).
  EXPECT_GT(ramping_at, w.timeout_s - 1e-9);
  EXPECT_LE(ramping_at, w.timeout_s + T + 1e-9);
  EXPECT_GT(zero_at, w.timeout_s);
  EXPECT_LE(zero_at, w.timeout_s + w.ramp_s + T + 1e-9);
  EXPECT_EQ(bridge.state(), BridgeState::kFault);
  // The device was told: its commands say RAMPING, then FAULT with zero force.
  const std::vector<DeviceCommandMessage> commands = device.Commands();
  ASSERT_EQ(commands.size(), 200u);
  EXPECT_EQ(commands.front().operating_state, BridgeState::kEnabled);
  EXPECT_EQ(commands.back().operating_state, BridgeState::kFault);
  EXPECT_EQ(commands.back().force_N, Vec3::Zero());
  EXPECT_EQ(bridge.counters().accepted, 200);
  EXPECT_EQ(bridge.watchdog().trips(), 1);
}

TEST(NetworkMasterDevice, BadConfigurationAndAPortInUseThrow) {
  NetworkDeviceConfig c = Config();
  c.max_position_m = 0;
  EXPECT_THROW(NetworkMasterDevice{c}, std::invalid_argument);
  c = Config();
  c.host = "localhost";  // not a dotted address
  EXPECT_THROW(NetworkMasterDevice{c}, std::invalid_argument);
  NetworkMasterDevice first(Config());
  c = Config();
  c.port = first.port();
  EXPECT_THROW(NetworkMasterDevice{c}, std::system_error);
}

}  // namespace
}  // namespace hapnav::sim
