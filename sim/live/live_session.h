#pragma once
// The live run behind `hapnav serve` (docs/device.md "hapnav serve"): a scenario's slave arm and
// force models on a dedicated 1 kHz thread with a real master device in the loop — the network
// bridge (sim/device/network_master_device.h) — through the teleoperation link the study uses
// (sim/teleop/teleop_link.h: motion scale, clutch, force mapping, the master-side passivity
// observer), recorded in the run format.
//
// One tick k = 1, 2, … on the real-time thread, deadline t0 + (k − 1)·T (T = 1 ms), slept to with
// clock_nanosleep(TIMER_ABSTIME); nothing allocated, nothing thrown:
//  0. what a window asked for since the last tick, through lock-free hand-overs: the untouchable
//     objects to toggle (a click on the view, RequestToggle) and the support model
//     (RequestSupport), the teleoperation scales (RequestScales), a set of force models rebuilt
//     with another aura, stiffness, layout or margin (RequestModelParameters: a pointer swapped,
//     nothing built or freed here), another device profile (RequestProfile: its force bound, taken
//     only when it leaves this tick's force as it is), the channels' latency (RequestLatency:
//     stepped a tick at a time, in rings sized at the start) and the passivity controller
//     (RequestPassivity: ramped in or out); the field's marked state is published back after
//     step 4 (IsMarked);
//  1. device.Step(F_D of tick k − 1): the force goes to the device; the newest valid state is taken;
//  2. link.Step(the device's readings with its clutch, the slave's F_W and tool velocity of tick
//     k − 1) → the slave target X_WT* and the force command F_D for tick k + 1;
//  3. StepSlaveTick toward X_WT* (IK + PD, clicks due, tissue motion, the Bullet step);
//  4. every model of the scenario reads the untouchable field at the tool pose Bullet reports
//     (models reading the same satellites share their readings); F_W = the support model's force;
//     the tool's surface distance and the contact monitor's depths;
//  5. the tick's record goes into a lock-free ring (sim/live/spsc_ring.h) to the recording thread;
//     a full ring drops it (counted, said in summary.json); every kSatellitesEveryTicks ticks the
//     support model's satellites are published for the window, the newest replacing one not yet
//     taken (sim/live/latest_slot.h, TakeSatellites).
// So a state that arrives during period k moves the slave in period k + 1 and its force is sent
// at the start of period k + 3: 2 to 3 periods from the state to its force, plus the network.
// A tick that starts more than LoopTiming::kResyncPeriods late restarts the schedule from now
// (the periods given up are counted); the watchdog runs on the wall clock, so a stalled loop
// still ramps the force down on the device's side of the clock.
//
// The recording thread (the caller of Run) takes the records: the run's statistics as
// `hapnav run` keeps them (each model's metrics and unfelt contacts, the tracking of the teleop
// target), the sink (ticks.csv), and the device's state changes as events. The run is not
// deterministic: it follows a person (or a client) in real time over a network.
//
// The arm starts at the scenario's first trajectory point with its tool axis, and the device
// frame's origin maps to it (TeleopMappingConfig::X_DH_anchor = identity): the handle at D's
// origin puts the tool tip there; moving the handle by d moves the tip by s·R_WD·d.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "haptics/device_profile.h"
#include "haptics/force_model.h"
#include "haptics/satellite_layout.h"
#include "haptics/tool_surface_distance.h"
#include "sim/device/network_master_device.h"
#include "sim/live/live_tick.h"
#include "sim/live/loop_timing.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"
#include "sim/scenario/scenario_world.h"
#include "sim/teleop/teleop_link.h"

