#include "apps/live/mouse_master.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hapnav::apps {

void MouseMasterConfig::Validate() const {
  if (!(std::isfinite(period_s) && period_s > 0)) {
    throw std::invalid_argument(fmt::format("MouseMasterConfig: period_s must be finite and > 0, got {}", period_s));
  }
  if (!(std::isfinite(hand_stiffness_N_per_m) && hand_stiffness_N_per_m > 0)) {
    throw std::invalid_argument(fmt::format("MouseMasterConfig: hand_stiffness_N_per_m must be finite and > 0, got {}",
                                            hand_stiffness_N_per_m));
  }
}

MouseMaster::MouseMaster(int bridge_port, const MouseMasterConfig& config) : config_((config.Validate(), config)) {
  client_.emplace(bridge_port, config_.period_s,
                  [this](double, const sim::DeviceClientReceived& received, sim::DeviceStateMessage& state) {
                    Fill(received, state);
                  });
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

void MouseMaster::Fill(const sim::DeviceClientReceived& received, sim::DeviceStateMessage& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  reading_.force_D = received.force_D;
  reading_.state = received.state;
  reading_.commands = received.commands;
  reading_.refused = received.refused;
  const haptics::Vec3 handle = hand_D_ + reading_.force_D / config_.hand_stiffness_N_per_m;
  state.p_DH_m = handle;
  state.v_DH_m_per_s = first_ ? haptics::Vec3::Zero() : haptics::Vec3((handle - previous_D_) / config_.period_s);
  state.clutch = clutch_;
  state.coag = coag_;
  reading_.handle_D = handle;
  first_ = false;
  previous_D_ = handle;
}

}  // namespace hapnav::apps
