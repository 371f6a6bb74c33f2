#pragma once
// Click-seeded region growing (paper §3-2: "the label [is created] using the pixel value clicked
// by the user"; docs/design.md §8): one region grown from the clicked pixel of a view, from colour and
// depth only.
//
// Rule. A 4-neighbour q of a region pixel p joins when
//  - the edge p–q is not separating under the labeler's edge rule (region_labeler.h: CIELAB
//    ΔE*ab ≤ T and no depth step; neighbour to neighbour, so smooth shading gradients never stop
//    the growth), and
//  - if max_seed_hue_angle_rad is set, q's RGB colour vector lies within that angle of the seed's
//    (widened for dark pixels by seed_noise_levels n: |c × s|² ≤ sin²θ_s·|c|²|s|² +
//    n²/2·(|c|² + |s|²)). Shading scales a colour vector without turning it, so this to-seed bound
//    costs nothing on one tissue, and it stops a chain of small neighbour steps (texture, slow hue
//    gradients) from carrying the region into another tissue of another hue. It is a bound, not
//    the distance: lightness and saturation differences are the neighbour rule's. Depth has no
//    to-seed bound: a nerve recedes over centimetres.
// The region is the flood fill of these edges, 4-connected, breadth first from the seed; unlike
// RegionLabeler it has no boundary assignment, so a pixel that every edge separates from the
// region (say a silhouette rim whose depth steps exceed the tolerance) stays outside. Linear in
// the region's size.
//
// Clicks: (u, v) = (column, row), integers, as RegionMap::RegionAt. A click on a pixel without a
// surface is a normal outcome (GrowOutcome::kNoSurface with a reason), not an exception; a click
// outside the image is a caller error (std::out_of_range).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "perception/region_labeler.h"
#include "perception/region_map.h"

namespace hapnav::perception {

struct RegionGrowerConfig {
  /// The neighbour-to-neighbour rule, the labeler's by default.
  EdgeTolerances edges;
  /// Largest angle between a pixel's colour and the seed's, rad, ∈ [0, π/2]; nullopt = no bound.
  /// 0.25 rad (14°) lies above the hue spread of one tissue under the renderer's texture noise
  /// (amplitude 0.1 puts two pixels of one tissue at most 11.4° apart, at opposite extremes of
  /// the noise) and below 11 of the 15 tissue pairs of the synthetic anatomy (17–38° apart), whose
  /// leaks it stops; the other four pairs (6.6–13.7°) rely on the neighbour rule and depth.
  std::optional<double> max_seed_hue_angle_rad = 0.25;
  /// n of the to-seed bound, levels, ∈ [0, 255]: 8-bit rounding and noise of dark pixels.
  double seed_noise_levels = 3.0;

  /// Throws std::invalid_argument "RegionGrowerConfig: FIELD must be RULE, got VALUE" (e.g. the
  /// field "edges.depth_rel").
  void Validate() const;
};

enum class GrowOutcome {
  kGrown,      ///< mask and stats hold the region (≥ 1 pixel: the seed)
  kNoSurface,  ///< the clicked pixel shows no surface (depth 0, NaN or inf); mask all 0
};

struct GrownRegion {
  GrowOutcome outcome = GrowOutcome::kNoSurface;
  std::string reason;  ///< empty when grown; otherwise why not, naming the pixel
  cv::Mat mask;        ///< CV_8UC1, image size, 255 on the region's pixels
  RegionStats stats;   ///< id 1 when grown; pixel_count 0 otherwise
  cv::Point seed;      ///< the clicked pixel (u, v)
  bool grown() const { return outcome == GrowOutcome::kGrown; }
};

/// Grows regions; holds its queue between calls. Not thread-safe: one grower per thread.
class RegionGrower {
 public:
  /// Throws std::invalid_argument for an invalid config (RegionGrowerConfig::Validate).
  explicit RegionGrower(const RegionGrowerConfig& config = {});

  /// Grows the region around column u, row v of a view (`colour` CV_8UC3 RGB read as sRGB and
  /// converted to the edge rule's CIELAB only in the rows the region reaches and their neighbours
  /// (lab_colour.h EdgeLab8Rows: the bytes of ToEdgeLab8); `depth_m` CV_32FC1
  /// metres, same non-empty size). Throws std::out_of_range when (u, v) lies outside the image and
  /// std::invalid_argument on wrong image types or sizes.
  GrownRegion Grow(const cv::Mat& colour, const cv::Mat& depth_m, int u, int v);

  const RegionGrowerConfig& config() const { return config_; }

 private:
  RegionGrowerConfig config_;
  EdgeTest edge_;
  std::vector<int> queue_;
  EdgeLab8Rows lab_rows_;
};

}  // namespace hapnav::perception