namespace hapnav::sim {

struct LiveConfig {
  NetworkDeviceConfig device;  ///< its period_s must be the slave world's step (1 ms)
  /// mapping: motion scale (the study's 1:5 is 0.2), force scale; channels ideal (their rings
  /// sized for max_latency_s); a passivity damping bound of +∞ (the default) becomes the device
  /// profile's max_damping_N_s_per_m, and follows RequestProfile.
  TeleopLinkConfig link;
  /// The model whose force goes to the device; none: the scenario's first (Scenario::models, all
  /// eight when it lists none). Must be one of the scenario's models.
  std::optional<haptics::ForceModelKind> support;
  double duration_s = 0.0;        ///< run this long, s; 0: until Run's `stop` says so
  int realtime_priority = 0;      ///< SCHED_FIFO priority of the loop thread (1–99); 0: normal scheduling
  std::size_t ring_ticks = 8192;  ///< records the ring holds (8 s at 1 kHz) before it drops
  /// The largest one-way latency RequestLatency may set, s: both channels' rings are sized for it
  /// at the start (TeleopChannelConfig::max_latency_ticks; each tick scans them).
  double max_latency_s = 0.2;
  static constexpr double kMaxLatencyLimit_s = 1.0;  ///< the largest max_latency_s accepted
  /// Throws std::invalid_argument naming the field: the parts' Validate, periods equal to the
  /// slave world's step, duration finite and ≥ 0, priority in [0, 99], ring_ticks ≥ 1,
  /// max_latency_s finite and in [0, kMaxLatencyLimit_s].
  void Validate() const;
};

/// Receives the records on the recording thread, in tick order.
class LiveTickSink {
 public:
  virtual ~LiveTickSink() = default;
  /// Once, before the loop starts (what TickSink::Begin gets).
  virtual void Begin(const RunOutput& run) = 0;
  virtual void Tick(const LiveTick& tick) = 0;
  /// The loop's timing so far, about every LiveSession::kTimingEveryTicks ticks (after the ticks it
  /// covers); nothing by default.
  virtual void Timing(const LoopTimingSummary& /*so_far*/) {}
};

/// A change of the bridge's operating state, as the recording thread saw it.
struct BridgeEvent {
  double t_s = 0.0;  ///< the tick's time, s
  BridgeState from = BridgeState::kDisabled, to = BridgeState::kDisabled;
  double state_age_s = 0.0;  ///< the newest valid state's age then, s
};

/// What the force models are built with (LiveSession::RequestModelParameters): the scenario's
/// haptics with another aura δ (m), mapping stiffness (N/m), satellite layout and margin (m).
struct LiveModelParameters {
  double aura_m = 0.0;
  double stiffness_N_per_m = 0.0;
  haptics::LayoutKind layout = haptics::LayoutKind::kCube26;
  double margin_m = 0.0;
};

/// A change of the force models' parameters while running, as the recording thread saw it.
struct ModelChange {
  double t_s = 0.0;  ///< the first tick whose forces the new models computed, s
  double aura_m = 0.0;
  double stiffness_N_per_m = 0.0;
  haptics::LayoutKind layout = haptics::LayoutKind::kCube26;
  double margin_m = 0.0;
};

/// A change of the device profile, the latency or the passivity controller while running, as the
/// recording thread saw it.
struct LinkChange {
  double t_s = 0.0;     ///< the first tick with it, s
  std::string profile;  ///< the device profile's name then
  double max_force_N = 0.0;
  double latency_s = 0.0;  ///< the latency the channels move to, s (one way)
  bool passivity = false;  ///< the passivity controller on
};

struct LiveResult {
  RunOutput run;  ///< the run format's statistics (hold: not applicable, see live_report.h)
  LoopTimingSummary timing;
  BridgeCounters device;
  std::int64_t watchdog_trips = 0;
  BridgeState final_state = BridgeState::kDisabled;
  std::vector<BridgeEvent> events;
  haptics::ForceModelKind support = haptics::ForceModelKind::kMaxNormal;
  std::int64_t dropped_records = 0;        ///< ticks the ring had no room for (not in ticks.csv or the metrics)
  bool realtime_priority = false;          ///< SCHED_FIFO was granted
  std::string scheduling;                  ///< how the loop thread was scheduled, or why not as asked
  double max_sent_force_N = 0.0;           ///< largest |servo_cf.force| sent
  std::int64_t clutch_ticks = 0;           ///< ticks with the clutch pressed
  std::int64_t coag_ticks = 0;             ///< ticks with coag pressed
  double master_energy_J = 0.0;            ///< the link's master-port energy at the end (J)
  std::vector<ModelChange> model_changes;  ///< RequestModelParameters taken by the loop, in order
  std::vector<LinkChange> link_changes;    ///< RequestProfile, RequestLatency, RequestPassivity taken, in order
  std::int64_t profile_refusals = 0;       ///< profile changes the loop refused (LiveSession::TakeProfileRefusal)
};

class LiveSession {
 public:
  /// Binds the device's socket first (so a port in use fails before the world is built), then
  /// builds the scenario's world and places the arm. Throws what NetworkMasterDevice,
  /// BuildScenarioWorld and ArmTracker throw, and std::invalid_argument for a bad config.
  LiveSession(const Scenario& scenario, const LiveConfig& config);
  ~LiveSession();

