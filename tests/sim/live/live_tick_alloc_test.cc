// One tick of the live loop allocates nothing once warmed up (docs/design.md §10): the network
// device's Step, the teleoperation link, the slave half (IK, PD, Bullet) and all eight force models
// of the bundled scenario, with the tool brought down onto the facial nerve by a device on
// loopback — contact onsets, the watchdog's trip and ramp included — and the hand-over of the
// support model's satellites every kSatellitesEveryTicks ticks, the window's side taking them
// (TakeSatellites), the support switched among the models while it runs, new sets of models
// (another aura, stiffness, layout and margin) taken over, and the device profile, the channels'
// latency and the passivity controller switched.
//
// Bullet's btAlignedAlloc is routed through operator new so that the count covers it too (as in
// tests/sim/scenario/slave_tick_alloc_test.cc). Own executable: the counter replaces the global
// operator new (tests/CMakeLists.txt).

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <LinearMath/btAlignedAllocator.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "sim/live/live_session.h"
#include "sim/scenario/scenario.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::sim {
namespace {

void* BulletAlloc(std::size_t size) { return ::operator new(size); }
void BulletFree(void* p) { ::operator delete(p); }
const bool kBulletHooked = (btAlignedAllocSetCustom(&BulletAlloc, &BulletFree), true);

using haptics::Vec3;

TEST(LiveTickAllocations, ATickAllocatesNothing) {
  ASSERT_TRUE(kBulletHooked);
  const Scenario s = LoadScenario(std::string(HAPNAV_SOURCE_DIR) + "/scenarios/facial_nerve_head_on.yaml");
  LiveConfig config;
  config.device.port = 0;
  config.link.mapping.motion_scale = 0.2;
  LiveSession session(s, config);
  UdpSocket device("127.0.0.1", 0);
  const UdpPeer bridge = UdpSocket::Peer("127.0.0.1", session.port());
  // The handle from D's origin down to the scenario's last waypoint (1:5) in 1.35 s, then held for
  // 0.2 s; then silent for 0.2 s (the watchdog trips and ramps the force to zero).
  const Vec3 end_D = session.DevicePointFor(s.trajectory.points_W.back());
  constexpr int kMoving = 1350, kHeld = 200, kSilent = 200, kWarmUp = 20;
  std::vector<std::string> states;
  for (int k = 0; k < kMoving + kHeld; ++k) {
    DeviceStateMessage m;
    m.seq = static_cast<std::uint64_t>(k + 1);
    m.p_DH_m = end_D * std::min(1.0, static_cast<double>(k) / kMoving);
    std::array<char, kMaxDatagramBytes> buffer{};
    states.emplace_back(buffer.data(), EncodeDeviceState(m, buffer));
  }
  LiveTick tick = session.MakeTick();
  LiveSatellites shown = session.MakeSatellites();
  long handed_over = 0, in_contact = 0;
  std::array<char, 2048> sink{};
  double max_force = 0.0;
  long contacts_ticks = 0;
  const auto step = [&](int k) {
    if (k < kMoving + kHeld) {
      const std::string& d = states[static_cast<std::size_t>(k)];
      device.Send(std::span<const char>(d.data(), d.size()), bridge);
      pollfd p{session.device().socket_fd(), POLLIN, 0};
      ::poll(&p, 1, 1000);
    } else {
      ::usleep(1000);  // the watchdog runs on the wall clock: let silence last
    }
    session.Tick(k + 1, 0.0, 0.0, tick);
    UdpPeer from;
    while (device.Receive(sink, from) >= 0) {
    }
    max_force = std::max(max_force, tick.device.sent_force_N.norm());
    // The window's side, here on the same thread: the newest satellites, and every 300 ticks the
    // next support model (all eight in turn: satellite layouts, point shells and none).
    if (session.TakeSatellites(shown)) {
      ++handed_over;
      for (std::size_t j = 0; j < shown.count; ++j) in_contact += shown.penetration_m[j] > 0 ? 1 : 0;
    }
    if ((k + 1) % 300 == 0) session.RequestSupport(static_cast<std::size_t>((k + 1) / 300) % session.models().size());
    contacts_ticks += tick.results[0].contacts > 0 ? 1 : 0;
  };
  for (int k = 0; k < kWarmUp; ++k) step(k);
  // Every 250 ticks, outside the counted ticks, the window's thread asks for the models rebuilt
  // with another aura, stiffness, layout and margin (and frees the set given up before), another
  // device profile, another latency (up to 20 ms, in the rings sized at the start) and the
  // passivity controller switched: the tick that takes them swaps a pointer and sets numbers,
  // allocating and freeing nothing.
  constexpr haptics::LayoutKind kLayouts[] = {haptics::LayoutKind::kTip, haptics::LayoutKind::kFibonacci,
                                              haptics::LayoutKind::kRings, haptics::LayoutKind::kCube26};
  long allocations = 0;
  int rebuilt = 0;
  std::vector<std::string> profiles_taken;
  for (int k = kWarmUp; k < kMoving + kHeld + kSilent;) {
    {
      test::CountAllocations counter;
      for (const int end = std::min(k + 250, kMoving + kHeld + kSilent); k < end; ++k) step(k);
      allocations += counter.count();
    }
    ++rebuilt;
    LiveModelParameters p;
    p.aura_m = 0.002 + 0.0005 * (rebuilt % 2);
    p.stiffness_N_per_m = 350.0 + 100.0 * rebuilt;
    p.layout = kLayouts[rebuilt % 4];
    p.margin_m = 0.0001 * (rebuilt % 3);
    session.RequestModelParameters(p);
    // A profile refused (the force beyond the smaller bound) is said, not taken: either is a path.
    if (session.RequestProfile(rebuilt % 2 ? "desktop" : "touch").empty())
      profiles_taken.push_back(session.profile().name);
    EXPECT_TRUE(session.RequestLatency(0.01 * (rebuilt % 3)));
    session.RequestPassivity(rebuilt % 2 == 1);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(rebuilt, 6);
  EXPECT_FALSE(profiles_taken.empty());
  EXPECT_EQ(tick.model_generation, rebuilt - 1);  // the last one asked for comes after the last tick
  // One hand-over per kSatellitesEveryTicks ticks, each taken before the next.
  EXPECT_EQ(handed_over, (kMoving + kHeld + kSilent) / LiveSession::kSatellitesEveryTicks);
  EXPECT_GT(in_contact, 0);
  // The paths were taken: the tool touched the nerve, a force was sent, the watchdog ramped it off.
  EXPECT_GT(contacts_ticks, 0);
  EXPECT_GT(max_force, 0.1);
  EXPECT_EQ(tick.device.state, BridgeState::kFault);
  EXPECT_EQ(tick.device.sent_force_N.norm(), 0.0);
}

}  // namespace
}  // namespace hapnav::sim
