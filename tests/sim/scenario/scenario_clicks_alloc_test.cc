// Timed clicks in the 1 kHz loop allocate nothing beyond the click marker's message (docs/design.md §10;
// sim/scenario/scenario_clicks.h): a tick without a click allocates nothing, a tick with one click
// allocates once (perception::ClickMarker::Click appends its message into one reserved string).
// Built into its own executable: the allocation counter replaces the global operator new.

#include <gtest/gtest.h>

#include <filesystem>

#include "haptics/analytic_fields.h"
#include "haptics/untouchable_field.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_clicks.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::sim {
namespace {

using test::CountAllocations;

TEST(ScenarioClicksAllocations, ATimedClickAllocatesOnlyTheMarkersMessage) {
  const Scenario s =
      LoadScenario(std::filesystem::path(HAPNAV_SOURCE_DIR) / "scenarios" / "click_marks_facial_nerve.yaml");
  haptics::UntouchableField field;
  // Any field stands in for the clicked object's here: only the toggling is measured.
  const auto stand_in = std::make_shared<haptics::SphereField>(haptics::Vec3::Zero(), 1e-3);
  const ScenarioAnatomy anatomy = LoadScenarioAnatomy(s);
  std::unique_ptr<ScenarioClicks> clicks = MakeScenarioClicks(
      s, anatomy, field, [&](int id) { return field.AddObject(stand_in, "object " + std::to_string(id)); });
  ASSERT_TRUE(clicks);
  clicks->ApplyBeforeRun();
  ASSERT_EQ(field.marked_count(), 1);
  long quiet = -1, release = -1;
  {
    CountAllocations counter;
    for (long k = 1; k < 950; ++k) clicks->ApplyAtTick(k);
    quiet = counter.count();
  }
  {
    CountAllocations counter;
    clicks->ApplyAtTick(950);
    release = counter.count();
  }
  EXPECT_EQ(quiet, 0);
  EXPECT_EQ(release, 1);
  EXPECT_EQ(field.marked_count(), 0);
  for (long k = 951; k <= 1050; ++k) clicks->ApplyAtTick(k);
  EXPECT_EQ(field.marked_count(), 1);
  EXPECT_EQ(clicks->Finish().size(), 3u);
}

}  // namespace
}  // namespace hapnav::sim
