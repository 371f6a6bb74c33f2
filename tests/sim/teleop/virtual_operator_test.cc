#include "sim/teleop/virtual_operator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptics/master_device.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

constexpr double T = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An operator without tremor or reaction: only the intent and the hand impedance.
VirtualOperatorConfig Calm(const Vec3& start, std::vector<PathTarget> targets = {}) {
  VirtualOperatorConfig c;
  c.start_D = start;
  c.targets = std::move(targets);
  c.params.tremor.rms_m = 0.0;
  c.params.reaction.enabled = false;
  return c;
}

// A device with no Coulomb friction and an ideal encoder (touch's mass and viscous friction), the
// hand's mass added: linear handle dynamics.
haptics::MasterDeviceConfig IdealDevice(const HandImpedance& hand) {
  haptics::MasterDeviceConfig d;
  d.profile.coulomb_friction_N = 0.0;
  d.profile.encoder_resolution_m = 0.0;
  return WithHandMass(d, hand);
}

void RunTicks(VirtualOperator& op, haptics::MasterDevice& device, int ticks) {
  for (int n = 0; n < ticks; ++n) {
    const Vec3& hand = op.Step(device.true_position(), device.true_velocity(), device.applied_force());
    device.Step(hand, Vec3::Zero());  // the device is disabled: it renders no force
  }
}

