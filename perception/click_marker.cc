#include "perception/click_marker.h"

#include <cmath>
#include <stdexcept>

#include "haptics/config_check.h"

namespace hapnav::perception {
namespace {

// Messages are appended into one reserved string: the click's only allocation (the numbers'
// std::to_string temporaries fit the small-string buffer).
void AppendWhere(std::string* out, int u, int v, int region_id) {
  out->reserve(192);
  out->append("Click: pixel (").append(std::to_string(u)).append(", ").append(std::to_string(v)).append(")");
  if (region_id != 0) out->append(" region ").append(std::to_string(region_id));
}

}  // namespace

void ClickConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("ClickConfig");
  Require(min_share > 0.5 && min_share <= 1.0, "min_share", "in (0.5, 1]", min_share);
  Require(min_pixels >= 1, "min_pixels", ">= 1", min_pixels);
}

ClickMarker::ClickMarker(const VoxelMap& map, haptics::UntouchableField& field,
                         const std::unordered_map<int, int>& field_of_object, const ClickConfig& config)
    : map_(map), field_(field), config_(config) {
  config_.Validate();
  std::vector<int> table(static_cast<std::size_t>(map.object_count) + 1, -1);
  for (const auto& [object_id, index] : field_of_object) {
    if (object_id < 1 || object_id > map.object_count) {
      throw std::invalid_argument("ClickMarker: object id " + std::to_string(object_id) + " outside [1, " +
                                  std::to_string(map.object_count) + "]");
    }
    if (index < 0 || index >= field.object_count()) {
      throw std::invalid_argument("ClickMarker: field index " + std::to_string(index) + " of object " +
                                  std::to_string(object_id) + " outside [0, " + std::to_string(field.object_count()) +
                                  ")");
    }
    table[static_cast<std::size_t>(object_id)] = index;
  }
  decisions_.reserve(map.links.size());
  for (const RegionLink& link : map.links) {
    Decision d{ClickOutcome::kEmptySpace, 0, -1, 0.0};
    if (!link.objects.empty()) {
      const ObjectSupport& lead = link.objects.front();
      d.object_id = lead.object_id;
      d.share = static_cast<double>(lead.pixel_count) / link.object_pixels;
      if (d.share < config_.min_share || lead.pixel_count < config_.min_pixels) {
        d.outcome = ClickOutcome::kNoWinner;
      } else {
        d.field_index = table[static_cast<std::size_t>(lead.object_id)];
        d.outcome = d.field_index < 0 ? ClickOutcome::kNoField : ClickOutcome::kMarked;
      }
    }
    decisions_.push_back(d);
  }
}

int ClickMarker::winner(int region_id) const {
  map_.link(region_id);  // throws for an unknown id
  const Decision& d = decisions_[static_cast<std::size_t>(region_id - 1)];
  return d.outcome == ClickOutcome::kMarked || d.outcome == ClickOutcome::kNoField ? d.object_id : 0;
}

ClickResult ClickMarker::Click(int u, int v) {
  ClickResult result;
  result.region_id = map_.regions.RegionAt(u, v);  // throws std::out_of_range outside the image
  std::string& m = result.message;
  AppendWhere(&m, u, v, result.region_id);
  if (result.region_id == 0) {
    result.outcome = ClickOutcome::kBackground;
    m.append(" is background (no region); nothing changed");
    return result;
  }
  const Decision& d = decisions_[static_cast<std::size_t>(result.region_id - 1)];
  result.object_id = d.object_id;
  result.share = d.share;
  switch (d.outcome) {
    case ClickOutcome::kEmptySpace:
      result.outcome = d.outcome;
      m.append(" meets no object of the volume (empty space); nothing changed");
      return result;
    case ClickOutcome::kNoWinner:
      result.outcome = d.outcome;
      m.append(" has no clear winner: its leading object ").append(std::to_string(d.object_id)).append(" holds ");
      m.append(std::to_string(static_cast<int>(std::lround(100.0 * d.share))));
      m.append(" % of its object-meeting pixels (need ");
      m.append(std::to_string(static_cast<int>(std::lround(100.0 * config_.min_share))));
      m.append(" % and ").append(std::to_string(config_.min_pixels)).append(" px); nothing changed");
      return result;
    case ClickOutcome::kNoField:
      result.outcome = d.outcome;
      m.append(" shows object ").append(std::to_string(d.object_id));
      m.append(", which has no untouchable field; nothing changed");
      return result;
    default:
      break;
  }
  result.field_index = d.field_index;
  const bool marked = field_.Toggle(d.field_index);
  result.outcome = marked ? ClickOutcome::kMarked : ClickOutcome::kReleased;
  m.append(marked ? " marked object " : " released object ").append(std::to_string(d.object_id));
  m.append(marked ? " untouchable (field " : " (field ").append(std::to_string(d.field_index)).append(")");
  return result;
}

}  // namespace hapnav::perception
