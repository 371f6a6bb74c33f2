#include "sim/live/live_session.h"

#include <gtest/gtest.h>
#include <poll.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

Scenario Bundled() { return LoadScenario(std::string(HAPNAV_SOURCE_DIR) + "/scenarios/facial_nerve_head_on.yaml"); }

LiveConfig Config() {
  LiveConfig c;
  c.device.port = 0;
  c.device.watchdog.enable_ramp_s = 0.0;
  c.link.mapping.motion_scale = 0.2;  // the study's 1:5
  return c;
}

// A device on loopback that sends one state per call, waiting until the bridge's socket has it.
class Device {
 public:
  explicit Device(const LiveSession& session)
      : session_(session), socket_("127.0.0.1", 0), bridge_(UdpSocket::Peer("127.0.0.1", session.port())) {}
  void Send(const Vec3& p_D, bool clutch = false) {
    DeviceStateMessage m;
    m.seq = ++seq_;
    m.p_DH_m = p_D;
    m.clutch = clutch;
    std::array<char, kMaxDatagramBytes> buffer{};
    const std::size_t n = EncodeDeviceState(m, buffer);
    ASSERT_TRUE(socket_.Send(std::span<const char>(buffer.data(), n), bridge_));
    pollfd p{session_.device().socket_fd(), POLLIN, 0};
    ASSERT_EQ(::poll(&p, 1, 1000), 1);
  }

 private:
  const LiveSession& session_;
  UdpSocket socket_;
  UdpPeer bridge_;
  std::uint64_t seq_ = 0;
};

TEST(LiveSession, TheHandlesMotionReachesTheSlaveThroughTheStudysMapping) {
  const Scenario s = Bundled();
  LiveSession session(s, Config());
  Device device(session);
  LiveTick tick = session.MakeTick();
  std::int64_t k = 0;
  // Before any state the target is the start (D's origin maps to the first trajectory point).
  session.Tick(++k, 0, 0, tick);
  EXPECT_LT((tick.record.target_W - session.start_tip_W()).norm(), 1e-12);
  EXPECT_EQ(tick.device.state, BridgeState::kDisabled);
  // The handle 10 mm along −z_D: at 1:5 with R_WD = I the target is 2 mm below the start. The
  // mapping is a handful of roundings of millimetre numbers: 1e-12 m.
  const Vec3 d(0.0, 0.0, -0.01);
  for (int i = 0; i < 5; ++i) {
    device.Send(d);
    session.Tick(++k, 0, 0, tick);
  }
  EXPECT_LT((tick.record.target_W - (session.start_tip_W() + 0.2 * d)).norm(), 1e-12);
  EXPECT_EQ(tick.device.p_DH_m, d);
  EXPECT_EQ(session.DevicePointFor(session.start_tip_W() + 0.2 * d), d);
  // Clutch pressed: the handle moves on, the target holds, the force sent is zero.
  for (int i = 0; i < 5; ++i) {
    device.Send(d + Vec3(0.02, 0, 0), true);
    session.Tick(++k, 0, 0, tick);
  }
  EXPECT_LT((tick.record.target_W - (session.start_tip_W() + 0.2 * d)).norm(), 1e-12);
  EXPECT_TRUE(tick.device.clutch);
  EXPECT_EQ(tick.device.sent_force_N, Vec3::Zero());
  // Released: the target continues from where it was held (no jump), then follows the handle.
  device.Send(d + Vec3(0.02, 0, 0), false);
  session.Tick(++k, 0, 0, tick);
  EXPECT_LT((tick.record.target_W - (session.start_tip_W() + 0.2 * d)).norm(), 1e-12);
  device.Send(d + Vec3(0.025, 0, 0), false);
  session.Tick(++k, 0, 0, tick);
  EXPECT_LT((tick.record.target_W - (session.start_tip_W() + 0.2 * d + Vec3(0.001, 0, 0))).norm(), 1e-12);
}

// Counts the records the recording thread gets, and checks their order.
class CountingSink final : public LiveTickSink {
 public:
  void Begin(const RunOutput& run) override { models = run.models.size(); }
  void Tick(const LiveTick& tick) override {
    in_order = in_order && tick.record.t_s > last_t;
    last_t = tick.record.t_s;
    ++ticks;
  }
  void Timing(const LoopTimingSummary& so_far) override {
    ++timings;
    timed_ticks = so_far.ticks;
  }
  std::size_t models = 0;
  int timings = 0;
  std::int64_t timed_ticks = 0;
  std::int64_t ticks = 0;
  double last_t = 0.0;
  bool in_order = true;
};

