#include "sim/live/replay_master.h"

#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <cmath>
#include <string_view>

#include "sim/device/message_parser.h"
#include "sim/device/udp_socket.h"

namespace hapnav::sim {
namespace {

constexpr double kT = 1e-3;
constexpr std::size_t kRows = 100;

// Row i at t = (i + 1)·T with the handle at x = i mm, so a state names its row.
RecordedHand Hand() {
  RecordedHand hand;
  for (std::size_t i = 0; i < kRows; ++i) {
    RecordedHandRow r;
    r.t_s = static_cast<double>(i + 1) * kT;
    r.p_DH_m.x() = static_cast<double>(i) * 1e-3;
    r.clutch = i >= 50;
    hand.rows.push_back(r);
  }
  return hand;
}

// A bridge on loopback: the replay's states as they arrive.
class Bridge {
 public:
  Bridge() : socket_("127.0.0.1", 0) {}
  int port() const { return socket_.port(); }
  // The next state (waiting up to 1 s), its row.
  long NextRow(DeviceStateMessage& state) {
    pollfd p{socket_.fd(), POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) return -1;
    std::array<char, kMaxDatagramBytes> buffer{};
    const long n = socket_.Receive(buffer, from_);
    RefusalDetail why;
    if (n < 0 ||
        ParseDeviceState(std::string_view(buffer.data(), static_cast<std::size_t>(n)), state, why) != Refusal::kNone) {
      return -1;
    }
    return std::lround(state.p_DH_m.x() * 1e3);
  }
  void Answer(std::uint64_t seq) {
    DeviceCommandMessage c;
    c.seq = seq;
    c.operating_state = BridgeState::kEnabled;
    std::array<char, kMaxDatagramBytes> buffer{};
    const std::size_t n = EncodeDeviceCommand(c, buffer);
    ASSERT_TRUE(socket_.Send(std::span<const char>(buffer.data(), n), from_));
  }

 private:
  UdpSocket socket_;
  UdpPeer from_;
};

TEST(ReplayMaster, HoldsTheFirstRowUntilAnsweredThenPlaysTheRowsInTimeAndHoldsTheLast) {
  Bridge bridge;
  ReplayMaster replay(Hand(), bridge.port(), kT);
  DeviceStateMessage state;
  // Unanswered, the replay's clock has not started: the first row, whatever the time.
  for (int i = 0; i < 20; ++i) ASSERT_EQ(bridge.NextRow(state), 0);
  bridge.Answer(1);
  // Answered: the rows follow the client's clock. A state sent e s after the client saw the
  // answer carries the last row with t ≤ T + e + T, so its row is at most e/T + 1, and at least
  // the previous state's (never backwards); after the last it holds it, and the clutch is row 50's on.
  long previous = 0;
  double first_t = -1;
  int distinct = 1, held = 0;
  while (held < 20) {
    const long row = bridge.NextRow(state);
    ASSERT_GE(row, previous);
    ASSERT_LT(row, static_cast<long>(kRows));
    if (first_t < 0) first_t = state.t_s - kT;  // the client saw the answer at most one period before
    // A state at client time t_s is at most (t_s − first_t)/T + 1 rows on (+1 for rounding).
    ASSERT_LE(row, std::lround((state.t_s - first_t) / kT) + 2) << state.t_s;
    EXPECT_EQ(state.clutch, row >= 50);
    distinct += row != previous ? 1 : 0;
    held += row == static_cast<long>(kRows) - 1 ? 1 : 0;
    previous = row;
  }
  // One row per period unless the client was late (then rows are skipped, never sent twice on time):
  // at least half of the 100 rows were sent on a machine that lets the client run at all.
  EXPECT_GE(distinct, 50);
  EXPECT_EQ(replay.row(), kRows - 1);
}

}  // namespace
}  // namespace hapnav::sim
