#include "sim/live/live_session.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "sim/live/latest_slot.h"
#include "sim/live/spsc_ring.h"
#include "sim/robot/slave_world.h"
#include "sim/scenario/run_timing.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

// Seconds → whole ticks, rounded up with a tolerance of 1e-9 tick (as TeleopChannelConfig).
int ToTicks(double seconds) noexcept { return static_cast<int>(std::ceil(seconds / SlaveWorld::kStepS - 1e-9)); }

// The passivity controller's damping bound from a profile: the virtual damping its vendor
// recommends, else the deadbeat damping m/T of its handle (teleop_link.h).
double DampingBound(const haptics::DeviceProfile& p) {
  return p.max_damping_N_s_per_m > 0 ? p.max_damping_N_s_per_m : p.handle_mass_kg / SlaveWorld::kStepS;
}

// Whether a switch of the force bound from `old_max_N` to `new_max_N` leaves the force sent as it
// is: the gain is zero, or the command is within both bounds (the clamp is then the identity for
// it under either). NaN commands are sent as zero under either.
bool SwitchKeepsForce(double command_N, double gain, double old_max_N, double new_max_N) {
  return gain == 0.0 || !(command_N > std::min(old_max_N, new_max_N));
}

double Now() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void SleepUntil(double t_s) noexcept {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(std::floor(t_s));
  ts.tv_nsec = static_cast<long>((t_s - std::floor(t_s)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

struct LiveSession::Ring {
  Ring(std::size_t capacity, const LiveTick& prototype) : ring(capacity, prototype) {}
  SpscRing<LiveTick> ring;
};

struct LiveSession::Requests {
  static constexpr std::size_t kToggles = 64;
  explicit Requests(int fields) : marked(static_cast<std::size_t>(fields)) {}
  SpscRing<int> toggles{kToggles, 0};
  std::vector<std::atomic<bool>> marked;  // per field, as of the last tick
  std::atomic<std::size_t> support_request{std::numeric_limits<std::size_t>::max()};
  SpscRing<LoopTimingSummary> timing{4, LoopTimingSummary{}};
  std::atomic<double> motion_scale{0.0}, force_scale{0.0};
  std::atomic<bool> scales_asked{false};  // set after the two scales (release), taken with them (acquire)
  // −1: nothing asked; else the latency (ticks), the controller (0 off, 1 on), the profile (index).
  std::atomic<int> latency_request{-1}, passivity_request{-1}, profile_request{-1};
  // Published by the loop after each tick: |the command the next Step clamps| and the gain.
  std::atomic<double> command_N{0.0}, gain{0.0};
  // The newest profile change the loop refused: its fields, then the count (release).
  std::atomic<int> refused_profile{-1};
  std::atomic<double> refused_command_N{0.0}, refused_max_N{0.0};
  std::atomic<std::int64_t> profile_refusals{0};
};

struct LiveSession::ModelSet {
  std::int64_t generation = 0;
  LiveModelParameters parameters;
  std::vector<haptics::ForceModel> models;  // kinds_ order
};

struct LiveSession::Satellites {
  explicit Satellites(const LiveSatellites& prototype) : slot(prototype) {}
  LatestSlot<LiveSatellites> slot;
};

void LiveConfig::Validate() const {
  device.Validate();
  link.Validate();
  if (device.period_s != SlaveWorld::kStepS || link.period_s != SlaveWorld::kStepS) {
    throw std::invalid_argument(
        fmt::format("LiveConfig: device.period_s ({}) and link.period_s ({}) must be the slave "
                    "world's step, {} s",
                    device.period_s, link.period_s, SlaveWorld::kStepS));
  }
  if (!std::isfinite(duration_s) || duration_s < 0) {
    throw std::invalid_argument(fmt::format("LiveConfig: duration_s must be finite and >= 0, got {}", duration_s));
  }
  if (realtime_priority < 0 || realtime_priority > 99) {
    throw std::invalid_argument(
        fmt::format("LiveConfig: realtime_priority must be in [0, 99], got {}", realtime_priority));
  }
  if (ring_ticks < 1) throw std::invalid_argument("LiveConfig: ring_ticks must be >= 1");
  if (!(std::isfinite(max_latency_s) && max_latency_s >= 0 && max_latency_s <= kMaxLatencyLimit_s)) {
    throw std::invalid_argument(
        fmt::format("LiveConfig: max_latency_s must be in [0, {:g}] s, got {}", kMaxLatencyLimit_s, max_latency_s));
  }
}

LiveSession::LiveSession(const Scenario& scenario, const LiveConfig& config)
    : scenario_(scenario), config_((config.Validate(), config)), timing_(SlaveWorld::kStepS) {
  device_ = std::make_unique<NetworkMasterDevice>(config_.device);
  world_ = BuildScenarioWorld(scenario);
  const TrajectorySpec& traj = scenario.trajectory;
  start_W_ = TrajectoryTarget(traj, 0.0);
  axis_W_ = traj.tool_axis_W.normalized();
  const InputPlace first_at = traj.point_at.empty() ? traj.at : traj.point_at.front();
  arm_ = std::make_unique<ArmTracker>(*world_, start_W_, axis_W_, first_at);
  // The channels' rings sized for the largest latency a window may ask for; the passivity
  // controller's damping bounded by the profile's unless the config bounds it.
  const int max_latency = ToTicks(config_.max_latency_s);
  for (TeleopChannelConfig* c : {&config_.link.master_to_slave, &config_.link.slave_to_master}) {
    c->max_latency_ticks = std::max(c->max_latency_ticks, max_latency);
  }
  if (!std::isfinite(config_.link.passivity.max_damping_N_s_per_m)) {
    config_.link.passivity.max_damping_N_s_per_m = DampingBound(config_.device.profile);
    damping_from_profile_ = true;
  }
  profile_now_.store(&config_.device.profile);
  passivity_now_.store(config_.link.passivity.controller_enabled);
  link_ = std::make_unique<TeleopLink>(config_.link,
                                       ToolTargetPose(start_W_, axis_W_, arm_->SolutionToolPose().linear().col(0)));

  kinds_ = scenario.models.empty() ? std::vector<haptics::ForceModelKind>(haptics::AllForceModels().begin(),
                                                                          haptics::AllForceModels().end())
                                   : scenario.models;
  model_config_ = ModelConfig(scenario, *world_);
  for (std::size_t i = 0; i < kinds_.size(); ++i) {
    std::size_t from = i;
    for (std::size_t j = 0; j < i; ++j) {
      if (reads_from_[j] == j && haptics::SameReadings(kinds_[j], kinds_[i])) {
        from = j;
        break;
      }
    }
    reads_from_.push_back(from);
  }
  latency_now_ticks_.store(link_->master_to_slave().latency_ticks());
  active_ =
      BuildModels(LiveModelParameters{model_config_.layout.aura_m, model_config_.mapping.initial_stiffness_N_per_m(),
                                      model_config_.layout.kind, model_config_.margin_m},
                  true);
  if (config_.support) {
    const auto it = std::find(kinds_.begin(), kinds_.end(), *config_.support);
    if (it == kinds_.end()) {
      std::string names;
      for (haptics::ForceModelKind k : kinds_) names += (names.empty() ? "" : ", ") + std::string(haptics::ToString(k));
      throw std::invalid_argument(fmt::format("the support model {} is not one of the scenario's models ({})",
                                              haptics::ToString(*config_.support), names));
    }
    support_.store(static_cast<std::size_t>(it - kinds_.begin()));
  }
  for (std::size_t i = 0; i < kinds_.size(); ++i) metrics_.emplace_back(world_->reach_m);
  unfelt_rules_ = generations_.front().rules;

  tool_distance_ = std::make_unique<haptics::ToolSurfaceDistance>(scenario.tool);
  tip_prev_W_ = world_->slave->ToolPose().translation();
  ring_ = std::make_unique<Ring>(config_.ring_ticks, MakeTick());
  satellites_ = std::make_unique<Satellites>(MakeSatellites());
  PublishFields();
}

void LiveSession::PublishFields() {
  field_count_ = world_->field.object_count();
  requests_ = std::make_unique<Requests>(field_count_);
  for (int i = 0; i < field_count_; ++i) requests_->marked[static_cast<std::size_t>(i)] = world_->field.IsMarked(i);
}

int LiveSession::AddObjectField(int object_id) {
  if (done_.load() || running_.load()) throw std::logic_error("LiveSession::AddObjectField: only before Run");
  const int index = sim::AddObjectField(scenario_, *world_, object_id);
  PublishFields();
  return index;
}

bool LiveSession::RequestToggle(int field_index) noexcept {
  if (field_index < 0 || field_index >= field_count_) return false;
  return requests_->toggles.TryPush([field_index](int& slot) noexcept { slot = field_index; });
}

bool LiveSession::IsMarked(int field_index) const noexcept {
  if (field_index < 0 || field_index >= field_count_) return false;
  return requests_->marked[static_cast<std::size_t>(field_index)].load(std::memory_order_relaxed);
}

bool LiveSession::RequestScales(double motion_scale, double force_scale) noexcept {
  if (!(std::isfinite(motion_scale) && motion_scale > 0 && motion_scale <= 1)) return false;
  if (!(std::isfinite(force_scale) && force_scale >= 0 && force_scale <= 100)) return false;
  requests_->motion_scale.store(motion_scale, std::memory_order_relaxed);
  requests_->force_scale.store(force_scale, std::memory_order_relaxed);
  requests_->scales_asked.store(true, std::memory_order_release);
  return true;
}

bool LiveSession::RequestSupport(std::size_t model_index) noexcept {
  if (model_index >= kinds_.size()) return false;
  requests_->support_request.store(model_index, std::memory_order_relaxed);
  return true;
}

LiveSession::~LiveSession() {
  CollectModels();
  delete pending_.exchange(nullptr);
}

std::unique_ptr<LiveSession::ModelSet> LiveSession::BuildModels(const LiveModelParameters& p, bool as_scenario) {
  haptics::HapticsConfig c = model_config_;
  if (!as_scenario) {
    c.layout.aura_m = p.aura_m;
    c.layout.kind = p.layout;
    c.margin_m = p.margin_m;
    c.mapping = c.mapping.WithStiffness(p.stiffness_N_per_m);
  }
  auto set = std::make_unique<ModelSet>();
  set->parameters = p;
  Generation g{p, {}};
  for (haptics::ForceModelKind kind : kinds_) {
    set->models.push_back(haptics::MakeForceModel(kind, c));
    g.rules.push_back(haptics::UnfeltContactRule::For(set->models.back()));
  }
  std::lock_guard<std::mutex> lock(generations_mutex_);
  set->generation = static_cast<std::int64_t>(generations_.size());
  generations_.push_back(std::move(g));
  if (as_scenario) {
    aura_now_.store(p.aura_m);
    stiffness_now_.store(p.stiffness_N_per_m);
    layout_now_.store(static_cast<int>(p.layout));
    margin_now_.store(p.margin_m);
  }
  return set;
}

LiveModelParameters LiveSession::model_parameters() const noexcept {
  return LiveModelParameters{aura_now_.load(std::memory_order_relaxed), stiffness_now_.load(std::memory_order_relaxed),
                             static_cast<haptics::LayoutKind>(layout_now_.load(std::memory_order_relaxed)),
                             margin_now_.load(std::memory_order_relaxed)};
}

void LiveSession::RequestModelParameters(double aura_m, double stiffness_N_per_m) {
  LiveModelParameters p = model_parameters();
  p.aura_m = aura_m;
  p.stiffness_N_per_m = stiffness_N_per_m;
  RequestModelParameters(p);
}

void LiveSession::RequestModelParameters(const LiveModelParameters& p) {
  constexpr const char* kWhere = "LiveSession::RequestModelParameters";
  if (!(std::isfinite(p.aura_m) && p.aura_m > 0 && p.aura_m <= kMaxAura_m)) {
    throw std::invalid_argument(
        fmt::format("{}: the aura must be in (0, {:g}] m, got {}", kWhere, kMaxAura_m, p.aura_m));
  }
  if (!(std::isfinite(p.stiffness_N_per_m) && p.stiffness_N_per_m > 0 &&
        p.stiffness_N_per_m <= kMaxStiffness_N_per_m)) {
    throw std::invalid_argument(fmt::format("{}: the stiffness must be in (0, {:g}] N/m, got {}", kWhere,
                                            kMaxStiffness_N_per_m, p.stiffness_N_per_m));
  }
  if (!(std::isfinite(p.margin_m) && p.margin_m >= 0 && p.margin_m <= kMaxMargin_m)) {
    throw std::invalid_argument(
        fmt::format("{}: the margin must be in [0, {:g}] m, got {}", kWhere, kMaxMargin_m, p.margin_m));
  }
  haptics::LayoutConfig layout = model_config_.layout;
  layout.kind = p.layout;
  if (!(haptics::LayoutSatelliteCount(layout) <= haptics::kMaxPointShellPoints)) {
    throw std::invalid_argument(fmt::format("{}: the layout {} would have {:.0f} satellites, more than {}", kWhere,
                                            haptics::ToString(p.layout), haptics::LayoutSatelliteCount(layout),
                                            haptics::kMaxPointShellPoints));
  }
  CollectModels();
  std::unique_ptr<ModelSet> set = BuildModels(p, false);
  // A set the loop never took cannot be taken once exchanged out: it is ours to free.
  delete pending_.exchange(set.release(), std::memory_order_acq_rel);
}

void LiveSession::CollectModels() noexcept { delete retired_.exchange(nullptr, std::memory_order_acq_rel); }

std::string LiveSession::RequestProfile(std::string_view name) {
  const haptics::DeviceProfile& p = haptics::FindDeviceProfile(name);  // throws for an unknown name
  const Requests& asked = *requests_;
  const double command = asked.command_N.load(std::memory_order_relaxed);
  const double max_now = profile().max_force_N;
  if (!SwitchKeepsForce(command, asked.gain.load(std::memory_order_relaxed), max_now, p.max_force_N)) {
    return fmt::format(
        "the force command ({:.2f} N) is beyond {:.2f} N, the smaller of the two profiles' max force: the switch "
        "would make the force sent jump; ease off the contact first",
        command, std::min(max_now, p.max_force_N));
  }
  requests_->profile_request.store(static_cast<int>(&p - haptics::DeviceProfiles().data()), std::memory_order_relaxed);
  return {};
}

bool LiveSession::TakeProfileRefusal(ProfileRefusal& into) {
  const Requests& asked = *requests_;
  const std::int64_t n = asked.profile_refusals.load(std::memory_order_acquire);
  if (n == refusals_seen_) return false;
  refusals_seen_ = n;
  const int index = asked.refused_profile.load(std::memory_order_relaxed);
  into.profile = index >= 0 ? haptics::DeviceProfiles()[static_cast<std::size_t>(index)].name : std::string();
  into.command_N = asked.refused_command_N.load(std::memory_order_relaxed);
  into.max_force_N = asked.refused_max_N.load(std::memory_order_relaxed);
  return true;
}

double LiveSession::max_latency_s() const noexcept {
  return std::min(link_->master_to_slave().max_latency_ticks(), link_->slave_to_master().max_latency_ticks()) *
         SlaveWorld::kStepS;
}

bool LiveSession::RequestLatency(double latency_s) noexcept {
  if (!(std::isfinite(latency_s) && latency_s >= 0 && latency_s <= max_latency_s() + 1e-12)) return false;
  requests_->latency_request.store(ToTicks(latency_s), std::memory_order_relaxed);
  return true;
}

double LiveSession::latency_s() const noexcept {
  return latency_now_ticks_.load(std::memory_order_relaxed) * SlaveWorld::kStepS;
}

void LiveSession::RequestPassivity(bool on) noexcept {
  requests_->passivity_request.store(on ? 1 : 0, std::memory_order_relaxed);
}

void LiveSession::TakeLinkRequests() noexcept {
  Requests& asked = *requests_;
  const int latency = asked.latency_request.exchange(-1, std::memory_order_relaxed);
  if (latency >= 0 && link_->SetLatency(latency)) latency_now_ticks_.store(latency, std::memory_order_relaxed);
  const int passivity = asked.passivity_request.exchange(-1, std::memory_order_relaxed);
  if (passivity >= 0) {
    link_->SetPassivityController(passivity == 1, kPassivityRampTicks);
    passivity_now_.store(passivity == 1, std::memory_order_relaxed);
  }
  const int index = asked.profile_request.exchange(-1, std::memory_order_relaxed);
  if (index < 0) return;
  const haptics::DeviceProfile& p = haptics::DeviceProfiles()[static_cast<std::size_t>(index)];
  // command_D_ is what this tick's device Step clamps.
  const double command = command_D_.norm();
  const double max_now = device_->max_force_N();
  if (!SwitchKeepsForce(command, device_->watchdog().gain(), max_now, p.max_force_N)) {
    asked.refused_profile.store(index, std::memory_order_relaxed);
    asked.refused_command_N.store(command, std::memory_order_relaxed);
    asked.refused_max_N.store(std::min(max_now, p.max_force_N), std::memory_order_relaxed);
    asked.profile_refusals.fetch_add(1, std::memory_order_release);
    return;
  }
  device_->SetMaxForce(p.max_force_N);
  if (damping_from_profile_) link_->SetPassivityMaxDamping(DampingBound(p));
  profile_index_ = index;
  profile_now_.store(&p, std::memory_order_release);
}

Vec3 LiveSession::DevicePointFor(const Vec3& p_W) const noexcept { return link_->mapping().MasterPointFor(p_W); }

LiveTick LiveSession::MakeTick() const {
  LiveTick tick;
  tick.record.q.assign(world_->model.joints.size(), 0.0);
  tick.record.penetration_m.assign(static_cast<std::size_t>(world_->slave->tissue_count()), 0.0);
  tick.results.assign(kinds_.size(), haptics::ForceResult{});
  return tick;
}

LiveSatellites LiveSession::MakeSatellites() const {
  // The most of the models now and of any layout a window may switch to.
  std::size_t most = 0;
  for (const haptics::ForceModel& m : active_->models) most = std::max(most, m.satellite_states().size());
  haptics::LayoutConfig layout = model_config_.layout;
  for (haptics::LayoutKind kind :
       {haptics::LayoutKind::kCube26, haptics::LayoutKind::kRings, haptics::LayoutKind::kFibonacci,
        haptics::LayoutKind::kSurface, haptics::LayoutKind::kTip}) {
    layout.kind = kind;
    most = std::max(most, static_cast<std::size_t>(std::min(haptics::LayoutSatelliteCount(layout),
                                                            static_cast<double>(kMaxShownSatellites))));
  }
  LiveSatellites s;
  s.p_W.assign(std::min(most, kMaxShownSatellites), Vec3::Zero());
  s.penetration_m.assign(s.p_W.size(), 0.0);
  return s;
}

void LiveSession::HandOverSatellites(std::int64_t k, double t_s) noexcept {
  const std::size_t support = support_.load(std::memory_order_relaxed);
  // A model reading another's satellites (SameReadings) has that model's states.
  const haptics::ForceModel& reader = active_->models[reads_from_[support]];
  const std::span<const haptics::SatelliteState> states = reader.satellite_states();
  const double aura = reader.satellites().aura_m;
  satellites_->slot.Publish([&](LiveSatellites& slot) noexcept {
    const std::size_t capacity = slot.p_W.size();
    slot.tick = k;
    slot.t_s = t_s;
    slot.model = support;
    slot.stride = capacity == 0 ? 1 : (states.size() + capacity - 1) / capacity;
    if (slot.stride == 0) slot.stride = 1;
    slot.count = capacity == 0 ? 0 : (states.size() + slot.stride - 1) / slot.stride;
    slot.full_m = aura > 0 ? aura : kShellFullPenetration_m;
    for (std::size_t j = 0; j < slot.count; ++j) {
      const haptics::SatelliteState& st = states[j * slot.stride];
      slot.p_W[j] = st.p_W;
      slot.penetration_m[j] = st.penetration_m;
    }
  });
}

bool LiveSession::TakeSatellites(LiveSatellites& into) noexcept {
  return satellites_->slot.Take([&into](const LiveSatellites& s) noexcept {
    const std::size_t n = std::min(s.count, into.p_W.size());
    into.tick = s.tick;
    into.t_s = s.t_s;
    into.model = s.model;
    into.count = n;
    into.stride = s.stride;
    into.full_m = s.full_m;
    std::copy(s.p_W.begin(), s.p_W.begin() + static_cast<std::ptrdiff_t>(n), into.p_W.begin());
    std::copy(s.penetration_m.begin(), s.penetration_m.begin() + static_cast<std::ptrdiff_t>(n),
              into.penetration_m.begin());
  });
}

void LiveSession::Tick(std::int64_t k, double wall_s, double late_s, LiveTick& tick) noexcept {
  ScenarioWorld& w = *world_;
  SlaveWorld& slave = *w.slave;
  const double T = SlaveWorld::kStepS;
  // 0: what the window asked for since the last tick (indices checked when asked).
  Requests& asked = *requests_;
  while (asked.toggles.TryPop([&w](const int& index) { w.field.Toggle(index); })) {
  }
  const std::size_t support =
      asked.support_request.exchange(std::numeric_limits<std::size_t>::max(), std::memory_order_relaxed);
  if (support < kinds_.size()) support_.store(support, std::memory_order_relaxed);
  // A new set of models, unless the one given up before is still to be freed (then next tick).
  if (retired_.load(std::memory_order_acquire) == nullptr) {
    if (ModelSet* next = pending_.exchange(nullptr, std::memory_order_acq_rel)) {
      // Ownership moves by pointer: release() and reset() of an empty pointer free nothing.
      retired_.store(active_.release(), std::memory_order_release);
      active_.reset(next);
      aura_now_.store(next->parameters.aura_m, std::memory_order_relaxed);
      stiffness_now_.store(next->parameters.stiffness_N_per_m, std::memory_order_relaxed);
      layout_now_.store(static_cast<int>(next->parameters.layout), std::memory_order_relaxed);
      margin_now_.store(next->parameters.margin_m, std::memory_order_relaxed);
    }
  }
  TakeLinkRequests();
  std::vector<haptics::ForceModel>& models = active_->models;
  if (asked.scales_asked.exchange(false, std::memory_order_acquire)) {
    link_->SetScales(asked.motion_scale.load(std::memory_order_relaxed),
                     asked.force_scale.load(std::memory_order_relaxed));
  }
  // 1–2: the device's period, then the link with its fresh readings.
  device_->Step(Vec3::Zero(), command_D_);
  const NetworkMasterDevice& d = *device_;
  const TeleopLinkOutput& out =
      link_->Step(MasterSample::FromDevice(d, !d.clutch()), SlaveSample{force_W_, velocity_W_});
  command_D_ = out.force_command_D;

  // 3–4: the slave half and the force models.
  const Vec3 target = out.X_WT_target.translation();
  StepSlaveTick(w, *arm_, static_cast<long>(k), target, out.X_WT_target.linear().col(2));
  const haptics::Pose X_WT = slave.ToolPose();
  for (std::size_t i = 0; i < models.size(); ++i) {
    tick.results[i] =
        reads_from_[i] == i ? models[i].Evaluate(X_WT, w.field) : models[i].FromReadings(tick.results[reads_from_[i]]);
  }
  force_W_ = tick.results[support_.load(std::memory_order_relaxed)].force_W;
  for (int i = 0; i < field_count_; ++i) {
    asked.marked[static_cast<std::size_t>(i)].store(w.field.IsMarked(i), std::memory_order_relaxed);
  }
  const Vec3 tip = X_WT.translation();
  velocity_W_ = (tip - tip_prev_W_) / T;
  tip_prev_W_ = tip;

  TickRecord& rec = tick.record;
  rec.t_s = slave.time_s();
  slave.robot().JointPositions(&rec.q);
  rec.target_W = target;
  rec.tip_W = tip;
  rec.R_WT = X_WT.linear();
  rec.tracking_error_m = (tip - target).norm();
  rec.tool_distance_m = (*tool_distance_)(X_WT, w.field);
  for (int id = 0; id < slave.tissue_count(); ++id)
    rec.penetration_m[static_cast<std::size_t>(id)] = slave.CurrentPenetration(id);
  LiveDeviceTick& dev = tick.device;
  dev.wall_s = wall_s;
  dev.p_DH_m = d.position();
  dev.q_DH = d.orientation();
  dev.v_DH_m_per_s = d.velocity();
  dev.clutch = d.clutch();
  dev.coag = d.coag();
  dev.sent_force_N = d.applied_force();
  dev.gain = d.watchdog().gain();
  dev.state = d.state();
  dev.answers = d.last_command().answers;
  dev.state_age_s = d.state_age_s();
  dev.refused = d.counters().refused_total();
  dev.late_s = late_s;
  dev.profile = profile_index_;
  dev.max_force_N = d.max_force_N();
  dev.latency_ticks = link_->master_to_slave().latency_ticks();
  dev.latency_target_ticks = link_->master_to_slave().latency_target_ticks();
  dev.passivity = link_->config().passivity.controller_enabled;
  dev.passivity_weight = link_->observer().controller_weight();
  dev.passivity_alpha = link_->observer().alpha_N_s_per_m();
  asked.command_N.store(command_D_.norm(), std::memory_order_relaxed);
  asked.gain.store(d.watchdog().gain(), std::memory_order_relaxed);
  tick.model_generation = active_->generation;
  if (k % kSatellitesEveryTicks == 0) HandOverSatellites(k, rec.t_s);
}

void LiveSession::Loop(std::int64_t max_ticks) {
  const double T = SlaveWorld::kStepS;
  LiveTick tick = MakeTick();
  const double t0 = Now();
  double deadline = t0;
  for (std::int64_t k = 1; k <= max_ticks && !stop_.load(std::memory_order_relaxed); ++k) {
    SleepUntil(deadline);
    const double start = Now();
    if (start - deadline > LoopTiming::kResyncPeriods * T) {
      const auto behind = static_cast<std::int64_t>(std::floor((start - deadline) / T));
      timing_.AddSkipped(behind);
      deadline += static_cast<double>(behind) * T;
    }
    Tick(k, start - t0, start - deadline, tick);
    // 5: hand the record over; never wait for the recorder. The slot's vectors have the record's
    // sizes (the ring's prototype), so the copies allocate nothing.
    if (!ring_->ring.TryPush([&tick](LiveTick& slot) noexcept {
          slot.record.t_s = tick.record.t_s;
          std::copy(tick.record.q.begin(), tick.record.q.end(), slot.record.q.begin());
          slot.record.target_W = tick.record.target_W;
          slot.record.tip_W = tick.record.tip_W;
          slot.record.R_WT = tick.record.R_WT;
          slot.record.tracking_error_m = tick.record.tracking_error_m;
          slot.record.tool_distance_m = tick.record.tool_distance_m;
          std::copy(tick.record.penetration_m.begin(), tick.record.penetration_m.end(),
                    slot.record.penetration_m.begin());
          std::copy(tick.results.begin(), tick.results.end(), slot.results.begin());
          slot.device = tick.device;
          slot.model_generation = tick.model_generation;
        })) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
    }
    timing_.Add(deadline, start, Now());
    if (k % kTimingEveryTicks == 0) {
      requests_->timing.TryPush([this](LoopTimingSummary& slot) noexcept { slot = timing_.Summary(); });
    }
    deadline += T;
  }
  world_->slave->Finish();
  done_.store(true, std::memory_order_release);
}

void LiveSession::Record(const LiveTick& tick, LiveResult& result, LiveTickSink* sink,
                         const std::function<void(std::string_view)>& event) {
  RunOutput& out = result.run;
  const TickRecord& rec = tick.record;
  haptics::RunSample sample;
  sample.t_s = rec.t_s;
  sample.p_WTo = rec.tip_W - world_->PulseOffset(rec.t_s);
  sample.R_WT = rec.R_WT;
  sample.tool_distance_m = rec.tool_distance_m;
  const double depth_m = std::max(0.0, -rec.tool_distance_m);
  if (tick.model_generation != rules_generation_) {
    // The rules of the models that computed this tick, and the change said once.
    std::lock_guard<std::mutex> lock(generations_mutex_);
    const Generation& g = generations_[static_cast<std::size_t>(tick.model_generation)];
    unfelt_rules_ = g.rules;
    rules_generation_ = tick.model_generation;
    const LiveModelParameters& p = g.parameters;
    result.model_changes.push_back(ModelChange{rec.t_s, p.aura_m, p.stiffness_N_per_m, p.layout, p.margin_m});
    if (event) {
      event(fmt::format("force models rebuilt at {:.3f} s: layout {}, aura {:g} mm, margin {:g} mm, stiffness {:g} N/m",
                        rec.t_s, haptics::ToString(p.layout), p.aura_m * 1e3, p.margin_m * 1e3, p.stiffness_N_per_m));
    }
  }
  const LiveDeviceTick& link = tick.device;
  if (link.profile != last_profile_ || link.latency_target_ticks != last_latency_ticks_ ||
      link.passivity != last_passivity_) {
    const haptics::DeviceProfile& profile =
        link.profile >= 0 ? haptics::DeviceProfiles()[static_cast<std::size_t>(link.profile)] : config_.device.profile;
    const double latency_s = link.latency_target_ticks * SlaveWorld::kStepS;
    result.link_changes.push_back(LinkChange{rec.t_s, profile.name, link.max_force_N, latency_s, link.passivity});
    if (event) {
      event(
          fmt::format("link changed at {:.3f} s: device profile {} (max {:g} N), latency {:g} ms (one way), passivity "
                      "controller {}",
                      rec.t_s, profile.name, link.max_force_N, latency_s * 1e3, link.passivity ? "on" : "off"));
    }
    last_profile_ = link.profile;
    last_latency_ticks_ = link.latency_target_ticks;
    last_passivity_ = link.passivity;
  }
  for (std::size_t i = 0; i < kinds_.size(); ++i) {
    sample.force_W = tick.results[i].force_W;
    metrics_[i].Add(sample);
    out.models[i].max_contacts = std::max(out.models[i].max_contacts, tick.results[i].contacts);
    out.models[i].unfelt.Add(unfelt_rules_[i], rec.t_s, depth_m, tick.results[i].force_W.norm());
  }
  TrackingStats& tr = out.tracking;
  if (rec.tracking_error_m > tr.max_m) {
    tr.max_m = rec.tracking_error_m;
    tr.max_at_s = rec.t_s;
    tr.max_target_W = rec.target_W;
  }
  if (rec.tracking_error_m > tr.tolerance_m && tr.ticks_beyond++ == 0) tr.first_beyond_s = rec.t_s;
  sum_sq_ += rec.tracking_error_m * rec.tracking_error_m;
  ++out.tick_count;
  out.duration_s = rec.t_s;
  out.hold.final_distance_m = rec.tracking_error_m;

  const LiveDeviceTick& dev = tick.device;
  result.max_sent_force_N = std::max(result.max_sent_force_N, dev.sent_force_N.norm());
  result.clutch_ticks += dev.clutch ? 1 : 0;
  result.coag_ticks += dev.coag ? 1 : 0;
  if (dev.state != last_state_) {
    result.events.push_back(BridgeEvent{rec.t_s, last_state_, dev.state, dev.state_age_s});
    if (event) {
      std::string line;
      switch (dev.state) {
        case BridgeState::kEnabled:
          line = fmt::format("device enabled at {:.3f} s: valid states arrive, the force ramps up over {:g} s", rec.t_s,
                             config_.device.watchdog.enable_ramp_s);
          break;
        case BridgeState::kRamping:
          line = fmt::format(
              "watchdog at {:.3f} s: no valid state for {:.1f} ms (timeout {:g} ms), the force ramps to "
              "zero over {:g} ms",
              rec.t_s, dev.state_age_s * 1e3, config_.device.watchdog.timeout_s * 1e3,
              config_.device.watchdog.ramp_s * 1e3);
          break;
        case BridgeState::kFault:
          line =
              fmt::format("watchdog at {:.3f} s: the force is zero (FAULT) until valid states arrive again", rec.t_s);
          break;
        case BridgeState::kDisabled:
          line = fmt::format("device disabled at {:.3f} s", rec.t_s);
          break;
      }
      event(line);
    }
    last_state_ = dev.state;
  }
  if (sink) sink->Tick(tick);
}

LiveResult LiveSession::Run(LiveTickSink* sink, const std::function<bool()>& stop,
                            const std::function<void(std::string_view)>& event) {
  if (done_.load() || stop_.load()) throw std::logic_error("LiveSession::Run: runs once");
  LiveResult result;
  RunOutput& out = result.run;
  out.scenario_name = scenario_.file.stem().string();
  const ScenarioWorld& w = *world_;
  for (std::size_t j = 0; j < w.model.joints.size(); ++j) {
    out.joint_names.push_back(w.model.joints[j].name);
    if (w.model.joints[j].type != RobotJoint::kFixed) out.movable_joints.push_back(static_cast<int>(j));
  }
  for (int id = 0; id < w.slave->tissue_count(); ++id) out.tissue_names.push_back(w.slave->tissue_name(id));
  for (haptics::ForceModelKind kind : kinds_) out.models.push_back(ModelRun{kind, {}, 0, {}, {}});
  out.tracking.tolerance_m = scenario_.tracking_tolerance_m;
  // A live run has no scripted trajectory to settle at the end of (live_report.h).
  out.hold.until_settled = false;
  out.hold.max_hold_s = 0.0;
  out.hold.settle_tolerance_m = scenario_.settle_tolerance_m;
  result.support = kinds_[support_.load()];
  last_profile_ = profile_index_;
  last_latency_ticks_ = link_->master_to_slave().latency_target_ticks();
  last_passivity_ = link_->config().passivity.controller_enabled;
  running_.store(true);
  if (world_->clicks) world_->clicks->ApplyBeforeRun();
  if (sink) sink->Begin(out);

  const std::int64_t max_ticks = config_.duration_s > 0 ? std::llround(config_.duration_s / SlaveWorld::kStepS)
                                                        : std::numeric_limits<std::int64_t>::max();
  std::thread loop([this, max_ticks] { Loop(max_ticks); });
  if (config_.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = config_.realtime_priority;
    const int e = pthread_setschedparam(loop.native_handle(), SCHED_FIFO, &param);
    result.realtime_priority = e == 0;
    result.scheduling = e == 0 ? fmt::format("SCHED_FIFO priority {}", config_.realtime_priority)
                               : fmt::format("normal (SCHED_FIFO priority {} refused: {})", config_.realtime_priority,
                                             std::strerror(e));
  } else {
    result.scheduling = "normal";
  }

  // Record until the loop is done and the ring is empty. An exception here (a full disk under the
  // sink) stops the loop first, so the thread is always joined.
  const auto drain = [&] {
    int n = 0;
    while (ring_->ring.TryPop([&](const LiveTick& t) { Record(t, result, sink, event); })) ++n;
    CollectModels();
    while (requests_->timing.TryPop([&](const LoopTimingSummary& t) {
      if (sink) sink->Timing(t);
    })) {
    }
    return n;
  };
  try {
    while (true) {
      const bool finished = done_.load(std::memory_order_acquire);
      drain();
      if (finished) break;
      if (stop && stop()) stop_.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  } catch (...) {
    stop_.store(true);
    loop.join();
    throw;
  }
  loop.join();
  drain();

  out.contacts = w.slave->contacts();
  TrackingStats& tr = out.tracking;
  tr.followed = tr.ticks_beyond == 0;
  if (!tr.followed) {
    tr.cause = "a live run: the tip lagged the target the device's motion set (a fast hand, or the watchdog)";
  }
  tr.rms_m = out.tick_count > 0 ? std::sqrt(sum_sq_ / static_cast<double>(out.tick_count)) : 0.0;
  out.hold.hold_s = 0.0;
  out.untouchable_lipschitz = w.field.lipschitz_bound();
  out.untouchable_smoothing_passes = scenario_.field_smoothing_passes;
  if (world_->clicks) out.clicks = world_->clicks->Finish();
  for (std::size_t i = 0; i < kinds_.size(); ++i) out.models[i].metrics = metrics_[i].metrics();

  result.timing = timing_.Summary();
  result.device = device_->counters();
  result.watchdog_trips = device_->watchdog().trips();
  result.final_state = device_->state();
  result.dropped_records = dropped_.load();
  result.master_energy_J = link_->master_energy_J();
  result.profile_refusals = requests_->profile_refusals.load();
  return result;
}

}  // namespace hapnav::sim
