#pragma once
// Clusters of satellites for culling large point shells (docs/design.md §4 culling, §9 point-shell
// scaling).

#include <cstddef>
#include <vector>

#include "haptics/satellite_layout.h"

namespace hapnav::haptics {

/// Satellites grouped by position on the tool, each group inside a ball that also holds every
/// member's stalk (the segment root_T – p_T, tool frame). For an L-Lipschitz field,
/// φ(centre) − L·radius bounds φ at every member and along every member's stalk, so one reading
/// at the centre can rule out the whole group.
///
/// Build: recursive halving at the median of the longest axis of the members' bounding box
/// (ties broken by index, so the result depends on the layout only), down to groups of at most
/// `max_size`; centre = the centre of the bounding box of the members' p_T and root_T, radius =
/// the largest distance from it to any of them (m).
struct CullingClusters {
  std::vector<Vec3> centres_T;
  std::vector<double> radii_m;
  /// Members of cluster c: order[begin[c] .. begin[c + 1]), indices into SatelliteSet::points.
  std::vector<std::size_t> begin;
  std::vector<std::size_t> order;

  std::size_t size() const { return centres_T.size(); }

  /// Throws std::invalid_argument for max_size < 1.
  static CullingClusters Build(const SatelliteSet& set, std::size_t max_size);
};

}  // namespace hapnav::haptics
