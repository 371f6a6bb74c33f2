#pragma once
// Clicks on the live window's microscope view (paper §3-2; docs/live.md "The view"): the
// perception path of `hapnav click` — the view's regions from colour and depth, each region's
// clear winner in the 2D–3D voxel map (sim/scenario/scenario_view.h RegionWinner) — with the
// toggle itself done by the session's loop at its next tick (LiveSession::RequestToggle), since
// the untouchable field is the haptic thread's. Before the run every region's winner gets a field
// (LiveSession::AddObjectField), so any object in view can be marked.
//
// The picture shown: the view with its region borders, the regions whose winner is marked as of
// the loop's last tick tinted (perception::TintRegions).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/live/live_session.h"
#include "sim/scenario/scenario_view.h"

namespace hapnav::apps {

class ViewClicks {
 public:
  /// `view` must carry a voxel map (a scenario with a label volume) and outlive this;
  /// `session` not yet running. Adds a field for each region's winner. Throws what
  /// LiveSession::AddObjectField throws.
  ViewClicks(const sim::ScenarioView& view, sim::LiveSession& session);

  /// A click on column u, row v of the view (inside it): asks the loop to toggle the winner's
  /// field and says what it asked, or why nothing happens (background, empty space, no clear winner).
  std::string Click(int u, int v);

  /// Whether the regions' marked state changed since the last Picture.
  bool Changed() const;
  /// The view with its borders and its marked regions tinted (CV_8UC3).
  cv::Mat Picture();

  /// The field index of region `id`'s winner, −1 when it has none.
  int field_of_region(int id) const { return field_of_region_[static_cast<std::size_t>(id)]; }

 private:
  std::vector<bool> MarkedRegions() const;

  const sim::ScenarioView& view_;
  sim::LiveSession& session_;
  cv::Mat bordered_;
  std::vector<int> winner_of_region_;  // by region id, 0: none
  std::vector<int> field_of_region_;   // by region id, −1: none
  std::vector<bool> shown_;            // the tint of the last Picture, by region id
};

}  // namespace hapnav::apps