TEST(LiveSession, RunHandsEveryTickToTheRecordingThreadInOrder) {
  const Scenario s = Bundled();
  LiveConfig config = Config();
  config.duration_s = 0.3;
  LiveSession session(s, config);
  CountingSink sink;
  const LiveResult r = session.Run(&sink, [] { return false; });
  // 0.3 s at 1 kHz: 300 ticks, each recorded (none dropped: the ring holds 8 s), in order.
  EXPECT_EQ(sink.models, 8u);
  EXPECT_EQ(r.timing.ticks, 300);
  EXPECT_EQ(sink.ticks + r.dropped_records, 300);
  EXPECT_EQ(r.dropped_records, 0);
  EXPECT_TRUE(sink.in_order);
  EXPECT_EQ(r.run.tick_count, sink.ticks);
  EXPECT_NEAR(sink.last_t, 0.3, 1e-9);
  // The timing so far after ticks 100, 200 and 300 (the 4-slot hand-over is drained every 2 ms).
  EXPECT_EQ(sink.timings, 3);
  EXPECT_EQ(sink.timed_ticks, 300);
  // The wall time, from the first tick's start to the last's end, is at least the last deadline,
  // 299 periods after the first, less the first tick's lateness — below kResyncPeriods periods,
  // or the schedule restarts from that start (a loaded machine makes it tens of µs).
  EXPECT_GE(r.timing.wall_s, (299 - LoopTiming::kResyncPeriods) * 1e-3);
  EXPECT_GT(r.timing.period_p50_s, 0.0);
  EXPECT_EQ(r.final_state, BridgeState::kDisabled);  // no device spoke
  EXPECT_EQ(r.device.sent, 0);
  EXPECT_THROW(session.Run(&sink, [] { return false; }), std::logic_error);
}

TEST(LiveSession, AWindowsTogglesAndSupportSwitchReachTheNextTick) {
  const Scenario s = Bundled();  // four nerves and the vessel's fields, all marked
  LiveSession session(s, Config());
  LiveTick tick = session.MakeTick();
  ASSERT_GE(session.field_count(), 1);
  EXPECT_TRUE(session.IsMarked(0));
  EXPECT_TRUE(session.RequestToggle(0));
  EXPECT_TRUE(session.IsMarked(0));  // asked, not yet done: the loop toggles
  session.Tick(1, 0, 0, tick);
  EXPECT_FALSE(session.IsMarked(0));
  EXPECT_FALSE(session.RequestToggle(-1));
  EXPECT_FALSE(session.RequestToggle(session.field_count()));
  EXPECT_FALSE(session.IsMarked(session.field_count()));
  // The support model switches at the next tick; an index past the models is refused.
  ASSERT_GE(session.models().size(), 2u);
  EXPECT_TRUE(session.RequestSupport(1));
  EXPECT_EQ(session.support(), session.models()[0]);
  session.Tick(2, 0, 0, tick);
  EXPECT_EQ(session.support(), session.models()[1]);
  EXPECT_FALSE(session.RequestSupport(session.models().size()));
  // 64 toggles wait at most; the 65th is refused until a tick takes them (an even count: as before).
  for (int i = 0; i < 64; ++i) EXPECT_TRUE(session.RequestToggle(0)) << i;
  EXPECT_FALSE(session.RequestToggle(0));
  session.Tick(3, 0, 0, tick);
  EXPECT_FALSE(session.IsMarked(0));
  EXPECT_TRUE(session.RequestToggle(0));
}

