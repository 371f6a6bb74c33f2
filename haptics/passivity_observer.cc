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

PassivityObserver::PassivityObserver(const PassivityObserverConfig& config) : config_(config) { config_.Validate(); }

void PassivityObserver::Reset() noexcept {
  energy_J_ = 0.0;
  min_energy_J_ = 0.0;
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
    if (config_.controller_enabled && predicted < 0.0 &&
        speed2 >= config_.min_speed_m_per_s * config_.min_speed_m_per_s) {
      const double alpha = std::min(-predicted / (T * speed2), config_.max_damping_N_s_per_m);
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
