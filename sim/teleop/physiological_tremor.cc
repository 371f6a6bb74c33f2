#include "sim/teleop/physiological_tremor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "haptics/config_check.h"
#include "sim/teleop/random.h"

namespace hapnav::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

constexpr haptics::ConfigCheck Require("TremorConfig");

}  // namespace

void TremorConfig::Validate() const {
  Require(std::isfinite(rms_m) && rms_m >= 0.0, "rms_m", "finite and >= 0", rms_m);
  Require(std::isfinite(low_Hz) && low_Hz > 0.0, "low_Hz", "finite and > 0", low_Hz);
  Require(std::isfinite(high_Hz) && high_Hz > low_Hz, "high_Hz", "finite and > low_Hz", high_Hz);
  Require(components >= 1 && components <= kMaxComponents, "components", "in [1, 8]", components);
}

PhysiologicalTremor::PhysiologicalTremor(const TremorConfig& config, std::uint64_t seed) : config_(config) {
  config_.Validate();
  const int n = config_.components;
  amplitude_m_ = config_.rms_m * std::sqrt(2.0 / n);
  const double width = (config_.high_Hz - config_.low_Hz) / n;
  SplitMix64 rng(seed);
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < n; ++i) {
      frequency_Hz_[Index(axis, i)] =
          rng.Uniform(config_.low_Hz + (i + 0.1) * width, config_.low_Hz + (i + 0.9) * width);
      phase_rad_[Index(axis, i)] = rng.Uniform(0.0, kTwoPi);
    }
  }
}

void PhysiologicalTremor::Evaluate(double t_s, haptics::Vec3& displacement_m,
                                   haptics::Vec3& velocity_m_per_s) const noexcept {
  displacement_m.setZero();
  velocity_m_per_s.setZero();
  if (amplitude_m_ == 0.0) return;
  for (int axis = 0; axis < 3; ++axis) {
    double x = 0.0;
    double v = 0.0;
    for (int i = 0; i < config_.components; ++i) {
      const double omega = kTwoPi * frequency_Hz_[Index(axis, i)];
      const double angle = omega * t_s + phase_rad_[Index(axis, i)];
      x += std::sin(angle);
      v += omega * std::cos(angle);
    }
    displacement_m[axis] = amplitude_m_ * x;
    velocity_m_per_s[axis] = amplitude_m_ * v;
  }
}

}  // namespace hapnav::sim