TEST(LiveSession, HandsTheSupportModelsSatellitesOverEveryTenTicksWithoutWaiting) {
  const Scenario s = Bundled();  // cube26, aura 2 mm; the surface models' point shells; continuous_aura
  LiveSession session(s, Config());
  Device device(session);
  LiveTick tick = session.MakeTick();
  LiveSatellites shown = session.MakeSatellites();
  const std::size_t capacity = shown.p_W.size();
  EXPECT_GE(capacity, 26u);
  EXPECT_LE(capacity, LiveSession::kMaxShownSatellites);
  EXPECT_FALSE(session.TakeSatellites(shown));
  std::int64_t k = 0;
  for (; k < 9; ++k) session.Tick(k + 1, 0, 0, tick);
  EXPECT_FALSE(session.TakeSatellites(shown));  // ticks 1–9: none yet
  session.Tick(++k, 0, 0, tick);
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_EQ(shown.tick, 10);
  EXPECT_EQ(shown.t_s, tick.record.t_s);
  EXPECT_EQ(shown.model, 0u);  // max_normal: the 26 satellites of cube26, every one
  EXPECT_EQ(shown.count, 26u);
  EXPECT_EQ(shown.stride, 1u);
  EXPECT_EQ(shown.full_m, 0.002);
  // At the start, 6.25 mm above the nerve with a 2 mm aura: nothing in contact, and every
  // satellite on the aura profile about the tool, within its length + radius + aura of the tip.
  const double reach = s.tool.length_m + s.tool.radius_m + 0.002;
  for (std::size_t j = 0; j < shown.count; ++j) {
    EXPECT_EQ(shown.penetration_m[j], 0.0);
    EXPECT_LE((shown.p_W[j] - tick.record.tip_W).norm(), reach + 1e-12);
  }
  // Five hand-overs not taken: the newest replaced the others (ticks 20 to 60).
  for (int i = 0; i < 50; ++i) session.Tick(++k, 0, 0, tick);
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_EQ(shown.tick, 60);
  EXPECT_FALSE(session.TakeSatellites(shown));
  // The handle brought to the scenario's last waypoint (0.5 mm into the facial nerve) over 0.6 s
  // and held 0.2 s: the satellites below the tool are within the aura of the nerve.
  const Vec3 end_D = session.DevicePointFor(s.trajectory.points_W.back());
  for (int i = 0; i <= 800; ++i) {
    device.Send(end_D * std::min(1.0, i / 600.0));
    session.Tick(++k, 0, 0, tick);
  }
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_EQ(shown.tick, k / 10 * 10);  // the newest
  double deepest = 0.0;
  for (std::size_t j = 0; j < shown.count; ++j) deepest = std::max(deepest, shown.penetration_m[j]);
  EXPECT_GT(deepest, 0.0);
  EXPECT_GT(tick.results[0].contacts, 0);
  // Another support model's satellites from the next hand-over: none for continuous_aura; for a
  // point shell every stride-th, within the capacity, drawn red at kShellFullPenetration_m.
  const auto index = [&](haptics::ForceModelKind kind) {
    return static_cast<std::size_t>(std::find(session.models().begin(), session.models().end(), kind) -
                                    session.models().begin());
  };
  ASSERT_TRUE(session.RequestSupport(index(haptics::ForceModelKind::kContinuousAura)));
  for (int i = 0; i < 10; ++i) session.Tick(++k, 0, 0, tick);
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_EQ(shown.model, index(haptics::ForceModelKind::kContinuousAura));
  EXPECT_EQ(shown.count, 0u);
  ASSERT_TRUE(session.RequestSupport(index(haptics::ForceModelKind::kSurfaceSum)));
  for (int i = 0; i < 10; ++i) session.Tick(++k, 0, 0, tick);
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_GT(shown.count, 26u);
  EXPECT_LE(shown.count, capacity);
  EXPECT_LE((shown.count - 1) * shown.stride, capacity * shown.stride);
  EXPECT_EQ(shown.full_m, LiveSession::kShellFullPenetration_m);
}