  /// Runs the loop on its own thread until duration_s or until `stop()` returns true (polled by
  /// the calling thread about every 2 ms), recording on the calling thread; `event`, when set, is
  /// called there with each line worth telling (the watchdog's trips and recoveries). Once only.
  LiveResult Run(LiveTickSink* sink, const std::function<bool()>& stop,
                 const std::function<void(std::string_view)>& event = {});

  /// One tick k (steps 1–4 of the file comment) on the calling thread, its record written into
  /// `tick` (sized for this session: MakeTick); `wall_s` and `late_s` are the tick's start on the
  /// loop's clock and its lateness, s, recorded as given. Run calls it on the loop thread; a test
  /// may call it instead of Run. Allocates nothing, throws nothing.
  void Tick(std::int64_t k, double wall_s, double late_s, LiveTick& tick) noexcept;
  /// A record sized for this session's joints, tissues and models.
  LiveTick MakeTick() const;

  /// How often the loop hands its timing so far to the sink (LiveTickSink::Timing), ticks.
  static constexpr std::int64_t kTimingEveryTicks = 100;
  /// How often a tick hands the support model's satellites over (TakeSatellites), ticks: 100 a
  /// second, above any display's use of them.
  static constexpr std::int64_t kSatellitesEveryTicks = 10;
  /// The most satellites handed over per tick; a model with more hands every stride-th over.
  static constexpr std::size_t kMaxShownSatellites = 4096;
  /// LiveSatellites::full_m of a point shell (a model whose satellites have no aura), m.
  static constexpr double kShellFullPenetration_m = 0.5e-3;
  /// A hand-over of satellites sized for this session: the most satellites of its models, at most
  /// kMaxShownSatellites.
  LiveSatellites MakeSatellites() const;
  /// From one thread (the window's): the newest satellites handed over since the last call, into
  /// `into` (sized by MakeSatellites, so nothing is allocated); false when none came. Every
  /// kSatellitesEveryTicks-th tick (k a multiple of it) hands them over, in Run or in a test's
  /// Tick calls, replacing any not yet taken. Lock-free; the loop never waits for it.
  bool TakeSatellites(LiveSatellites& into) noexcept;

  /// Before Run: the untouchable field index of volume object `object_id`, adding an unmarked
  /// field for it when it has none (AddObjectField, sim/scenario/scenario_world.h), so that a click
  /// during the run can mark it. Throws what AddObjectField throws, std::logic_error once running.
  int AddObjectField(int object_id);
  /// While running, from one thread (the window's): asks the loop to toggle untouchable field
  /// `field_index` at the start of its next tick (UntouchableField::Toggle, O(1)), so that tick is
  /// the first whose force reads the new field. False (nothing asked) for an index outside the
  /// field or when 64 requests are already waiting.
  bool RequestToggle(int field_index) noexcept;
  /// Whether field `field_index` is marked as of the last tick (before Run: now); any thread.
  bool IsMarked(int field_index) const noexcept;
  int field_count() const noexcept { return field_count_; }
  /// While running, from any thread: the model (index into models()) whose force goes to the
  /// device from the next tick on. False for an index out of range. The recording's summary keeps
  /// the support model the run started with.
  bool RequestSupport(std::size_t model_index) noexcept;
  /// While running, from one thread: the motion and force scales from the next tick on
  /// (TeleopLink::SetScales: the target continues from where it is, re-anchored as after a clutch
  /// cycle). False (nothing asked) unless motion_scale is finite and in (0, 1] and force_scale
  /// finite and in [0, 100]. The recording's summary keeps the scales the run started with.
  bool RequestScales(double motion_scale, double force_scale) noexcept;
  /// The aura, stiffness and margin a window may ask for (RequestModelParameters), m, N/m, m.
  static constexpr double kMaxAura_m = 0.01, kMaxStiffness_N_per_m = 10000.0, kMaxMargin_m = 0.005;
  /// While running, from one thread (the window's): rebuilds every force model of the scenario
  /// with aura δ = `p.aura_m` (haptics::LayoutConfig::aura_m; the surface models and the tip probe
  /// have none), the mapping's initial stiffness `p.stiffness_N_per_m`
  /// (MappingFunction::WithStiffness), the satellite layout `p.layout` (the satellite models:
  /// max_normal, sum, vps10, mean; with the scenario's satellite count, rings and points per ring)
  /// and the field margin `p.margin_m` (the satellite and continuous-aura models; the surface
  /// models and the tip probe have none) on the calling thread, and hands the new set to the loop,
  /// which takes it at the start of a tick, the first whose forces it computes. The loop only
  /// swaps two pointers: the set it gives up is freed by the next call or by Run's recording
  /// thread (CollectModels), never on the loop. A set the loop has not yet taken is replaced (and
  /// freed). The new models start without the old ones' memory of entry sides
  /// (haptics/entry_side.h). Throws std::invalid_argument naming the value: an aura, stiffness or
  /// margin not finite or not in (0, kMaxAura_m], (0, kMaxStiffness_N_per_m] or [0,
  /// kMaxMargin_m]; a layout of more than haptics::kMaxPointShellPoints satellites; and what
  /// MakeForceModel throws.
  void RequestModelParameters(const LiveModelParameters& p);
  /// The same with the layout and margin of the last tick's models.
  void RequestModelParameters(double aura_m, double stiffness_N_per_m);
  /// The parameters of the models of the last tick (before Run: the scenario's), any thread.
  LiveModelParameters model_parameters() const noexcept;
  double aura_m() const noexcept { return aura_now_.load(std::memory_order_relaxed); }
  double stiffness_N_per_m() const noexcept { return stiffness_now_.load(std::memory_order_relaxed); }

