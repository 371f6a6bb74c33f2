// Unfelt contacts in the Bullet world (haptics/unfelt_contact.h): the bundled shaft scenario
// (scenarios/shaft_on_trigeminal.yaml: the horizontal tool lowered onto the trigeminal nerve, its
// shaft about 1 mm into the nerve for the last half second) run with the paper's cube26 layout,
// whose satellites leave the shaft bare between its ends and its middle, and with 128 Fibonacci
// satellites, which cover it; and the run's counts are what the rule says over its own ticks.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "haptics/unfelt_contact.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::ForceModelKind;
using haptics::LayoutKind;

// The shaft scenario with `layout` (aura and margin as the file gives them) and max_normal alone.
Scenario ShaftScenario(LayoutKind layout, int count) {
  Scenario s = LoadScenario(fs::path(HAPNAV_SOURCE_DIR) / "scenarios/shaft_on_trigeminal.yaml");
  s.haptics.layout.kind = layout;
  s.haptics.layout.count = count;
  s.models = {ForceModelKind::kMaxNormal};
  return s;
}

// The tool sinks into the nerve for the last ~0.5 s of the run (the approach ends 1.5 mm below the
// nerve's top, then holds 0.1 s): hundreds of ticks in contact. 100 is a floor well below that.
constexpr long kFewestContactTicks = 100;

// Where the shaft meets the nerve (17 mm up the 45 mm shaft from the tip), cube26 has no
// satellite: its side satellites stand at the shaft's middle (22.5 mm) and its ends, and the
// nearest, mid-shaft ones are about 4.3 mm from the nerve's axis (the nerve, radius 1.5 mm, runs
// obliquely, 8.5 : 3 in x : y), 2.8 mm outside it, with roots 2.9 mm outside: no satellite or stalk
// reads the nerve, max_normal's force is zero, and every tick in contact is unfelt.
TEST(UnfeltContacts, Cube26LeavesTheShaftOnTheTrigeminalNerveUnfelt) {
  const RunOutput r = RunScenario(ShaftScenario(LayoutKind::kCube26, 26));
  ASSERT_EQ(r.models.size(), 1u);
  const haptics::UnfeltContactCount& u = r.models[0].unfelt;
  EXPECT_GE(u.contact_ticks, kFewestContactTicks);
  EXPECT_EQ(u.unfelt_ticks, u.contact_ticks);
  EXPECT_EQ(r.models[0].metrics.peak_N, 0.0);
  // The deepest unfelt tick is the run's deepest contact.
  double deepest = 0.0;
  for (const TickRecord& t : r.ticks) deepest = std::max(deepest, -t.tool_distance_m);
  EXPECT_EQ(u.deepest_unfelt_m, deepest);
  ASSERT_TRUE(u.first_unfelt_s.has_value());
  // The first unfelt tick is the first tick in contact.
  for (const TickRecord& t : r.ticks) {
    if (t.tool_distance_m < 0.0) {
      EXPECT_EQ(*u.first_unfelt_s, t.t_s);
      break;
    }
  }
}

// 128 Fibonacci satellites over the aura stand about 2.6 mm apart (its ≈ 870 mm² over 128), closer
// than the 3 mm nerve is thick: a satellite rooted near the crossing faces the nerve within the
// layout's angular gap, and max_normal feels every tick in contact — the count must be zero
// (tests/stability/coverage_test.cc: 128 satellites feel every crossing of a 2.5 mm nerve).
TEST(UnfeltContacts, DenseFibonacciFeelsEveryTickOfTheShaftInTheNerve) {
  const RunOutput r = RunScenario(ShaftScenario(LayoutKind::kFibonacci, 128));
  ASSERT_EQ(r.models.size(), 1u);
  const haptics::UnfeltContactCount& u = r.models[0].unfelt;
  EXPECT_GE(u.contact_ticks, kFewestContactTicks);
  EXPECT_EQ(u.unfelt_ticks, 0);
  EXPECT_EQ(u.deepest_unfelt_m, 0.0);
  EXPECT_FALSE(u.first_unfelt_s.has_value());
}

// The run's counts are the rule applied to its own records, tick by tick, for every model: the
// same function (UnfeltContactRule) of the tick's tool_distance and the model's |F|, with the
// model's mapping, margin and aura.
TEST(UnfeltContacts, TheRunsCountsAreTheRuleOverItsTicks) {
  Scenario s = LoadScenario(fs::path(HAPNAV_SOURCE_DIR) / "scenarios/facial_nerve_head_on.yaml");
  s.models.clear();  // all seven
  const RunOutput r = RunScenario(s);
  for (const ModelRun& m : r.models) {
    const haptics::UnfeltContactRule rule = haptics::UnfeltContactRule::For(haptics::MakeForceModel(m.kind, s.haptics));
    long contact = 0, unfelt = 0;
    for (std::size_t i = 0; i < r.ticks.size(); ++i) {
      const double d = -r.ticks[i].tool_distance_m;
      if (!(d > 0)) continue;
      ++contact;
      // Unfelt exactly when |F| < ½ g(m + δ + d).
      const double owed =
          s.haptics.mapping((m.kind == ForceModelKind::kSurfaceSum || m.kind == ForceModelKind::kSurfaceMean ||
                             m.kind == ForceModelKind::kTipProbe)
                                ? d
                                : s.haptics.margin_m + s.haptics.layout.aura_m + d);
      EXPECT_DOUBLE_EQ(rule.OwedForce_N(d), owed) << haptics::ToString(m.kind);
      unfelt += m.results[i].force_W.norm() < 0.5 * owed ? 1 : 0;
    }
    EXPECT_EQ(m.unfelt.contact_ticks, contact) << haptics::ToString(m.kind);
    EXPECT_EQ(m.unfelt.unfelt_ticks, unfelt) << haptics::ToString(m.kind);
  }
  // The head-on approach does reach the nerve: the check above is not vacuous.
  EXPECT_GT(r.models.front().unfelt.contact_ticks, 0);
}

}  // namespace
}  // namespace hapnav::sim