TEST(LiveSession, NewAuraAndStiffnessReachTheNextTickThroughASwap) {
  const Scenario s = Bundled();  // aura 2 mm, linear 350 N/m
  LiveSession session(s, Config());
  Device device(session);
  LiveTick tick = session.MakeTick();
  LiveSatellites shown = session.MakeSatellites();
  EXPECT_EQ(session.aura_m(), 0.002);
  EXPECT_EQ(session.stiffness_N_per_m(), 350.0);
  // The tool onto the facial nerve (the scenario's last waypoint) and held until the arm is still.
  const Vec3 end_D = session.DevicePointFor(s.trajectory.points_W.back());
  std::int64_t k = 0;
  for (int i = 0; i <= 1200; ++i) {
    device.Send(end_D * std::min(1.0, i / 600.0));
    session.Tick(++k, 0, 0, tick);
  }
  EXPECT_EQ(tick.model_generation, 0);
  const Vec3 tip1 = tick.record.tip_W;
  const haptics::Mat3 R1 = tick.record.R_WT;
  const double F1 = tick.results[0].force_W.norm();  // max_normal: max_i k·x_i
  ASSERT_GT(F1, 0.05);
  // Twice the stiffness, the same aura: asked, not yet taken; taken at the next tick.
  session.RequestModelParameters(0.002, 700.0);
  EXPECT_EQ(session.stiffness_N_per_m(), 350.0);
  session.Tick(++k, 0, 0, tick);
  EXPECT_EQ(tick.model_generation, 1);
  EXPECT_EQ(session.stiffness_N_per_m(), 700.0);
  // F = max_i k·x_i with x_i = m − φ(p_i) (φ L-Lipschitz): the satellites moved by at most
  // d = |Δtip| + ‖ΔR‖·reach, so |F2 − 2·F1| ≤ k₂·L·d (plus rounding).
  const double d =
      (tick.record.tip_W - tip1).norm() + (tick.record.R_WT - R1).norm() * (s.tool.length_m + s.tool.radius_m + 0.002);
  const double L = session.world().field.lipschitz_bound();
  EXPECT_NEAR(tick.results[0].force_W.norm(), 2 * F1, 700.0 * L * d + 1e-9) << d;
  // A larger aura: the satellites stand farther off (drawn red at the new δ), the force grows.
  const double F2 = tick.results[0].force_W.norm();
  session.RequestModelParameters(0.003, 700.0);
  session.Tick(++k, 0, 0, tick);
  EXPECT_EQ(tick.model_generation, 2);
  EXPECT_EQ(session.aura_m(), 0.003);
  EXPECT_GT(tick.results[0].force_W.norm(), F2);
  for (int i = 0; i < 10; ++i) session.Tick(++k, 0, 0, tick);
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_EQ(shown.full_m, 0.003);
  // Two asked before a tick: the newer wins (the older freed by the asking thread).
  session.RequestModelParameters(0.001, 100.0);
  session.RequestModelParameters(0.0025, 200.0);
  session.Tick(++k, 0, 0, tick);
  EXPECT_EQ(session.aura_m(), 0.0025);
  EXPECT_EQ(session.stiffness_N_per_m(), 200.0);
  EXPECT_EQ(tick.model_generation, 4);
  // Bad values are refused, naming them; nothing changes.
  EXPECT_THROW(session.RequestModelParameters(0.0, 350.0), std::invalid_argument);
  EXPECT_THROW(session.RequestModelParameters(0.002, -1.0), std::invalid_argument);
  EXPECT_THROW(session.RequestModelParameters(std::nan(""), 350.0), std::invalid_argument);
  EXPECT_THROW(session.RequestModelParameters(0.002, LiveSession::kMaxStiffness_N_per_m * 2), std::invalid_argument);
  session.Tick(++k, 0, 0, tick);
  EXPECT_EQ(tick.model_generation, 4);
}