  /// While running, from one thread (the window's): the device profile `name`
  /// (haptics::FindDeviceProfile) from the next tick on — its max_force_N bounds the force sent
  /// (NetworkMasterDevice::SetMaxForce) and, when LiveConfig's passivity damping bound is not
  /// finite, its max_damping_N_s_per_m the passivity controller's. The profiles are the static
  /// table's, so the loop takes an index: nothing built or freed. A switch must not make the
  /// force jump, so it is taken only when it leaves the force of that tick as it is: the watchdog's
  /// gain is 0, or the command the device clamps is within both profiles' max force (the clamp is
  /// then the identity for it under either; afterwards the clamp is 1-Lipschitz, so the switch adds
  /// nothing to any tick's change of force). Returns "" when asked, else why it is refused now (the
  /// last tick's command beyond the smaller max force); the loop checks again when it takes it and
  /// refuses it then for the same reason (TakeProfileRefusal). Throws std::invalid_argument for an
  /// unknown name (FindDeviceProfile's message).
  std::string RequestProfile(std::string_view name);
  /// The profile of the last tick (before Run: LiveConfig's), any thread.
  const haptics::DeviceProfile& profile() const noexcept { return *profile_now_.load(std::memory_order_acquire); }
  /// A profile change the loop refused: which, and the command it found.
  struct ProfileRefusal {
    std::string profile;
    double command_N = 0.0;    ///< |the command| the device would have clamped, N
    double max_force_N = 0.0;  ///< the smaller of the two profiles' max force, N
  };
  /// From the window's thread: the newest refusal by the loop since the last call; false when none.
  bool TakeProfileRefusal(ProfileRefusal& into);

  /// The one-way latency RequestLatency may ask for, s: LiveConfig::max_latency_s in ticks.
  double max_latency_s() const noexcept;
  /// While running, from any thread: both channels' one-way latency L = `latency_s` rounded up to
  /// ticks (TeleopChannelConfig), reached from the next tick on (TeleopLink::SetLatency): going up
  /// a tick per tick, the slave and the force hold for as many ticks; going down a tick every
  /// other tick, the stream plays at twice its pace, at most two ticks a tick, for twice as many;
  /// so neither the target nor the force jumps.
  /// False (nothing asked) unless finite and in [0, max_latency_s()].
  bool RequestLatency(double latency_s) noexcept;
  /// The latency the channels are at (or moving to) as of the last tick, s.
  double latency_s() const noexcept;
  /// How long the passivity controller takes to come in or go out (RequestPassivity), ticks.
  static constexpr int kPassivityRampTicks = 100;
  /// While running, from any thread: the passivity controller (Hannaford & Ryu, on the master
  /// side, haptics/passivity_observer.h) on or off from the next tick on, its damping ramped in or
  /// out over kPassivityRampTicks (PassivityObserver::SetController: a switch changes the force by
  /// at most α_max·|v|/kPassivityRampTicks a tick; switched on, it guards the energy from then on).
  void RequestPassivity(bool on) noexcept;
  /// Whether the passivity controller is on as of the last tick (before Run: LiveConfig's), any thread.
  bool passivity() const noexcept { return passivity_now_.load(std::memory_order_relaxed); }
  /// Frees the set of models the loop gave up, if any (not on the loop thread). Run calls it.
  void CollectModels() noexcept;
  /// The scenario's world; only what does not change while running (files, names) may be read
  /// from another thread then.
  const ScenarioWorld& world() const noexcept { return *world_; }

