#include "haptics/passivity_observer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

constexpr haptics::ConfigCheck Require("PassivityObserverConfig");

}  // namespace

void PassivityObserverConfig::Validate() const {
  Require(std::isfinite(period_s) && period_s > 0.0, "period_s", "finite and > 0", period_s);
  Require(!std::isnan(max_damping_N_s_per_m) && max_damping_N_s_per_m > 0.0, "max_damping_N_s_per_m",
          "> 0 (+inf allowed)", max_damping_N_s_per_m);
  Require(std::isfinite(min_speed_m_per_s) && min_speed_m_per_s > 0.0, "min_speed_m_per_s", "finite and > 0",
          min_speed_m_per_s);
}

PassivityObserver::PassivityObserver(const PassivityObserverConfig& config) : config_(config) {
  config_.Validate();
  weight_ = config_.controller_enabled ? 1.0 : 0.0;
}

void PassivityObserver::SetController(bool enabled, int ramp_periods) noexcept {
  if (enabled && !config_.controller_enabled) reference_J_ = std::min(energy_J_, 0.0);
  config_.controller_enabled = enabled;
  weight_step_ = ramp_periods > 1 ? 1.0 / ramp_periods : 1.0;
}

void PassivityObserver::SetMaxDamping(double max_damping_N_s_per_m) noexcept {
  if (max_damping_N_s_per_m > 0.0) config_.max_damping_N_s_per_m = max_damping_N_s_per_m;
}

void PassivityObserver::Reset() noexcept {
  energy_J_ = 0.0;
  min_energy_J_ = 0.0;
  reference_J_ = 0.0;
  alpha_ = 0.0;
  controller_energy_J_ = 0.0;
  output_.setZero();
  fault_ = false;
}

void PassivityObserver::Observe(const Vec3& applied_force_N, const Vec3& velocity_m_per_s) noexcept {
  const double dE = -config_.period_s * applied_force_N.dot(velocity_m_per_s);
  fault_ = !applied_force_N.allFinite() || !velocity_m_per_s.allFinite() || !std::isfinite(dE);
  if (fault_) {
    ++fault_count_;
    return;
  }
  energy_J_ += dE;
  min_energy_J_ = std::min(min_energy_J_, energy_J_);
}

const Vec3& PassivityObserver::Control(const Vec3& force_N, const Vec3& velocity_m_per_s) noexcept {
  alpha_ = 0.0;
  fault_ = !force_N.allFinite() || !velocity_m_per_s.allFinite();
  if (!fault_) {
    output_ = force_N;
    const double T = config_.period_s;
    const double speed2 = velocity_m_per_s.squaredNorm();
    const double predicted = energy_J_ - T * force_N.dot(velocity_m_per_s);
    // The weight steps toward 1 (on) or 0 (off): a switch ramps the damping in or out.
    const double target = config_.controller_enabled ? 1.0 : 0.0;
    weight_ = weight_ < target ? std::min(target, weight_ + weight_step_) : std::max(target, weight_ - weight_step_);
    if (weight_ > 0.0 && predicted < reference_J_ && speed2 >= config_.min_speed_m_per_s * config_.min_speed_m_per_s) {
      const double alpha = weight_ * std::min((reference_J_ - predicted) / (T * speed2), config_.max_damping_N_s_per_m);
      const Vec3 damped = force_N - alpha * velocity_m_per_s;
      if (std::isfinite(alpha) && damped.allFinite()) {
        alpha_ = alpha;
        output_ = damped;
        controller_energy_J_ += T * alpha * speed2;
      } else {
        fault_ = true;
      }
    }
  }
  if (fault_) {
    ++fault_count_;
    output_.setZero();
  }
  return output_;
}

}  // namespace hapnav::haptics
