#pragma once
// The clicks of `untouchable.clicks` in a run (paper §3-2: set, release and re-define untouchable
// regions by clicking a snapshot of the surgical field). Everything costly happens before the
// run: the view of `untouchable.camera` is rendered at the pose of time 0, labelled and linked to
// the volume's objects (sim/scenario/scenario_view.h), and the winner of every clicked region gets an
// untouchable field — unmarked unless untouchable.labels / objects marked it already. In the
// loop a click is perception::ClickMarker::Click: a label lookup and UntouchableField::Toggle
// (O(1)), plus the result's message (the marker's one allocation).
//
// Timing: clicks without `t` are applied in file order before the first tick. A click with
// `t` is applied at the start of tick k = round(t / 1 ms) (before that tick's step and force
// evaluation), so tick k is the first whose force reads the new field; several clicks of one
// tick in file order. Deterministic: no clock is read.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "haptics/untouchable_field.h"
#include "perception/click_marker.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_view.h"

namespace hapnav::sim {

/// What one click of the scenario did.
struct ClickRecord {
  ClickSpec click;
  long tick = 0;                   ///< 0: before the run; else the tick it was applied at
  perception::ClickResult result;  ///< outcome, region, object, message
  std::string object_name;         ///< the (leading) object's name, "" when none
};

/// The scenario's clicks, ready to apply.
class ScenarioClicks {
 public:
  /// `view` must carry a voxel map (a scenario with a volume). `field_for_object(id)` returns the
  /// UntouchableField index of volume object `id`, adding an unmarked field when it has none; it
  /// is called once per distinct winner of a clicked region, here and never later. Throws what
  /// ClickMarker throws, std::invalid_argument when `view` has no voxel map.
  ScenarioClicks(const Scenario& scenario, ScenarioView view, haptics::UntouchableField& field,
                 const std::function<int(int object_id)>& field_for_object);

  /// Applies the clicks without `t`, in file order.
  void ApplyBeforeRun();
  /// Applies the timed clicks of tick `k`; ticks must come in increasing order. Nothing but the
  /// marker's message allocates (the records are reserved).
  void ApplyAtTick(long k);

  /// Every click applied so far, in the order applied (only tick and result filled in).
  const std::vector<ClickRecord>& records() const { return records_; }
  /// After the run: the records with their clicks and object names, moved out.
  std::vector<ClickRecord> Finish();
  const ScenarioView& view() const { return *view_; }

 private:
  void Apply(std::size_t click, long tick);

  std::unique_ptr<ScenarioView> view_;  // the marker refers to its map
  std::unique_ptr<perception::ClickMarker> marker_;
  std::vector<ClickSpec> clicks_;    // untouchable.clicks, file order
  std::vector<std::size_t> before_;  // indices into clicks_
  std::vector<std::size_t> timed_;   // by tick, file order within a tick
  std::size_t next_timed_ = 0;
  std::vector<ClickRecord> records_;       // reserved; `click` filled in by Finish
  std::vector<std::size_t> record_click_;  // per record, its index into clicks_
};

/// The scenario's clicks on the view of untouchable.camera (PerceiveScenario on `anatomy`, in the
/// scenario's style), or null when it has none. Throws what PerceiveScenario and ScenarioClicks throw.
std::unique_ptr<ScenarioClicks> MakeScenarioClicks(const Scenario& scenario, const ScenarioAnatomy& anatomy,
                                                   haptics::UntouchableField& field,
                                                   const std::function<int(int object_id)>& field_for_object);

/// "pixel (u, v) at t = 1.2 s: …" — the line `hapnav run` prints on stderr per click.
std::string DescribeClick(const ClickRecord& record);

/// "marked", "released", "background", "empty_space", "no_winner", "no_field".
const char* ToString(perception::ClickOutcome outcome);

}  // namespace hapnav::sim
