#include "sim/scenario/scenario_clicks.h"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

namespace hapnav::sim {

const char* ToString(perception::ClickOutcome outcome) {
  switch (outcome) {
    case perception::ClickOutcome::kMarked:
      return "marked";
    case perception::ClickOutcome::kReleased:
      return "released";
    case perception::ClickOutcome::kBackground:
      return "background";
    case perception::ClickOutcome::kEmptySpace:
      return "empty_space";
    case perception::ClickOutcome::kNoWinner:
      return "no_winner";
    case perception::ClickOutcome::kNoField:
      return "no_field";
  }
  return "unknown";
}

ScenarioClicks::ScenarioClicks(const Scenario& s, ScenarioView view, haptics::UntouchableField& field,
                               const std::function<int(int)>& field_for_object)
    : view_(std::make_unique<ScenarioView>(std::move(view))) {
  if (!view_->map) throw std::invalid_argument("ScenarioClicks: " + s.file.string() + ": the view has no voxel map");
  const perception::VoxelMap& map = *view_->map;
  // Winners first (a marker without fields decides them), then a field for each clicked one.
  std::unordered_map<int, int> field_of_object;
  {
    haptics::UntouchableField none;
    const perception::ClickMarker probe(map, none, {});
    for (const ClickSpec& c : s.untouchable.clicks) {
      const int region = map.regions.RegionAt(c.u, c.v);
      const int winner = region ? probe.winner(region) : 0;
      if (winner && !field_of_object.count(winner)) field_of_object[winner] = field_for_object(winner);
    }
  }
  marker_ = std::make_unique<perception::ClickMarker>(map, field, field_of_object);
  clicks_ = s.untouchable.clicks;
  for (std::size_t i = 0; i < clicks_.size(); ++i) (clicks_[i].timed ? timed_ : before_).push_back(i);
  std::stable_sort(timed_.begin(), timed_.end(),
                   [this](std::size_t a, std::size_t b) { return clicks_[a].tick < clicks_[b].tick; });
  // Every record is made in place: ClickRecord's strings stay empty (no allocation) until Finish.
  records_.reserve(clicks_.size());
  record_click_.reserve(clicks_.size());
}

void ScenarioClicks::Apply(std::size_t click, long tick) {
  ClickRecord& r = records_.emplace_back();
  record_click_.push_back(click);
  r.tick = tick;
  r.result = marker_->Click(clicks_[click].u, clicks_[click].v);  // the message: the one allocation
}

void ScenarioClicks::ApplyBeforeRun() {
  for (std::size_t c : before_) Apply(c, 0);
}

void ScenarioClicks::ApplyAtTick(long k) {
  while (next_timed_ < timed_.size() && clicks_[timed_[next_timed_]].tick <= k) Apply(timed_[next_timed_++], k);
}

std::vector<ClickRecord> ScenarioClicks::Finish() {
  for (std::size_t i = 0; i < records_.size(); ++i) {
    records_[i].click = clicks_[record_click_[i]];
    records_[i].object_name = view_->ObjectName(records_[i].result.object_id);
  }
  record_click_.clear();
  return std::move(records_);
}

std::unique_ptr<ScenarioClicks> MakeScenarioClicks(const Scenario& s, const ScenarioAnatomy& anatomy,
                                                   haptics::UntouchableField& field,
                                                   const std::function<int(int)>& field_for_object) {
  if (s.untouchable.clicks.empty()) return nullptr;
  return std::make_unique<ScenarioClicks>(s, PerceiveScenario(s, anatomy, s.untouchable.camera), field,
                                          field_for_object);
}

std::string DescribeClick(const ClickRecord& r) {
  const perception::ClickResult& res = r.result;
  const std::string when =
      r.tick == 0 ? "before the run" : fmt::format("at t = {:g} s (tick {})", r.tick * 1e-3, r.tick);
  std::string what;
  switch (res.outcome) {
    case perception::ClickOutcome::kMarked:
    case perception::ClickOutcome::kReleased:
      what = fmt::format("region {} → object {} ({}, {:.0f} % of the region's object pixels) {}", res.region_id,
                         res.object_id, r.object_name, 100.0 * res.share,
                         res.outcome == perception::ClickOutcome::kMarked ? "marked untouchable" : "released");
      break;
    case perception::ClickOutcome::kBackground:
      what = "background (no region): nothing changed";
      break;
    case perception::ClickOutcome::kEmptySpace:
      what = fmt::format("region {} meets no object of the volume (empty space): nothing changed", res.region_id);
      break;
    case perception::ClickOutcome::kNoWinner:
      what = fmt::format("region {} has no clear winner (object {} {} holds {:.0f} %): nothing changed", res.region_id,
                         res.object_id, r.object_name, 100.0 * res.share);
      break;
    case perception::ClickOutcome::kNoField:
      what = fmt::format("region {} shows object {} ({}), which has no field: nothing changed", res.region_id,
                         res.object_id, r.object_name);
      break;
  }
  return fmt::format("click ({}, {}) {}: {}", r.click.u, r.click.v, when, what);
}

}  // namespace hapnav::sim
