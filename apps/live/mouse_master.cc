#include "apps/live/mouse_master.h"

#include <time.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "sim/device/message_parser.h"
#include "sim/device/udp_socket.h"

namespace hapnav::apps {
namespace {

double Now() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

struct MouseMaster::Link {
  explicit Link(int port) : socket("127.0.0.1", 0), bridge(sim::UdpSocket::Peer("127.0.0.1", port)) {}
  sim::UdpSocket socket;
  sim::UdpPeer bridge;
};

void MouseMasterConfig::Validate() const {
  if (!(std::isfinite(period_s) && period_s > 0)) {
    throw std::invalid_argument(fmt::format("MouseMasterConfig: period_s must be finite and > 0, got {}", period_s));
  }
  if (!(std::isfinite(hand_stiffness_N_per_m) && hand_stiffness_N_per_m > 0)) {
    throw std::invalid_argument(fmt::format("MouseMasterConfig: hand_stiffness_N_per_m must be finite and > 0, got {}",
                                            hand_stiffness_N_per_m));
  }
}

MouseMaster::MouseMaster(int bridge_port, const MouseMasterConfig& config)
    : config_((config.Validate(), config)), bridge_port_(bridge_port) {
  link_ = std::make_unique<Link>(bridge_port_);
  thread_ = std::thread([this] { Run(); });
}

MouseMaster::~MouseMaster() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void MouseMaster::SetHand(const haptics::Vec3& p_hand_D, bool clutch, bool coag) {
  std::lock_guard<std::mutex> lock(mutex_);
  hand_D_ = p_hand_D;
  clutch_ = clutch;
  coag_ = coag;
}

MouseMaster::Reading MouseMaster::reading() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reading_;
}

void MouseMaster::Run() {
  const double t0 = Now();
  double next = t0;
  std::array<char, sim::kMaxDatagramBytes> buffer{};
  sim::DeviceStateMessage state;
  haptics::Vec3 previous_D = haptics::Vec3::Zero();
  bool first = true;
  while (!stop_.load(std::memory_order_relaxed)) {
    // The bridge's answers since the last send: the newest force counts.
    sim::UdpPeer from;
    long n = 0;
    while ((n = link_->socket.Receive(buffer, from)) >= 0) {
      sim::DeviceCommandMessage command;
      sim::RefusalDetail why;
      const bool ok = static_cast<std::size_t>(n) <= buffer.size() &&
                      sim::ParseDeviceCommand(std::string_view(buffer.data(), static_cast<std::size_t>(n)), command,
                                              why) == sim::Refusal::kNone;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!ok) {
        ++reading_.refused;
        continue;
      }
      reading_.force_D = command.force_N;
      reading_.state = command.operating_state;
      ++reading_.commands;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const haptics::Vec3 handle = hand_D_ + reading_.force_D / config_.hand_stiffness_N_per_m;
      state.p_DH_m = handle;
      state.v_DH_m_per_s = first ? haptics::Vec3::Zero() : haptics::Vec3((handle - previous_D) / config_.period_s);
      state.clutch = clutch_;
      state.coag = coag_;
      reading_.handle_D = handle;
    }
    first = false;
    previous_D = state.p_DH_m;
    ++state.seq;
    state.t_s = Now() - t0;
    const std::size_t bytes = sim::EncodeDeviceState(state, buffer);
    link_->socket.Send(std::span<const char>(buffer.data(), bytes), link_->bridge);
    next += config_.period_s;
    const double now = Now();
    if (next < now - 0.05) next = now;  // fell far behind (a stalled machine): restart the schedule
    timespec ts;
    ts.tv_sec = static_cast<time_t>(std::floor(next));
    ts.tv_nsec = static_cast<long>((next - std::floor(next)) * 1e9);
    if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
}

}  // namespace hapnav::apps
