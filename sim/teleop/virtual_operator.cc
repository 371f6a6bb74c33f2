#include "sim/teleop/virtual_operator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "haptics/config_check.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

using haptics::RequireField;
constexpr haptics::ConfigCheck RequireParam("OperatorTraits");

bool FiniteAtLeast(double v, double lo) { return std::isfinite(v) && v >= lo; }
bool FinitePositive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void OperatorTraits::Validate() const {
  RequireParam(FiniteAtLeast(hand.mass_kg, 0.0), "hand.mass_kg", "finite and >= 0", hand.mass_kg);
  RequireParam(FinitePositive(hand.stiffness_N_per_m), "hand.stiffness_N_per_m", "finite and > 0",
               hand.stiffness_N_per_m);
  RequireParam(FiniteAtLeast(hand.damping_N_s_per_m, 0.0), "hand.damping_N_s_per_m", "finite and >= 0",
               hand.damping_N_s_per_m);
  tremor.Validate();
  RequireParam(FiniteAtLeast(reaction.delay_s, 0.0) && reaction.delay_s <= 10.0, "reaction.delay_s", "in [0, 10]",
               reaction.delay_s);
  RequireParam(FiniteAtLeast(reaction.threshold_N, 0.0), "reaction.threshold_N", "finite and >= 0",
               reaction.threshold_N);
  RequireParam(std::isfinite(reaction.full_N) && reaction.full_N > reaction.threshold_N, "reaction.full_N",
               "finite and > reaction.threshold_N", reaction.full_N);
  RequireParam(FiniteAtLeast(reaction.retreat_speed_m_per_s, 0.0), "reaction.retreat_speed_m_per_s", "finite and >= 0",
               reaction.retreat_speed_m_per_s);
  RequireParam(FiniteAtLeast(reaction.max_retreat_m, 0.0), "reaction.max_retreat_m", "finite and >= 0",
               reaction.max_retreat_m);
  RequireParam(FinitePositive(reaction.relax_time_s), "reaction.relax_time_s", "finite and > 0", reaction.relax_time_s);
  RequireParam(FinitePositive(nominal_speed_m_per_s), "nominal_speed_m_per_s", "finite and > 0", nominal_speed_m_per_s);
  RequireParam(FiniteAtLeast(min_movement_s, 0.0), "min_movement_s", "finite and >= 0", min_movement_s);
}

void VirtualOperatorConfig::Validate() const {
  RequireField(FinitePositive(period_s), "VirtualOperatorConfig", "period_s", "finite and > 0", period_s);
  params.Validate();
  // The reaction delay line holds D + 1 forces.
  RequireField(params.reaction.delay_s / period_s <= 1e6, "VirtualOperatorConfig", "params.reaction.delay_s",
               "at most 1e6 periods", params.reaction.delay_s);
  static_cast<void>(MinimumJerkPath(start_D, targets, params.nominal_speed_m_per_s, params.min_movement_s));
}

VirtualOperator::VirtualOperator(const VirtualOperatorConfig& config)
    : config_((config.Validate(), config)),
      path_(config_.start_D, config_.targets, config_.params.nominal_speed_m_per_s, config_.params.min_movement_s),
      tremor_(config_.params.tremor, config_.params.seed) {
  delay_ticks_ = static_cast<int>(std::lround(config_.params.reaction.delay_s / config_.period_s));
  delay_line_.assign(static_cast<std::size_t>(delay_ticks_) + 1, Vec3::Zero());
  relax_factor_ = std::exp(-config_.period_s / config_.params.reaction.relax_time_s);
}

const Vec3& VirtualOperator::Step(const Vec3& p_DH, const Vec3& v_DH, const Vec3& applied_force_D) noexcept {
  const double T = config_.period_s;
  const OperatorTraits& op = config_.params;
  const bool force_ok = applied_force_D.allFinite();
  const bool handle_ok = p_DH.allFinite() && v_DH.allFinite();
  if (!force_ok || !handle_ok) ++bad_inputs_;

  // Reaction delay line: slot n mod (D + 1) holds F(n − D − 1) until overwritten with F(n), so the
  // slot of n + 1 holds F(n − D) — read it after writing F(n).
  const std::size_t size = delay_line_.size();
  delay_line_[static_cast<std::size_t>(ticks_) % size] = force_ok ? applied_force_D : Vec3::Zero();
  delayed_force_ = delay_line_[static_cast<std::size_t>(ticks_ + 1) % size];

  gain_ = 0.0;
  if (op.reaction.enabled) {
    const double felt = delayed_force_.norm();
    gain_ = std::clamp((felt - op.reaction.threshold_N) / (op.reaction.full_N - op.reaction.threshold_N), 0.0, 1.0);
  }
  const double rate = 1.0 - gain_;

  const Vec3 previous_offset = offset_;
  if (gain_ > 0.0) {
    offset_ += (gain_ * op.reaction.retreat_speed_m_per_s * T / delayed_force_.norm()) * delayed_force_;
    const double length = offset_.norm();
    if (length > op.reaction.max_retreat_m) offset_ *= op.reaction.max_retreat_m / length;
  } else {
    offset_ *= relax_factor_;
  }
  const Vec3 offset_velocity = (offset_ - previous_offset) / T;

  const double t = static_cast<double>(ticks_) * T;
  Vec3 tremor_v;
  tremor_.Evaluate(t, tremor_p_, tremor_v);
  const PathState path = path_.Evaluate(phase_s_);
  intent_p_ = path.p + offset_ + tremor_p_;
  intent_v_ = rate * path.v + offset_velocity + tremor_v;

  if (handle_ok) {
    hand_force_ = op.hand.stiffness_N_per_m * (intent_p_ - p_DH) + op.hand.damping_N_s_per_m * (intent_v_ - v_DH);
  } else {
    hand_force_.setZero();
  }

  phase_s_ += rate * T;
  ++ticks_;
  return hand_force_;
}

haptics::MasterDeviceConfig WithHandMass(haptics::MasterDeviceConfig device, const HandImpedance& hand) {
  RequireField(FiniteAtLeast(hand.mass_kg, 0.0), "WithHandMass", "hand.mass_kg", "finite and >= 0", hand.mass_kg);
  device.profile.handle_mass_kg += hand.mass_kg;
  return device;
}

}  // namespace hapnav::sim
