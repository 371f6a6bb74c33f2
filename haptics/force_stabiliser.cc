#include "haptics/force_stabiliser.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

constexpr haptics::ConfigCheck Require("ForceStabiliserConfig");

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void ForceStabiliserConfig::Validate() const {
  Require(Positive(period_s), "period_s", "finite and > 0", period_s);
  Require(Positive(coupling.stiffness_N_per_m), "coupling.stiffness_N_per_m", "finite and > 0",
          coupling.stiffness_N_per_m);
  Require(std::isfinite(coupling.damping_N_s_per_m) && coupling.damping_N_s_per_m >= 0.0, "coupling.damping_N_s_per_m",
          "finite and >= 0", coupling.damping_N_s_per_m);
  Require(Positive(coupling.proxy_mass_kg), "coupling.proxy_mass_kg", "finite and > 0", coupling.proxy_mass_kg);
  Require(Positive(low_pass.cutoff_Hz), "low_pass.cutoff_Hz", "finite and > 0", low_pass.cutoff_Hz);
  Require(Positive(rate_limit.rate_N_per_s), "rate_limit.rate_N_per_s", "finite and > 0", rate_limit.rate_N_per_s);
}

ForceStabiliser::ForceStabiliser(const ForceStabiliserConfig& config) : config_(config) {
  config_.Validate();
  low_pass_a_ = -std::expm1(-2.0 * std::numbers::pi * config_.low_pass.cutoff_Hz * config_.period_s);
}

void ForceStabiliser::Reset() noexcept {
  proxy_placed_ = false;
  x_p_.setZero();
  v_p_.setZero();
  filtered_.setZero();
  output_.setZero();
  fault_ = false;
}

const Vec3& ForceStabiliser::Update(const Vec3& model_force_N, const Vec3& device_position_m,
                                    const Vec3& device_velocity_m_per_s) noexcept {
  const bool coupled = config_.coupling.enabled;
  fault_ = !model_force_N.allFinite() ||
           (coupled && (!device_position_m.allFinite() || !device_velocity_m_per_s.allFinite()));
  if (fault_) return Faulted();
  const double T = config_.period_s;

  Vec3 force = model_force_N;
  if (coupled) {
    const VirtualCouplingConfig& c = config_.coupling;
    if (!proxy_placed_) {
      x_p_ = device_position_m;
      v_p_ = device_velocity_m_per_s;
      proxy_placed_ = true;
    }
    const double k = c.stiffness_N_per_m;
    const double b = c.damping_N_s_per_m;
    const double m = c.proxy_mass_kg;
    v_p_ = (m * v_p_ + T * (model_force_N + k * (device_position_m - x_p_) + b * device_velocity_m_per_s)) /
           (m + T * b + T * T * k);
    x_p_ += T * v_p_;
    force = k * (x_p_ - device_position_m) + b * (v_p_ - device_velocity_m_per_s);
  }
  if (config_.low_pass.enabled) {
    filtered_ += low_pass_a_ * (force - filtered_);
    force = filtered_;
  }
  if (config_.rate_limit.enabled) {
    const Vec3 change = force - output_;
    const double step = config_.rate_limit.rate_N_per_s * T;
    const double n = change.norm();
    if (n > step) force = output_ + change * (step / n);
  }
  // Finite inputs can still overflow in the coupling (absurd magnitudes): the same fault.
  if (!force.allFinite()) return Faulted();
  output_ = force;
  return output_;
}

const Vec3& ForceStabiliser::Faulted() noexcept {
  const std::int64_t count = fault_count_ + 1;
  Reset();
  fault_ = true;
  fault_count_ = count;
  return output_;
}

}  // namespace hapnav::haptics
