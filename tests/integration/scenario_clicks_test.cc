// untouchable.clicks in a run (sim/scenario/scenario_clicks.h): the bundled scenario
// click_marks_facial_nerve.yaml names no tissue untouchable; one click on the microscope view
// marks the facial nerve, a timed click releases it and a third marks it again. The forces must
// come from exactly that nerve, and change at exactly the ticks the clicks name.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;

fs::path Bundled(const std::string& name) { return fs::path(HAPNAV_SOURCE_DIR) / "scenarios" / (name + ".yaml"); }

struct Runs {
  Scenario clicked;
  RunOutput by_click;
  RunOutput by_label;  // the same scenario with untouchable.labels = [facial_nerve], no clicks
};

const Runs& TheRuns() {
  static const Runs* runs = [] {
    auto* r = new Runs;
    r->clicked = LoadScenario(Bundled("click_marks_facial_nerve"));
    r->by_click = RunScenario(r->clicked);
    Scenario labelled = r->clicked;
    labelled.untouchable.camera.clear();
    labelled.untouchable.clicks.clear();
    labelled.untouchable.labels = {"facial_nerve"};
    r->by_label = RunScenario(labelled);
    return r;
  }();
  return *runs;
}

TEST(ScenarioClicks, EveryClickHitsTheFacialNerve) {
  const Runs& r = TheRuns();
  ASSERT_EQ(r.by_click.clicks.size(), 3u);
  const std::vector<perception::ClickOutcome> expected = {
      perception::ClickOutcome::kMarked, perception::ClickOutcome::kReleased, perception::ClickOutcome::kMarked};
  const std::vector<long> ticks = {0, 950, 1050};
  for (std::size_t i = 0; i < 3; ++i) {
    const ClickRecord& c = r.by_click.clicks[i];
    EXPECT_EQ(c.result.outcome, expected[i]) << DescribeClick(c);
    EXPECT_EQ(c.object_name, "facial_nerve") << DescribeClick(c);
    EXPECT_EQ(c.tick, ticks[i]);
    EXPECT_TRUE(c.result.changed());
  }
  // The release and the re-mark click different pixels of the same object.
  EXPECT_EQ(r.by_click.clicks[0].result.object_id, r.by_click.clicks[2].result.object_id);
  EXPECT_NE(r.by_click.clicks[0].click.u, r.by_click.clicks[2].click.u);
}

// While the clicked nerve is marked, the field is exactly the one untouchable.labels =
// [facial_nerve] builds (the same volume object, the same FromObject options), and the tool's
// poses do not depend on the field: every model's force is the same to the bit. While it is
// released, U is empty and every force is exactly zero.
TEST(ScenarioClicks, ForcesComeFromExactlyTheClickedNerve) {
  const Runs& r = TheRuns();
  ASSERT_EQ(r.by_click.ticks.size(), r.by_label.ticks.size());
  ASSERT_EQ(r.by_click.models.size(), r.by_label.models.size());
  int felt_before = 0, felt_after = 0;
  for (std::size_t m = 0; m < r.by_click.models.size(); ++m) {
    const ModelRun& click = r.by_click.models[m];
    const ModelRun& label = r.by_label.models[m];
    for (std::size_t i = 0; i < r.by_click.ticks.size(); ++i) {
      const long tick = static_cast<long>(i) + 1;  // ticks[i] is tick i + 1
      ASSERT_EQ(r.by_click.ticks[i].tip_W, r.by_label.ticks[i].tip_W) << "tick " << tick;
      const bool released = tick >= 950 && tick < 1050;
      if (released) {
        ASSERT_EQ(click.results[i].force_W.norm(), 0.0) << haptics::ToString(click.kind) << " tick " << tick;
      } else {
        ASSERT_EQ(click.results[i].force_W, label.results[i].force_W)
            << haptics::ToString(click.kind) << " tick " << tick;
      }
      if (click.kind == haptics::ForceModelKind::kMaxNormal && click.results[i].force_W.norm() > 0) {
        (tick < 950 ? felt_before : felt_after) += 1;
      }
    }
  }
  // The nerve is felt on both sides of the released interval (the tool enters the aura at
  // ≈ 0.85 s and stays in it): the clicks switch a force that is there.
  EXPECT_GT(felt_before, 0);
  EXPECT_GT(felt_after, 0);
  const ModelRun& label_mn = r.by_label.models[0];
  ASSERT_EQ(label_mn.kind, haptics::ForceModelKind::kMaxNormal);
  EXPECT_GT(label_mn.results[949 - 1].force_W.norm(), 0.0) << "the nerve is felt the tick before the release";
  EXPECT_GT(label_mn.results[950 - 1].force_W.norm(), 0.0) << "and would be felt at the release tick";
}

// The force points away from the clicked nerve: the tool is above it (+z), so the repulsion's
// vertical part is positive whenever there is one.
TEST(ScenarioClicks, ForcePushesTheToolAwayFromTheNerve) {
  const Runs& r = TheRuns();
  const ModelRun& mn = r.by_click.models[0];
  for (std::size_t i = 0; i < mn.results.size(); ++i) {
    if (mn.results[i].force_W.norm() > 0) {
      ASSERT_GT(mn.results[i].force_W.z(), 0.0) << "tick " << i + 1;
    }
  }
}

TEST(ScenarioClicks, SameScenarioSameClicksAndForces) {
  const Runs& r = TheRuns();
  const RunOutput again = RunScenario(r.clicked);
  ASSERT_EQ(again.clicks.size(), r.by_click.clicks.size());
  for (std::size_t i = 0; i < again.clicks.size(); ++i) {
    EXPECT_EQ(again.clicks[i].result.message, r.by_click.clicks[i].result.message);
  }
  for (std::size_t m = 0; m < again.models.size(); ++m) {
    for (std::size_t i = 0; i < again.ticks.size(); ++i) {
      ASSERT_EQ(again.models[m].results[i].force_W, r.by_click.models[m].results[i].force_W);
    }
  }
}

}  // namespace
}  // namespace hapnav::sim
