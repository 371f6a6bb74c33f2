#include "sim/device/device_client.h"

#include <time.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "sim/device/message_parser.h"
#include "sim/device/udp_socket.h"

namespace hapnav::sim {
namespace {

double Now() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

struct DeviceClient::Link {
  explicit Link(int port) : socket("127.0.0.1", 0), bridge(UdpSocket::Peer("127.0.0.1", port)) {}
  UdpSocket socket;
  UdpPeer bridge;
};

DeviceClient::DeviceClient(int bridge_port, double period_s, Source source)
    : period_s_(period_s), source_(std::move(source)) {
  if (!(std::isfinite(period_s) && period_s > 0)) {
    throw std::invalid_argument(fmt::format("DeviceClient: period_s must be finite and > 0, got {}", period_s));
  }
  link_ = std::make_unique<Link>(bridge_port);
  thread_ = std::thread([this] { Run(); });
}

DeviceClient::~DeviceClient() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void DeviceClient::Run() {
  const double t0 = Now();
  double next = t0;
  std::array<char, kMaxDatagramBytes> buffer{};
  DeviceStateMessage state;
  DeviceClientReceived received;
  while (!stop_.load(std::memory_order_relaxed)) {
    // The bridge's answers since the last send: the newest force counts.
    UdpPeer from;
    long n = 0;
    while ((n = link_->socket.Receive(buffer, from)) >= 0) {
      DeviceCommandMessage command;
      RefusalDetail why;
      if (static_cast<std::size_t>(n) > buffer.size() ||
          ParseDeviceCommand(std::string_view(buffer.data(), static_cast<std::size_t>(n)), command, why) !=
              Refusal::kNone) {
        ++received.refused;
        continue;
      }
      received.force_D = command.force_N;
      received.state = command.operating_state;
      ++received.commands;
    }
    const double t = Now() - t0;
    source_(t, received, state);
    ++state.seq;
    state.t_s = t;
    const std::size_t bytes = EncodeDeviceState(state, buffer);
    link_->socket.Send(std::span<const char>(buffer.data(), bytes), link_->bridge);
    next += period_s_;
    const double now = Now();
    if (next < now - 0.05) next = now;  // fell far behind (a stalled machine): restart the schedule
    timespec ts;
    ts.tv_sec = static_cast<time_t>(std::floor(next));
    ts.tv_nsec = static_cast<long>((next - std::floor(next)) * 1e9);
    if (ts.tv_nsec >= 1000000000L) ts.tv_nsec = 999999999L;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
}

}  // namespace hapnav::sim
