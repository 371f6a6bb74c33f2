#include "apps/live/view_clicks.h"

#include <stdexcept>

#include <fmt/format.h>

#include "perception/region_images.h"

namespace hapnav::apps {

ViewClicks::ViewClicks(const sim::ScenarioView& view, sim::LiveSession& session) : view_(view), session_(session) {
  if (!view.map)
    throw std::invalid_argument("ViewClicks: the view has no voxel map (the scenario has no label volume)");
  const int regions = view.regions.region_count();
  winner_of_region_.assign(static_cast<std::size_t>(regions) + 1, 0);
  field_of_region_.assign(static_cast<std::size_t>(regions) + 1, -1);
  for (int r = 1; r <= regions; ++r) {
    const int winner = sim::RegionWinner(view, r);
    winner_of_region_[static_cast<std::size_t>(r)] = winner;
    if (winner > 0) field_of_region_[static_cast<std::size_t>(r)] = session.AddObjectField(winner);
  }
  bordered_ = perception::DrawRegionBorders(view.view.colour, view.regions.labels);
}

std::string ViewClicks::Click(int u, int v) {
  const cv::Mat& labels = view_.regions.labels;
  if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows) {
    throw std::out_of_range(
        fmt::format("ViewClicks::Click: pixel ({}, {}) outside the {}x{} view", u, v, labels.cols, labels.rows));
  }
  const int region = view_.regions.RegionAt(u, v);
  if (region == 0) return fmt::format("pixel ({}, {}): background, no region: nothing changes", u, v);
  const int object = winner_of_region_[static_cast<std::size_t>(region)];
  const int field = field_of_region_[static_cast<std::size_t>(region)];
  if (object == 0 || field < 0) {
    const perception::RegionLink& link = view_.map->link(region);
    return fmt::format("pixel ({}, {}): region {} {}: nothing changes", u, v, region,
                       link.objects.empty() ? "meets no object (empty space)" : "has no clear winner");
  }
  const bool marked = session_.IsMarked(field);
  if (!session_.RequestToggle(field)) {
    return fmt::format("pixel ({}, {}): region {}: too many clicks waiting for the loop; try again", u, v, region);
  }
  return fmt::format("pixel ({}, {}): region {} -> object {} ({}): {} at the next haptic tick", u, v, region, object,
                     view_.ObjectName(object), marked ? "released" : "marked untouchable");
}

std::vector<bool> ViewClicks::MarkedRegions() const {
  std::vector<bool> marked(field_of_region_.size(), false);
  for (std::size_t r = 1; r < field_of_region_.size(); ++r) {
    marked[r] = field_of_region_[r] >= 0 && session_.IsMarked(field_of_region_[r]);
  }
  return marked;
}

bool ViewClicks::Changed() const { return shown_.empty() || MarkedRegions() != shown_; }

cv::Mat ViewClicks::Picture() {
  shown_ = MarkedRegions();
  return perception::TintRegions(bordered_, view_.regions.labels, shown_);
}

}  // namespace hapnav::apps