TEST(VirtualOperator, HandImpedanceSettlesTheHandleAtTheIntent) {
  // Handle at the device centre, intent 10 mm away. With F_hand = K_h·e + B_h·ė and the hand's mass
  // on the handle (m = 0.045 + 0.1 kg), e decays like exp(−(B_h + b)/(2m)·t) = exp(−10.4 t): after
  // 3 s below 1e-2 m·e^{−31} ≈ 3e-16 m (the sampled force changes the rate by O(K·T/B) ≈ 3 %).
  const VirtualOperatorConfig c = Calm(Vec3(0.01, 0.0, 0.0));
  VirtualOperator op(c);
  haptics::MasterDevice device(IdealDevice(c.params.hand));
  RunTicks(op, device, 3000);
  EXPECT_NEAR((device.true_position() - Vec3(0.01, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(device.true_velocity().norm(), 0.0, 1e-7);

  // With touch's Coulomb friction (f_c = 0.05 N) the handle sticks wherever |F_hand| ≤ f_c, i.e.
  // within f_c/K_h = 0.25 mm of the intent, at rest (the stick–slip law gives v = 0 exactly).
  haptics::MasterDevice rough(WithHandMass(haptics::MasterDeviceConfig{}, c.params.hand));
  VirtualOperator op2(c);
  RunTicks(op2, rough, 3000);
  EXPECT_EQ(rough.true_velocity(), Vec3::Zero());
  const double band = rough.config().profile.coulomb_friction_N / c.params.hand.stiffness_N_per_m;
  EXPECT_LE((rough.true_position() - Vec3(0.01, 0, 0)).norm(), band * (1 + 1e-9));
}

TEST(VirtualOperator, HandleFollowsTheMinimumJerkIntentWithinTheImpedanceBound) {
  // The tracking error e = x_i − x obeys m·ë + (B_h + b)·ė + K_h·e = m·a_i + b·v_i (from the handle
  // dynamics m·ẍ = F_hand − b·ẋ), from e = 0 at rest. For this underdamped second-order system
  // |e| ≤ ‖h‖₁·sup|m·a_i + b·v_i|, with the L1 norm of its impulse response
  // ‖h‖₁ = coth(π·ζ/(2√(1 − ζ²)))/K_h, ζ = (B_h + b)/(2√(K_h·m)); the min-jerk peaks are
  // |a| ≤ (10/√3)·D/T² and |v| ≤ 1.875·D/T. The 1 kHz sampling holds the hand force over each
  // period, a half-period lag that costs K_h·T/2 = 0.1 N·s/m of the 3 N·s/m damping: a few % on
  // ζ and on the bound, covered by a factor 1.2.
  const Vec3 start(0.0, 0.0, 0.0), goal(0.02, 0.0, 0.0);
  const VirtualOperatorConfig c = Calm(start, {PathTarget{goal, 1.0, 0.0}});
  VirtualOperator op(c);
  haptics::MasterDevice device(IdealDevice(c.params.hand));
  const double m = device.config().profile.handle_mass_kg;
  const double b = device.config().profile.viscous_friction_N_s_per_m;
  const double K = c.params.hand.stiffness_N_per_m, B = c.params.hand.damping_N_s_per_m + b;
  const double zeta = B / (2 * std::sqrt(K * m));
  const double l1 = 1.0 / std::tanh(std::numbers::pi * zeta / (2 * std::sqrt(1 - zeta * zeta))) / K;
  const double D = 0.02, Tm = 1.0;
  const double bound = 1.2 * l1 * (m * 10 / std::sqrt(3.0) * D / (Tm * Tm) + b * 1.875 * D / Tm);
  double worst = 0.0;
  for (int n = 0; n < 2500; ++n) {
    const Vec3& hand = op.Step(device.true_position(), device.true_velocity(), device.applied_force());
    worst = std::max(worst, (op.intent_position() - device.true_position()).norm());
    device.Step(hand, Vec3::Zero());
  }
  EXPECT_LE(worst, bound);
  EXPECT_GT(worst, 0.0);
  EXPECT_TRUE(op.finished());
  // 1.5 s after the end the error has decayed by e^{−10.4·1.5} ≈ 2e-7 from ≤ the bound.
  EXPECT_NEAR((device.true_position() - goal).norm(), 0.0, 1e-6 * bound + 1e-12);
}

TEST(VirtualOperator, ReactionToFeltForceStartsAfterTheDelay) {
  VirtualOperatorConfig c;
  c.start_D = Vec3::Zero();
  c.targets = {PathTarget{Vec3(0.05, 0, 0), 2.0, 0.0}};
  c.params.tremor.rms_m = 0.0;
  VirtualOperator felt(c), unfelt(c);
  const int D = felt.reaction_delay_ticks();
  ASSERT_EQ(D, 150);             // 0.15 s at 1 kHz
  const int n0 = 100, n1 = 400;  // the device pushes 2 N along −x from tick n0 to n1
  const Vec3 push(-2.0, 0.0, 0.0);
  const double relax = std::exp(-T / c.params.reaction.relax_time_s);
  Vec3 offset_at_release = Vec3::Zero();
  for (int n = 0; n < 1000; ++n) {
    const Vec3 force = (n >= n0 && n < n1) ? push : Vec3::Zero();
    const double phase_before = felt.phase_s();
    const Vec3 offset_before = felt.retreat_offset();
    felt.Step(Vec3::Zero(), Vec3::Zero(), force);
    unfelt.Step(Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
    if (n < n0 + D) {
      // Not yet: the same operator as one that felt nothing, bit for bit.
      ASSERT_EQ(felt.reaction_gain(), 0.0) << n;
      ASSERT_EQ(felt.phase_s(), unfelt.phase_s()) << n;
      ASSERT_EQ(felt.hand_force(), unfelt.hand_force()) << n;
    } else if (n < n1 + D) {
      // 2 N ≥ F_full = 1.5 N: full reaction — the phase halts, the hand yields along the force.
      ASSERT_EQ(felt.reaction_gain(), 1.0) << n;
      ASSERT_EQ(felt.phase_s(), phase_before) << n;
      const Vec3 step = felt.retreat_offset() - offset_before;
      if (felt.retreat_offset().norm() < c.params.reaction.max_retreat_m) {
        ASSERT_NEAR((step - c.params.reaction.retreat_speed_m_per_s * T * Vec3(-1, 0, 0)).norm(), 0.0, 1e-18) << n;
      }
      offset_at_release = felt.retreat_offset();
    } else {
      // The force is gone (seen D ticks late): the phase runs again and the offset relaxes.
      ASSERT_EQ(felt.reaction_gain(), 0.0) << n;
      ASSERT_NEAR((felt.retreat_offset() - relax * offset_before).norm(), 0.0, 1e-18) << n;
    }
  }
  // It retreated for n1 − n0 = 300 ticks at 10 mm/s: 3 mm along the force, within max_retreat_m.
  EXPECT_NEAR(offset_at_release.x(), -0.003, 1e-15);
  EXPECT_LT(felt.phase_s(), unfelt.phase_s());
}

TEST(VirtualOperator, PartialForceSlowsAndDisabledReactionIgnoresIt) {
  VirtualOperatorConfig c;
  c.targets = {PathTarget{Vec3(0.05, 0, 0), 2.0, 0.0}};
  c.params.tremor.rms_m = 0.0;
  c.params.reaction.delay_s = 0.0;  // D = 0: the force of this tick
  VirtualOperator op(c);
  op.Step(Vec3::Zero(), Vec3::Zero(), Vec3(0, 1.0, 0));  // halfway from 0.5 N to 1.5 N
  EXPECT_DOUBLE_EQ(op.reaction_gain(), 0.5);
  EXPECT_DOUBLE_EQ(op.phase_s(), 0.5 * T);
  c.params.reaction.enabled = false;
  VirtualOperator deaf(c);
  deaf.Step(Vec3::Zero(), Vec3::Zero(), Vec3(0, 3.0, 0));
  EXPECT_EQ(deaf.reaction_gain(), 0.0);
  EXPECT_EQ(deaf.phase_s(), T);
}

TEST(VirtualOperator, TremorRidesOnTheIntent) {
  VirtualOperatorConfig c;
  c.targets = {PathTarget{Vec3(0.02, 0, 0), 1.0, 0.0}};
  c.params.seed = 77;
  VirtualOperator op(c);
  const PhysiologicalTremor tremor(c.params.tremor, 77);
  for (int n = 0; n < 500; ++n) {
    const double phase = op.phase_s();
    op.Step(Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
    Vec3 x, v;
    tremor.Evaluate(n * T, x, v);
    const Vec3 path = op.path().Evaluate(phase).p;
    // x_i = p_path + o + x_tremor, o = 0 without force; sums of ≤ 0.02 m: a few ε·0.02.
    ASSERT_NEAR((op.intent_position() - path - x).norm(), 0.0, 1e-17) << n;
    ASSERT_EQ(op.tremor_displacement(), x);
  }
}

TEST(VirtualOperator, NonFiniteInputsAreCountedAndSafe) {
  VirtualOperator op(Calm(Vec3(0.01, 0, 0)));
  EXPECT_EQ(op.Step(Vec3(kNaN, 0, 0), Vec3::Zero(), Vec3::Zero()), Vec3::Zero());
  op.Step(Vec3::Zero(), Vec3::Zero(), Vec3(kNaN, 0, 0));  // read as zero
  EXPECT_TRUE(op.hand_force().allFinite());
  EXPECT_EQ(op.bad_inputs(), 2);
}

TEST(VirtualOperator, WithHandMassAddsToTheHandle) {
  const haptics::MasterDeviceConfig d = WithHandMass(haptics::MasterDeviceConfig{}, HandImpedance{0.25, 200, 3});
  EXPECT_DOUBLE_EQ(d.profile.handle_mass_kg, 0.045 + 0.25);
  EXPECT_THROW(WithHandMass(haptics::MasterDeviceConfig{}, HandImpedance{-1.0, 200, 3}), std::invalid_argument);
}

TEST(VirtualOperator, ValidateNamesTheBadField) {
  auto expect_field = [](const VirtualOperatorConfig& c, const std::string& field) {
    try {
      VirtualOperator op(c);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  VirtualOperatorConfig c;
  c.period_s = 0.0;
  expect_field(c, "period_s");
  c = {};
  c.params.hand.stiffness_N_per_m = 0.0;
  expect_field(c, "hand.stiffness_N_per_m");
  c = {};
  c.params.hand.damping_N_s_per_m = -1.0;
  expect_field(c, "hand.damping_N_s_per_m");
  c = {};
  c.params.reaction.full_N = 0.5;  // not above the threshold
  expect_field(c, "reaction.full_N");
  c = {};
  c.params.reaction.delay_s = kNaN;
  expect_field(c, "reaction.delay_s");
  c = {};
  c.params.reaction.relax_time_s = 0.0;
  expect_field(c, "reaction.relax_time_s");
  c = {};
  c.params.tremor.components = 0;
  expect_field(c, "components");
  c = {};
  c.params.nominal_speed_m_per_s = -0.1;
  expect_field(c, "nominal_speed_m_per_s");
  c = {};
  c.targets = {PathTarget{Vec3(kNaN, 0, 0)}};
  expect_field(c, "targets[0].p_D");
}

}  // namespace
}  // namespace hapnav::sim