TEST(LiveSession, NewLayoutAndMarginReachTheNextTickThroughTheSwap) {
  const Scenario s = Bundled();  // cube26, aura 2 mm, margin 0, linear 350 N/m
  LiveSession session(s, Config());
  Device device(session);
  LiveTick tick = session.MakeTick();
  LiveSatellites shown = session.MakeSatellites();
  const LiveModelParameters start = session.model_parameters();
  EXPECT_EQ(start.layout, haptics::LayoutKind::kCube26);
  EXPECT_EQ(start.margin_m, 0.0);
  EXPECT_EQ(start.aura_m, 0.002);
  // The tool onto the facial nerve and held until the arm is still.
  const Vec3 end_D = session.DevicePointFor(s.trajectory.points_W.back());
  std::int64_t k = 0;
  for (int i = 0; i <= 1200; ++i) {
    device.Send(end_D * std::min(1.0, i / 600.0));
    session.Tick(++k, 0, 0, tick);
  }
  const Vec3 tip1 = tick.record.tip_W;
  const haptics::Mat3 R1 = tick.record.R_WT;
  const double F1 = tick.results[0].force_W.norm();  // max_normal: max_i k·x_i, x_i = m − φ(p_i)
  ASSERT_GT(F1, 0.05);
  // A margin of 0.2 mm: every x_i grows by it, so the largest does, |F| by k·Δm — less what the
  // satellites moved in the tick, d = |Δtip| + ‖ΔR‖·reach, at most k·L·d (φ L-Lipschitz).
  LiveModelParameters p = start;
  p.margin_m = 0.0002;
  session.RequestModelParameters(p);
  EXPECT_EQ(session.model_parameters().margin_m, 0.0);  // asked, not yet taken
  device.Send(end_D);
  session.Tick(++k, 0, 0, tick);
  EXPECT_EQ(tick.model_generation, 1);
  EXPECT_EQ(session.model_parameters().margin_m, 0.0002);
  const double d =
      (tick.record.tip_W - tip1).norm() + (tick.record.R_WT - R1).norm() * (s.tool.length_m + s.tool.radius_m + 0.002);
  const double L = session.world().field.lipschitz_bound();
  EXPECT_NEAR(tick.results[0].force_W.norm(), F1 + 350.0 * 0.0002, 350.0 * L * d + 1e-9) << d;
  // The tip layout: one satellite from the next tick on, handed over as one (max_normal's).
  p.layout = haptics::LayoutKind::kTip;
  session.RequestModelParameters(p);
  for (int i = 0; i < 10; ++i) {
    device.Send(end_D);
    session.Tick(++k, 0, 0, tick);
  }
  EXPECT_EQ(session.model_parameters().layout, haptics::LayoutKind::kTip);
  EXPECT_EQ(tick.model_generation, 2);
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_EQ(shown.model, 0u);
  EXPECT_EQ(shown.count, 1u);
  EXPECT_EQ(shown.stride, 1u);
  // Back to cube26: its 26 again, within the capacity sized at the start for every layout.
  p.layout = haptics::LayoutKind::kCube26;
  session.RequestModelParameters(p);
  for (int i = 0; i < 10; ++i) {
    device.Send(end_D);
    session.Tick(++k, 0, 0, tick);
  }
  ASSERT_TRUE(session.TakeSatellites(shown));
  EXPECT_EQ(shown.count, 26u);
  // The two-value form keeps the layout and margin of the last tick's models.
  session.RequestModelParameters(0.003, 350.0);
  session.Tick(++k, 0, 0, tick);
  EXPECT_EQ(session.model_parameters().margin_m, 0.0002);
  EXPECT_EQ(session.model_parameters().aura_m, 0.003);
  // Bad margins are refused, naming them.
  for (const double bad : {-1e-4, LiveSession::kMaxMargin_m * 1.5, std::nan("")}) {
    p.margin_m = bad;
    try {
      session.RequestModelParameters(p);
      ADD_FAILURE() << "no throw for margin " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("margin"), std::string::npos) << e.what();
    }
  }
}

// The largest change of the force sent from one tick to the next over `ticks` ticks with the
// handle at `p_D`, and checks that every force sent is finite and within the tick's bound.
double HoldAndWatch(LiveSession& session, Device& device, LiveTick& tick, std::int64_t& k, const Vec3& p_D, int ticks) {
  double largest = 0.0;
  Vec3 before = tick.device.sent_force_N;
  for (int i = 0; i < ticks; ++i) {
    device.Send(p_D);
    session.Tick(++k, 0, 0, tick);
    const Vec3 F = tick.device.sent_force_N;
    EXPECT_TRUE(F.allFinite()) << k;
    EXPECT_LE(F.norm(), tick.device.max_force_N * (1 + 1e-12)) << k;
    largest = std::max(largest, (F - before).norm());
    before = F;
  }
  return largest;
}

