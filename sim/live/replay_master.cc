#include "sim/live/replay_master.h"

#include <stdexcept>
#include <utility>

namespace hapnav::sim {

ReplayMaster::ReplayMaster(RecordedHand hand, int bridge_port, double period_s)
    : hand_(std::move(hand)), period_s_(period_s) {
  if (hand_.rows.empty()) throw std::invalid_argument("ReplayMaster: " + hand_.file.string() + " has no rows");
  client_.emplace(bridge_port, period_s,
                  [this](double t_s, const DeviceClientReceived& received, DeviceStateMessage& state) {
                    Fill(t_s, received, state);
                  });
}

void ReplayMaster::Fill(double t_s, const DeviceClientReceived& received, DeviceStateMessage& state) noexcept {
  std::size_t i = row_.load(std::memory_order_relaxed);
  if (received.commands > 0) {
    if (!start_s_) start_s_ = t_s;
    i = hand_.IndexAt(hand_.rows.front().t_s + (t_s - *start_s_) + period_s_, i);
  }
  const RecordedHandRow& r = hand_.rows[i];
  state.p_DH_m = r.p_DH_m;
  state.q_DH = r.q_DH;
  state.v_DH_m_per_s = r.v_DH_m_per_s;
  state.clutch = r.clutch;
  state.coag = r.coag;
  row_.store(i, std::memory_order_relaxed);
}

}  // namespace hapnav::sim
