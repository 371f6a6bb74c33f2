// NetworkMasterDevice::Step allocates nothing (docs/design.md §10): over loopback, with valid
// states, every kind of refused datagram, commands beyond the profile and non-finite ones, the
// watchdog's trip, ramp and fault, a foreign sender and a takeover. The datagrams are built before
// counting; sending them (sendto) and waiting for them (poll) allocate nothing either. The counter
// replaces the global operator new, so this builds into its own executable (tests/CMakeLists.txt).

#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/device/network_master_device.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

class ManualClock final : public MonotonicClock {
 public:
  double now_s() const noexcept override { return t; }
  double t = 0.0;
};

std::string State(std::uint64_t seq, const Vec3& p) {
  DeviceStateMessage m;
  m.seq = seq;
  m.p_DH_m = p;
  std::array<char, kMaxDatagramBytes> buffer{};
  return std::string(buffer.data(), EncodeDeviceState(m, buffer));
}

TEST(NetworkDeviceAllocations, TheCounterSeesAnAllocation) {
  // Guards the zero below against a counter that sees nothing.
  long seen = 0;
  {
    test::CountAllocations counter;
    std::vector<std::string> v(3, std::string(100, 'x'));
    EXPECT_EQ(v.back().size(), 100u);
    seen = counter.count();
  }
  EXPECT_GE(seen, 4);
}

TEST(NetworkDeviceAllocations, StepAllocatesNothingOnAnyPath) {
  ManualClock clock;
  NetworkDeviceConfig config;
  config.port = 0;
  NetworkMasterDevice bridge(config, &clock);
  UdpSocket device("127.0.0.1", 0), intruder("127.0.0.1", 0);
  const UdpPeer to = UdpSocket::Peer("127.0.0.1", bridge.port());
  constexpr int kTicks = 3000;
  std::vector<std::string> states;
  for (int k = 0; k < kTicks; ++k)
    states.push_back(State(static_cast<std::uint64_t>(k + 1), Vec3(0.001 * (k % 7), 0, 0)));
  const std::string good = states[0];
  const std::vector<std::string> bad = {"garbage",
                                        std::string(3000, 'x'),
                                        good.substr(0, 40),
                                        good + "}",
                                        std::string(good).replace(good.find("\"t\""), 3, "\"T\""),
                                        State(1, Vec3(50, 0, 0)),
                                        std::string(good).replace(good.find("[0,0,0,1]"), 9, "[0,0,0,3]"),
                                        std::string(good).replace(good.find("\"seq\":1"), 7, "\"seq\":NaN"),
                                        good /* seq 1 again: stale */};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<char, 2048> sink{};
  const auto send = [&](UdpSocket& from, const std::string& bytes) {
    from.Send(std::span<const char>(bytes.data(), bytes.size()), to);
    pollfd p{bridge.socket_fd(), POLLIN, 0};
    ::poll(&p, 1, 1000);
  };
  const auto drain = [&](UdpSocket& s) {
    UdpPeer from;
    while (s.Receive(sink, from) >= 0) {
    }
  };
  // Warm up: the first Step reads the clock's static instance path and the first datagrams.
  send(device, states[0]);
  bridge.Step(Vec3::Zero(), Vec3(0, 0, 1));
  std::int64_t trips_before = bridge.watchdog().trips();
  long allocations = 0;
  {
    test::CountAllocations counter;
    for (int k = 1; k < kTicks; ++k) {
      clock.t += 1e-3;
      const bool silent = (k / 500) % 2 == 1;  // 0.5 s on, 0.5 s off: trips, ramps and faults
      if (!silent) send(device, states[static_cast<std::size_t>(k)]);
      if (k % 5 == 0) send(device, bad[static_cast<std::size_t>(k / 5) % bad.size()]);
      if (k % 97 == 0) send(intruder, states[static_cast<std::size_t>(k)]);
      const Vec3 command = k % 11 == 0 ? Vec3(nan, 0, 0) : Vec3(0, 0, 0.01 * (k % 500));  // up to 5 N > 3.3 N
      bridge.Step(Vec3::Zero(), command);
      drain(device);
      drain(intruder);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  // Every path was taken.
  const BridgeCounters& c = bridge.counters();
  EXPECT_GT(c.accepted, 1000);
  for (Refusal r : {Refusal::kSyntax, Refusal::kOversize, Refusal::kUnknownField, Refusal::kOutOfRange,
                    Refusal::kBadQuaternion, Refusal::kNonFinite, Refusal::kStaleSequence, Refusal::kForeignSender}) {
    EXPECT_GT(c.refused[static_cast<std::size_t>(r)], 0) << ToString(r);
  }
  EXPECT_GT(c.saturated_commands, 0);
  EXPECT_GT(c.non_finite_commands, 0);
  EXPECT_GT(bridge.watchdog().trips() - trips_before, 1);
  EXPECT_GT(c.sent, 1000);
}

}  // namespace
}  // namespace hapnav::sim