TEST(LiveSession, ProfileLatencyAndPassivityReachTheLoopWithoutAJump) {
  const Scenario s = Bundled();
  LiveSession session(s, Config());  // touch, ideal channels, the passivity controller off
  Device device(session);
  LiveTick tick = session.MakeTick();
  EXPECT_EQ(session.profile().name, "touch");
  EXPECT_FALSE(session.passivity());
  EXPECT_EQ(session.latency_s(), 0.0);
  EXPECT_NEAR(session.max_latency_s(), LiveConfig{}.max_latency_s, 1e-12);
  // Unbounded in the config: the passivity controller's damping is bounded by the profile's.
  EXPECT_EQ(session.config().link.passivity.max_damping_N_s_per_m,
            haptics::FindDeviceProfile("touch").max_damping_N_s_per_m);
  // The tool onto the nerve, held: a force within every profile's max force.
  const Vec3 end_D = session.DevicePointFor(s.trajectory.points_W.back());
  std::int64_t k = 0;
  for (int i = 0; i <= 1200; ++i) {
    device.Send(end_D * std::min(1.0, i / 600.0));
    session.Tick(++k, 0, 0, tick);
  }
  ASSERT_GT(tick.device.sent_force_N.norm(), 0.05);
  ASSERT_LT(tick.device.sent_force_N.norm(), 3.3);
  // Δ0: the largest change of the force sent a tick with the hand held, what the slave and its
  // models do on their own. Each switch below must add nothing to it, so every tick across a
  // switch changes by at most Δ0 — 2·Δ0 while the latency goes down, two ticks of the force
  // stream a tick (TeleopChannel::SetLatency) — plus 1e-9 N of rounding.
  const double delta0 = HoldAndWatch(session, device, tick, k, end_D, 100);
  constexpr double kRounding = 1e-9;

  // Another profile: its max force the bound from the next tick on; the command within both
  // bounds, the clamp leaves it as it is.
  const std::size_t desktop =
      static_cast<std::size_t>(&haptics::FindDeviceProfile("desktop") - haptics::DeviceProfiles().data());
  EXPECT_EQ(session.RequestProfile("desktop"), "");
  EXPECT_EQ(session.profile().name, "touch");
  EXPECT_LE(HoldAndWatch(session, device, tick, k, end_D, 1), delta0 + kRounding);
  EXPECT_EQ(session.profile().name, "desktop");
  EXPECT_EQ(tick.device.max_force_N, 7.9);
  EXPECT_EQ(tick.device.profile, static_cast<int>(desktop));
  EXPECT_THROW(session.RequestProfile("phantom"), std::invalid_argument);

  // The latency up to 20 ms: a tick per tick, the slave and the force held meanwhile.
  EXPECT_FALSE(session.RequestLatency(session.max_latency_s() + 0.001));
  EXPECT_FALSE(session.RequestLatency(-0.001));
  EXPECT_FALSE(session.RequestLatency(std::nan("")));
  ASSERT_TRUE(session.RequestLatency(0.02));
  EXPECT_LE(HoldAndWatch(session, device, tick, k, end_D, 1), delta0 + kRounding);
  EXPECT_EQ(tick.device.latency_target_ticks, 20);
  EXPECT_EQ(session.latency_s(), 0.02);
  EXPECT_LE(HoldAndWatch(session, device, tick, k, end_D, 60), delta0 + kRounding);
  EXPECT_EQ(tick.device.latency_ticks, 20);
  // The delay: a handle moved 1 mm along x_D moves the target 0.2 mm (1:5, R_WD = I), 20 ticks on.
  const Vec3 held = tick.record.target_W;
  const Vec3 moved_D = end_D + Vec3(0.001, 0, 0);
  for (int i = 0; i < 20; ++i) {
    device.Send(moved_D);
    session.Tick(++k, 0, 0, tick);
    EXPECT_EQ(tick.record.target_W, held) << i;
  }
  device.Send(moved_D);
  session.Tick(++k, 0, 0, tick);
  EXPECT_LT((tick.record.target_W - (held + Vec3(0.0002, 0, 0))).norm(), 1e-12);
  HoldAndWatch(session, device, tick, k, moved_D, 400);  // settled again
  // Down to none with the handle moving at 10 µm a tick: the target moves at most two ticks of
  // the handle's stream a tick, 2 · 0.2 · 10 µm, where dropping the delay at once would jump it
  // 20 ticks of the stream.
  ASSERT_TRUE(session.RequestLatency(0.0));
  Vec3 target = tick.record.target_W;
  for (int i = 1; i <= 50; ++i) {  // 20 to 0 a tick every other tick: 40 ticks
    device.Send(moved_D + Vec3(0, 1e-5 * i, 0));
    session.Tick(++k, 0, 0, tick);
    EXPECT_LE((tick.record.target_W - target).norm(), 2 * 0.2 * 1e-5 + 1e-12) << i;
    EXPECT_LE(tick.device.sent_force_N.norm(), tick.device.max_force_N);
    target = tick.record.target_W;
  }
  EXPECT_EQ(tick.device.latency_ticks, 0);
  const Vec3 last_D = moved_D + Vec3(0, 5e-4, 0);
  HoldAndWatch(session, device, tick, k, last_D, 400);
  const double delta2 = HoldAndWatch(session, device, tick, k, last_D, 100);

  // The passivity controller on: ramped in over kPassivityRampTicks. The handle is still (v = 0,
  // below its least speed): it never damps, the force goes on as it was.
  session.RequestPassivity(true);
  EXPECT_LE(HoldAndWatch(session, device, tick, k, last_D, 1), delta2 + kRounding);
  EXPECT_TRUE(session.passivity());
  EXPECT_TRUE(tick.device.passivity);
  EXPECT_NEAR(tick.device.passivity_weight, 1.0 / LiveSession::kPassivityRampTicks, 1e-12);
  EXPECT_LE(HoldAndWatch(session, device, tick, k, last_D, LiveSession::kPassivityRampTicks), delta2 + kRounding);
  EXPECT_EQ(tick.device.passivity_weight, 1.0);
  EXPECT_EQ(tick.device.passivity_alpha, 0.0);
  session.RequestPassivity(false);
  EXPECT_LE(HoldAndWatch(session, device, tick, k, last_D, LiveSession::kPassivityRampTicks + 1), delta2 + kRounding);
  EXPECT_FALSE(session.passivity());
  EXPECT_EQ(tick.device.passivity_weight, 0.0);

  // A command beyond touch's 3.3 N (100 times the force): back to touch would cut the force sent
  // at once, so it is refused with the reason; the force stays within desktop's bound.
  ASSERT_TRUE(session.RequestScales(0.2, 100.0));
  HoldAndWatch(session, device, tick, k, last_D, 5);
  ASSERT_GT(tick.device.sent_force_N.norm(), 3.3);
  const std::string why = session.RequestProfile("touch");
  EXPECT_NE(why.find("ease off"), std::string::npos) << why;
  HoldAndWatch(session, device, tick, k, last_D, 2);
  EXPECT_EQ(session.profile().name, "desktop");
  // Eased off: taken.
  ASSERT_TRUE(session.RequestScales(0.2, 1.0));
  HoldAndWatch(session, device, tick, k, last_D, 5);
  EXPECT_EQ(session.RequestProfile("touch"), "");
  HoldAndWatch(session, device, tick, k, last_D, 1);
  EXPECT_EQ(session.profile().name, "touch");
  EXPECT_EQ(tick.device.max_force_N, 3.3);
  LiveSession::ProfileRefusal refusal;
  EXPECT_FALSE(session.TakeProfileRefusal(refusal));  // the loop refused none: the window's check did
}

