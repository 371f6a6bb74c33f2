#pragma once
// The live window's virtual master device (docs/live.md "The mouse master"): the mouse and
// keyboard move a virtual handle, and a thread of its own speaks for it to the session's network
// device bridge over loopback, exactly as a real device's adapter would (sim/device/device_messages.h:
// measured_cp, measured_cv and buttons out at 1 kHz, servo_cf and operating_state back). So the
// session sees one kind of device, whichever moves it.
//
// The client's thread and socket are sim/device/device_client.h.
//
// The hand and the handle: the window sets where the hand puts the handle, p_hand (D, m); the
// handle sent is p_DH = p_hand + F_D / k_hand, the last force received yielding against a hand
// of stiffness k_hand, so a push of the virtual wall moves the handle back as it would move a
// real handle in a relaxed grip. Its velocity is the backward difference over the send period.
// The handle's orientation is the identity (the tool axis is the scenario's).

#include <cstdint>
#include <mutex>
#include <optional>

#include "haptics/geometry_types.h"
#include "sim/device/device_client.h"
#include "sim/device/device_messages.h"

namespace hapnav::apps {

struct MouseMasterConfig {
  double period_s = 1e-3;                 ///< send period, s (the bridge's 1 kHz)
  double hand_stiffness_N_per_m = 300.0;  ///< k_hand, > 0: 1 N moves the handle 3.3 mm
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

class MouseMaster {
 public:
  /// Starts sending to 127.0.0.1:`bridge_port` from a socket of its own. Throws
  /// std::invalid_argument for a bad config and std::system_error when no socket can be made.
  MouseMaster(int bridge_port, const MouseMasterConfig& config = {});
  /// Stops the thread and joins it.
  ~MouseMaster() = default;
  MouseMaster(const MouseMaster&) = delete;
  MouseMaster& operator=(const MouseMaster&) = delete;

  /// The hand (the window's thread): where it puts the handle, D, m; the clutch and coag buttons.
  void SetHand(const haptics::Vec3& p_hand_D, bool clutch, bool coag);
  /// The newest command received: the force (D, N), the bridge's state; and the handle last sent.
  struct Reading {
    haptics::Vec3 force_D = haptics::Vec3::Zero();
    haptics::Vec3 handle_D = haptics::Vec3::Zero();
    sim::BridgeState state = sim::BridgeState::kDisabled;
    std::int64_t commands = 0;  ///< commands received so far
    std::int64_t refused = 0;   ///< datagrams from the bridge that did not parse
  };
  Reading reading() const;

 private:
  // The client's thread, each period: the state to send from the hand and the newest force.
  void Fill(const sim::DeviceClientReceived& received, sim::DeviceStateMessage& state);

  MouseMasterConfig config_;
  mutable std::mutex mutex_;  // guards hand_, clutch_, coag_ and reading_ (not the session's thread)
  haptics::Vec3 hand_D_ = haptics::Vec3::Zero();
  bool clutch_ = false, coag_ = false;
  Reading reading_;
  haptics::Vec3 previous_D_ = haptics::Vec3::Zero();  // the client's thread only
  bool first_ = true;
  std::optional<sim::DeviceClient> client_;  // last: started once the rest is built, stopped first
};

}  // namespace hapnav::apps
