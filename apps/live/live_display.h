#pragma once
// What the live window shows of the run, kept on the thread that records it (the window's:
// sim/live/live_session.h, LiveTickSink) from the ticks as they arrive: each model's force
// magnitude over the last seconds, the contact events, the latest tick and the loop's timing.
// No OpenGL here: the window draws it (apps/live/live_workstation.h).

#include <cstdint>
#include <string>
#include <vector>

#include "haptics/force_model.h"
#include "sim/live/live_tick.h"
#include "sim/live/loop_timing.h"

namespace hapnav::apps {

/// Each model's |F| over a sliding window, one sample per `bin_ticks` ticks: the largest |F| of
/// the bin's ticks (so a one-tick peak still shows). A ring per model, read in time order.
class ForceHistory {
 public:
  /// `models` ≥ 1, `samples` ≥ 2 kept per model, `bin_ticks` ≥ 1. Throws std::invalid_argument.
  ForceHistory(int models, int samples, int bin_ticks);
  /// One tick's results, one per model (ForceModel order).
  void Add(double t_s, const std::vector<haptics::ForceResult>& results);
  int models() const { return models_; }
  int samples() const { return samples_; }
  /// Samples stored so far (≤ samples()).
  int count() const { return count_; }
  /// Model m's samples as a ring: `values(m)[(offset() + i) % samples()]` is the i-th oldest of
  /// count() (ImGui::PlotLines's values and values_offset).
  const std::vector<float>& values(int model) const { return values_[static_cast<std::size_t>(model)]; }
  int offset() const { return count_ < samples_ ? 0 : next_; }
  /// The time of the newest sample, s (0 before any).
  double newest_t_s() const { return newest_t_s_; }
  /// The time the whole ring spans when full, s (samples × bin, at 1 ms a tick).
  double span_s() const { return samples_ * bin_ticks_ * 1e-3; }
  /// The largest sample now stored over all models, N.
  float max_N() const;

 private:
  int models_, samples_, bin_ticks_;
  std::vector<std::vector<float>> values_;
  std::vector<float> bin_max_;
  int in_bin_ = 0, next_ = 0, count_ = 0;
  double newest_t_s_ = 0.0;
};

/// A colour from green (`fraction` ≤ 0) to red (≥ 1), linearly between, as 0–1 RGB: the tool's
/// tip by the force sent and the satellites by their penetration (docs/live.md).
struct Rgb {
  float r = 0, g = 0, b = 0;
};
Rgb GreenToRed(double fraction);

/// A contact of the tool with a tissue collider beginning or ending (the contact monitor's
/// penetration crossing zero), as `hapnav run` reports contacts.
struct ContactEvent {
  double t_s = 0.0;
  int tissue = 0;        ///< SlaveWorld tissue id
  bool begins = true;    ///< false: the contact ends
  double depth_m = 0.0;  ///< the deepest penetration of the contact so far (at its end), m
};

/// The contact events of the run so far, from each tick's penetrations.
class ContactLog {
 public:
  explicit ContactLog(int tissues)
      : in_contact_(static_cast<std::size_t>(tissues), false), depth_(in_contact_.size()) {}
  void Add(double t_s, const std::vector<double>& penetration_m);
  const std::vector<ContactEvent>& events() const { return events_; }
  bool in_contact(int tissue) const { return in_contact_[static_cast<std::size_t>(tissue)]; }

 private:
  std::vector<bool> in_contact_;
  std::vector<double> depth_;
  std::vector<ContactEvent> events_;
};

}  // namespace hapnav::apps