TEST(LiveSession, RunRecordsTheLinkChanges) {
  const Scenario s = Bundled();
  LiveSession session(s, Config());  // no duration: until the loop has taken them
  bool asked = false;
  std::vector<std::string> lines;
  const LiveResult r = session.Run(
      nullptr,
      [&] {
        if (!asked) {
          EXPECT_EQ(session.RequestProfile("desktop"), "");  // no device: the gain is 0
          EXPECT_TRUE(session.RequestLatency(0.01));
          session.RequestPassivity(true);
        }
        asked = true;
        return session.profile().name == "desktop" && session.latency_s() == 0.01 && session.passivity();
      },
      [&](std::string_view line) { lines.emplace_back(line); });
  // Taken in one tick or over up to three: the last change has all three.
  ASSERT_GE(r.link_changes.size(), 1u);
  ASSERT_LE(r.link_changes.size(), 3u);
  const LinkChange& c = r.link_changes.back();
  EXPECT_EQ(c.profile, "desktop");
  EXPECT_EQ(c.max_force_N, 7.9);
  EXPECT_NEAR(c.latency_s, 0.01, 1e-12);
  EXPECT_TRUE(c.passivity);
  EXPECT_GT(c.t_s, 0.0);
  EXPECT_LE(c.t_s, r.run.duration_s);
  EXPECT_EQ(r.profile_refusals, 0);
  EXPECT_NE(std::find_if(lines.begin(), lines.end(),
                         [](const std::string& l) { return l.find("link changed at") != std::string::npos; }),
            lines.end());
}