  int port() const noexcept { return device_->port(); }
  const NetworkMasterDevice& device() const noexcept { return *device_; }
  const haptics::Vec3& start_tip_W() const noexcept { return start_W_; }
  haptics::ForceModelKind support() const noexcept { return kinds_[support_.load(std::memory_order_relaxed)]; }
  const std::vector<haptics::ForceModelKind>& models() const noexcept { return kinds_; }
  const LiveConfig& config() const noexcept { return config_; }
  /// The device point that maps to the world point p_W at the start (the inverse motion map).
  haptics::Vec3 DevicePointFor(const haptics::Vec3& p_W) const noexcept;

 private:
  void Loop(std::int64_t max_ticks);
  void PublishFields();
  void HandOverSatellites(std::int64_t k, double t_s) noexcept;
  void Record(const LiveTick& tick, LiveResult& result, LiveTickSink* sink,
              const std::function<void(std::string_view)>& event);

  const Scenario& scenario_;
  LiveConfig config_;
  std::unique_ptr<NetworkMasterDevice> device_;
  std::unique_ptr<ScenarioWorld> world_;
  std::unique_ptr<ArmTracker> arm_;
  std::unique_ptr<TeleopLink> link_;
  haptics::Vec3 start_W_ = haptics::Vec3::Zero();
  haptics::Vec3 axis_W_ = haptics::Vec3::UnitZ();
  std::vector<haptics::ForceModelKind> kinds_;
  std::vector<std::size_t> reads_from_;
  // The force models: the loop's set (active_, the loop's alone while running), the one asked for
  // (pending_) and the one it gave up (retired_); each a generation with its unfelt-contact rules
  // (generations_, for the recording thread).
  struct ModelSet;
  struct Generation {
    LiveModelParameters parameters;
    std::vector<haptics::UnfeltContactRule> rules;
  };
  std::unique_ptr<ModelSet> BuildModels(const LiveModelParameters& p, bool as_scenario);
  void TakeLinkRequests() noexcept;
  haptics::HapticsConfig model_config_;
  std::unique_ptr<ModelSet> active_;
  std::atomic<ModelSet*> pending_{nullptr}, retired_{nullptr};
  std::atomic<double> aura_now_{0.0}, stiffness_now_{0.0}, margin_now_{0.0};
  std::atomic<int> layout_now_{0};
  // The device profile, the latency and the passivity controller as of the last tick.
  std::atomic<const haptics::DeviceProfile*> profile_now_{nullptr};
  int profile_index_ = -1;  // the loop's: index into DeviceProfiles(), −1 LiveConfig's own
  bool damping_from_profile_ = false;
  std::atomic<int> latency_now_ticks_{0};
  std::atomic<bool> passivity_now_{false};
  std::mutex generations_mutex_;
  std::vector<Generation> generations_;  // by generation, guarded by generations_mutex_
  std::atomic<std::size_t> support_{0};
  std::unique_ptr<haptics::ToolSurfaceDistance> tool_distance_;
  LoopTiming timing_;
  // The loop's state between ticks: the force command for the next device Step, the support
  // model's force and the tool's velocity for the next link Step, the last tip.
  haptics::Vec3 command_D_ = haptics::Vec3::Zero(), force_W_ = haptics::Vec3::Zero();
  haptics::Vec3 velocity_W_ = haptics::Vec3::Zero(), tip_prev_W_ = haptics::Vec3::Zero();

  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::int64_t> dropped_{0};
  struct Ring;
  std::unique_ptr<Ring> ring_;
  // The window's side: toggles asked for, the marked state published each tick, the timing so far.
  struct Requests;
  std::unique_ptr<Requests> requests_;
  struct Satellites;
  std::unique_ptr<Satellites> satellites_;
  int field_count_ = 0;

  // The recording thread's running statistics.
  std::vector<haptics::RunMetricsAccumulator> metrics_;
  std::vector<haptics::UnfeltContactRule> unfelt_rules_;
  std::int64_t rules_generation_ = 0;
  int last_profile_ = -1, last_latency_ticks_ = 0;
  bool last_passivity_ = false;
  std::int64_t refusals_seen_ = 0;
  double sum_sq_ = 0.0;
  BridgeState last_state_ = BridgeState::kDisabled;
};

}  // namespace hapnav::sim
