#pragma once
// A recording's hand as the master (docs/live.md "Replaying a recording"): a device client of the
// session's bridge over loopback (sim/device/device_client.h), as the live window's mouse master
// is, that sends the recorded handle pose, velocity and buttons (sim/live/recorded_hand.h) timed
// by the recorded t. So the loop sees one kind of device, with its watchdog, clamping and mapping.
//
// Timing: the replay's clock starts when the first command comes back (the loop's first tick
// that read one of its states); until then it sends the first row. At e s on that clock it sends
// the row the loop's next tick should read: the last with t ≤ t_first + e + T (T the period), so
// the loop's tick n + 1 reads row n or n − 1 (the client's and the loop's phases are free). After
// the last row it holds the last, so the watchdog never fires for want of states.

#include <atomic>
#include <cstddef>
#include <optional>

#include "sim/device/device_client.h"
#include "sim/live/recorded_hand.h"

namespace hapnav::sim {

class ReplayMaster {
 public:
  /// Starts sending `hand` to the bridge on 127.0.0.1:`bridge_port` every `period_s`. Throws what
  /// DeviceClient throws; std::invalid_argument for a hand without rows.
  ReplayMaster(RecordedHand hand, int bridge_port, double period_s = 1e-3);
  /// Stops the client's thread.
  ~ReplayMaster() = default;
  ReplayMaster(const ReplayMaster&) = delete;
  ReplayMaster& operator=(const ReplayMaster&) = delete;

  const RecordedHand& hand() const noexcept { return hand_; }
  /// The row sent last (any thread).
  std::size_t row() const noexcept { return row_.load(std::memory_order_relaxed); }

 private:
  void Fill(double t_s, const DeviceClientReceived& received, DeviceStateMessage& state) noexcept;

  RecordedHand hand_;
  double period_s_;
  std::optional<double> start_s_;  // the client's thread only
  std::atomic<std::size_t> row_{0};
  std::optional<DeviceClient> client_;  // last: started once the rest is built, stopped first
};

}  // namespace hapnav::sim