TEST(LiveSession, RunRecordsTheModelChangesAndTheirUnfeltRules) {
  const Scenario s = Bundled();
  LiveSession session(s, Config());  // no duration: until the loop has taken the new models
  bool asked = false;
  std::vector<std::string> lines;
  const LiveResult r = session.Run(
      nullptr,
      [&] {
        // The recording thread asks once (as a window's slider would), and stops once taken.
        if (!asked) session.RequestModelParameters(0.003, 500.0);
        asked = true;
        return session.aura_m() == 0.003;
      },
      [&](std::string_view line) { lines.emplace_back(line); });
  ASSERT_EQ(r.model_changes.size(), 1u);
  EXPECT_EQ(r.model_changes[0].aura_m, 0.003);
  EXPECT_EQ(r.model_changes[0].stiffness_N_per_m, 500.0);
  EXPECT_GT(r.model_changes[0].t_s, 0.0);
  EXPECT_LE(r.model_changes[0].t_s, r.run.duration_s);
  EXPECT_NE(std::find_if(lines.begin(), lines.end(),
                         [](const std::string& l) { return l.find("force models rebuilt") != std::string::npos; }),
            lines.end());
}

TEST(LiveSession, NewScalesMoveTheSlaveFromWhereItIs) {
  const Scenario s = Bundled();
  LiveSession session(s, Config());  // 1:5
  Device device(session);
  LiveTick tick = session.MakeTick();
  std::int64_t k = 0;
  const Vec3 d(0.0, 0.0, -0.01);
  for (int i = 0; i < 3; ++i) {
    device.Send(d);
    session.Tick(++k, 0, 0, tick);
  }
  const Vec3 held = tick.record.target_W;
  EXPECT_FALSE(session.RequestScales(0.0, 1.0));
  EXPECT_FALSE(session.RequestScales(1.5, 1.0));
  EXPECT_FALSE(session.RequestScales(0.5, -1.0));
  EXPECT_TRUE(session.RequestScales(0.5, 1.0));
  // The tick that takes the new scales re-anchors: the target holds (to the mapping's roundings) ...
  device.Send(d);
  session.Tick(++k, 0, 0, tick);
  EXPECT_LT((tick.record.target_W - held).norm(), 1e-12);
  // ... and 4 mm more of the handle is 2 mm of the target at 1:2 (R_WD = I).
  for (int i = 0; i < 3; ++i) {
    device.Send(d + Vec3(0.004, 0, 0));
    session.Tick(++k, 0, 0, tick);
  }
  EXPECT_LT((tick.record.target_W - (held + Vec3(0.002, 0, 0))).norm(), 1e-12);
}

TEST(LiveSession, AnyVolumeObjectGetsAFieldBeforeTheRun) {
  const Scenario s = Bundled();
  LiveSession session(s, Config());
  const ScenarioWorld& w = session.world();
  ASSERT_NE(w.objects, nullptr);
  int unfielded = 0;
  for (const haptics::VolumeObject& o : w.objects->objects) {
    if (w.field_of_object.count(o.id) == 0) unfielded = o.id;
  }
  ASSERT_NE(unfielded, 0) << "every object of the bundled volume already has a field";
  const int before = session.field_count();
  const int index = session.AddObjectField(unfielded);
  EXPECT_EQ(index, before);
  EXPECT_EQ(session.field_count(), before + 1);
  EXPECT_FALSE(session.IsMarked(index));
  EXPECT_EQ(session.AddObjectField(unfielded), index);  // once per object
  EXPECT_THROW(session.AddObjectField(0), std::invalid_argument);
  session.Run(nullptr, [] { return true; });
  EXPECT_THROW(session.AddObjectField(unfielded), std::logic_error);
}

TEST(LiveSession, StopEndsARunWithoutADuration) {
  const Scenario s = Bundled();
  LiveSession session(s, Config());
  int polls = 0;
  const LiveResult r = session.Run(nullptr, [&polls] { return ++polls > 20; });
  EXPECT_GT(r.timing.ticks, 0);
  EXPECT_LT(r.timing.ticks, 10000);  // about 20 polls of 2 ms, far below 10 s
}

TEST(LiveSession, ASupportModelTheScenarioDoesNotListIsRefused) {
  Scenario s = Bundled();
  s.models = {haptics::ForceModelKind::kMaxNormal};
  LiveConfig c = Config();
  c.support = haptics::ForceModelKind::kSum;
  EXPECT_THROW(LiveSession(s, c), std::invalid_argument);
  c = Config();
  c.device.period_s = 2e-3;
  EXPECT_THROW(LiveSession(s, c), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::sim
