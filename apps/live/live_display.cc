#include "apps/live/live_display.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hapnav::apps {

Rgb GreenToRed(double fraction) {
  const float a = static_cast<float>(std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 1.0);
  return Rgb{0.2f + 0.8f * a, 0.9f - 0.7f * a, 0.2f};
}

ForceHistory::ForceHistory(int models, int samples, int bin_ticks)
    : models_(models), samples_(samples), bin_ticks_(bin_ticks) {
  if (models < 1 || samples < 2 || bin_ticks < 1) {
    throw std::invalid_argument("ForceHistory: needs models >= 1, samples >= 2 and bin_ticks >= 1");
  }
  values_.assign(static_cast<std::size_t>(models), std::vector<float>(static_cast<std::size_t>(samples), 0.0f));
  bin_max_.assign(static_cast<std::size_t>(models), 0.0f);
}

void ForceHistory::Add(double t_s, const std::vector<haptics::ForceResult>& results) {
  const std::size_t n = std::min(results.size(), bin_max_.size());
  for (std::size_t m = 0; m < n; ++m)
    bin_max_[m] = std::max(bin_max_[m], static_cast<float>(results[m].force_W.norm()));
  if (++in_bin_ < bin_ticks_) return;
  for (std::size_t m = 0; m < bin_max_.size(); ++m) {
    values_[m][static_cast<std::size_t>(next_)] = bin_max_[m];
    bin_max_[m] = 0.0f;
  }
  in_bin_ = 0;
  next_ = (next_ + 1) % samples_;
  count_ = std::min(count_ + 1, samples_);
  newest_t_s_ = t_s;
}

float ForceHistory::max_N() const {
  float top = 0.0f;
  for (const std::vector<float>& v : values_) top = std::max(top, *std::max_element(v.begin(), v.end()));
  return top;
}

void ContactLog::Add(double t_s, const std::vector<double>& penetration_m) {
  const std::size_t n = std::min(penetration_m.size(), in_contact_.size());
  for (std::size_t i = 0; i < n; ++i) {
    const bool now = penetration_m[i] > 0.0;
    if (now) depth_[i] = std::max(depth_[i], penetration_m[i]);
    if (now == in_contact_[i]) continue;
    in_contact_[i] = now;
    events_.push_back(ContactEvent{t_s, static_cast<int>(i), now, now ? penetration_m[i] : depth_[i]});
    if (!now) depth_[i] = 0.0;
  }
}

}  // namespace hapnav::apps
