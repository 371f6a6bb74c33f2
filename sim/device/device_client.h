#pragma once
// A master device's side of the bridge's contract (docs/device.md "The message contract") on a
// thread of its own, over loopback: every period it reads the bridge's commands waiting (the
// newest counts), asks its source for the state to send, and sends it to 127.0.0.1:`port`. The
// live window's mouse master (apps/live/mouse_master.h) and the replay of a recording
// (sim/live/replay_master.h) are device clients; so is scripts/device_client.py, in Python.
//
// The thread sleeps to absolute deadlines (CLOCK_MONOTONIC) one period apart; after a stall of
// more than 50 ms it restarts the schedule from now rather than send a burst.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

#include "haptics/geometry_types.h"
#include "sim/device/device_messages.h"

namespace hapnav::sim {

/// What the client has received from the bridge so far.
struct DeviceClientReceived {
  haptics::Vec3 force_D = haptics::Vec3::Zero();  ///< the newest servo_cf.force, N, D
  BridgeState state = BridgeState::kDisabled;     ///< the newest operating_state
  std::int64_t commands = 0;                      ///< commands received
  std::int64_t refused = 0;                       ///< datagrams from the bridge that did not parse
};

class DeviceClient {
 public:
  /// Fills `state` (pose, velocity, buttons) to send at `t_s`, s on the client's clock since it
  /// started; seq and t are the client's. Called on the client's thread, once per period.
  using Source = std::function<void(double t_s, const DeviceClientReceived& received, DeviceStateMessage& state)>;

  /// Starts sending to 127.0.0.1:`bridge_port` every `period_s` from a socket of its own. Throws
  /// std::invalid_argument for a period that is not finite and > 0, std::system_error when no
  /// socket can be made.
  DeviceClient(int bridge_port, double period_s, Source source);
  /// Stops the thread and joins it.
  ~DeviceClient();
  DeviceClient(const DeviceClient&) = delete;
  DeviceClient& operator=(const DeviceClient&) = delete;

 private:
  void Run();

  double period_s_;
  Source source_;
  std::atomic<bool> stop_{false};
  struct Link;  // the socket and the bridge's address
  std::unique_ptr<Link> link_;
  std::thread thread_;
};

}  // namespace hapnav::sim
