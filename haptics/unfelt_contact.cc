#include "haptics/unfelt_contact.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

constexpr ConfigCheck Require("UnfeltContactRule");

}  // namespace

UnfeltContactRule::UnfeltContactRule(MappingFunction mapping, double margin_m, double aura_m)
    : mapping_(std::move(mapping)), margin_m_(margin_m), aura_m_(aura_m) {
  Require.NonNegative("margin", margin_m);
  Require.NonNegative("aura", aura_m);
}

UnfeltContactRule UnfeltContactRule::For(const ForceModel& model) {
  return UnfeltContactRule(model.mapping(), model.margin_m(), model.satellites().aura_m);
}

double UnfeltContactRule::OwedForce_N(double depth_m) const noexcept {
  if (!(depth_m > 0.0)) return 0.0;
  return mapping_(margin_m_ + aura_m_ + depth_m);
}

bool UnfeltContactRule::Unfelt(double depth_m, double force_N) const noexcept {
  if (!(depth_m > 0.0)) return false;
  return !(force_N >= kFeltFraction * OwedForce_N(depth_m));
}

void UnfeltContactCount::Add(const UnfeltContactRule& rule, double t_s, double depth_m, double force_N) noexcept {
  if (!(depth_m > 0.0)) return;
  ++contact_ticks;
  if (!rule.Unfelt(depth_m, force_N)) return;
  ++unfelt_ticks;
  if (depth_m > deepest_unfelt_m) deepest_unfelt_m = depth_m;
  if (!first_unfelt_s) first_unfelt_s = t_s;
}

}  // namespace hapnav::haptics
