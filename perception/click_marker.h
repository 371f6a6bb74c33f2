#pragma once
// One click on a view marks the 3D object behind the clicked region untouchable; a second click
// releases it (paper §3-2; docs/design.md §8, §9: ≤ 1 ms from click to the new field).
//
// The clicked region's object is its clear winner in the VoxelMap: the object met by most of the
// region's object-meeting pixels, provided it holds at least min_share of them and at least
// min_pixels pixels. Winners are decided once, in the constructor; Click is a label lookup, a
// table lookup and UntouchableField::Toggle (O(1), allocation free), plus the result's message.
//
// Outcomes that change nothing are results, not exceptions: a click on background (label 0), on a
// region meeting no object (empty space), on a split region without a clear winner, or on one whose
// object has no field. A click outside the image is a caller error: std::out_of_range.

#include <string>
#include <unordered_map>
#include <vector>

#include "haptics/untouchable_field.h"
#include "perception/voxel_map.h"

namespace hapnav::perception {

struct ClickConfig {
  /// Least share of a region's object-meeting pixels its winner must hold, ∈ (0.5, 1]. 0.6: a
  /// region that the labeler joined across two objects splits them far from this; one object's
  /// region loses only its silhouette ring to neighbours (share ≳ 1 − 2/R for a disc of R px).
  double min_share = 0.6;
  /// Least pixels the winner must hold, ≥ 1: fewer are too little evidence to act on.
  int min_pixels = 20;

  /// Throws std::invalid_argument "ClickConfig: FIELD must be RULE, got VALUE" for a value out of
  /// range.
  void Validate() const;
};

enum class ClickOutcome {
  kMarked,      ///< the winner's field was unmarked and is now marked
  kReleased,    ///< the winner's field was marked and is now released
  kBackground,  ///< the pixel belongs to no region (no surface, or unlabelled)
  kEmptySpace,  ///< the region's pixels meet no object of the volume
  kNoWinner,    ///< no object holds min_share and min_pixels of the region
  kNoField,     ///< the winner has no entry in the object → field table
};

struct ClickResult {
  ClickOutcome outcome = ClickOutcome::kBackground;
  int region_id = 0;     ///< 0 on background
  int object_id = 0;     ///< the winner (or the leading object for kNoWinner), 0 if none
  int field_index = -1;  ///< UntouchableField index toggled; −1 unless marked or released
  double share = 0.0;    ///< the (leading) object's share of the region's object-meeting pixels
  std::string message;   ///< what happened or why nothing did, naming the pixel
  bool changed() const { return outcome == ClickOutcome::kMarked || outcome == ClickOutcome::kReleased; }
};

/// Clicks on one view. Holds references: `map` and `field` must outlive it. Not thread-safe, and
/// Click must not run concurrently with anything else on `field` (UntouchableField's rule).
class ClickMarker {
 public:
  /// `field_of_object`: VoxelMap/ObjectMap object id → UntouchableField index. Objects without an
  /// entry can win but change nothing (kNoField). Throws std::invalid_argument for an invalid
  /// config (ClickConfig::Validate), an object id outside [1, map.object_count] or a field index outside
  /// [0, field.object_count()), naming the entry.
  ClickMarker(const VoxelMap& map, haptics::UntouchableField& field,
              const std::unordered_map<int, int>& field_of_object, const ClickConfig& config = {});

  /// Clicks column u, row v. Throws std::out_of_range outside the image.
  ClickResult Click(int u, int v);

  /// The winner of region `id` (0 if none); throws std::out_of_range for an unknown id.
  int winner(int region_id) const;

 private:
  struct Decision {
    ClickOutcome outcome;  // kMarked stands for "has a winner with a field"
    int object_id;
    int field_index;
    double share;
  };

  const VoxelMap& map_;
  haptics::UntouchableField& field_;
  ClickConfig config_;
  std::vector<Decision> decisions_;  // per region, index id − 1
};

}  // namespace hapnav::perception
