#pragma once
// The 2D map of labelled regions on one rendered (or captured) view — the paper's "2D map" of
// §3-2, which the 2D–3D voxel map later links to 3D objects (docs/design.md §8).
//
// Pixels: (u, v) with u the column and v the row (OpenCV's convention, as in pinhole_camera.h).
// Colours are 8-bit levels in the channel order of the input image (RGB for a RenderedView);
// depths are metric z_C in metres, exactly 0 where no surface was seen.

#include <limits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/core.hpp>

namespace hapnav::perception {

/// Statistics of one region of a RegionMap.
struct RegionStats {
  int id = 0;                 ///< 1..N, the value its pixels carry in RegionMap::labels
  int pixel_count = 0;        ///< ≥ 1
  cv::Rect bounds;            ///< smallest rectangle holding every pixel (x, y, width, height)
  cv::Vec3d mean_rgb;         ///< mean colour, 8-bit levels, channel order of the input image
  double mean_depth_m = 0.0;  ///< mean z_C of its pixels, metres (every labelled pixel has a surface)
  /// The region's pixel nearest to its centroid (ties: the first in raster order). Always a pixel
  /// of the region, also for non-convex ones: a safe place to click or to back-project.
  cv::Point representative;
};

/// Labels 1..N on an image (0 = unlabelled: no surface, or nothing assigned) and their statistics.
struct RegionMap {
  cv::Mat labels;                    ///< CV_32SC1, image size, values 0..N
  std::vector<RegionStats> regions;  ///< regions[i].id == i + 1

  int region_count() const { return static_cast<int>(regions.size()); }

  /// The label at column u, row v (0 = none). Throws std::out_of_range outside the image.
  int RegionAt(int u, int v) const;

  /// The statistics of region `id` ∈ [1, N]. Throws std::out_of_range for any other id.
  const RegionStats& region(int id) const;

  /// CV_8UC1 mask of region `id`: 255 on its pixels, 0 elsewhere. Throws std::out_of_range for an
  /// unknown id.
  cv::Mat Mask(int id) const;
};

/// Statistics of every region of `labels` (CV_32SC1, values 0..N), from the view's colour
/// (CV_8UC3) and depth (CV_32FC1, metres) of the same size. Every id 1..N must occur at least once
/// and every labelled pixel must have a surface (finite depth > 0). Two passes over the image.
/// Throws std::invalid_argument on wrong types or sizes, a negative label, a missing id, or a
/// labelled pixel without a surface, naming the value.
std::vector<RegionStats> ComputeRegionStats(const cv::Mat& labels, const cv::Mat& colour, const cv::Mat& depth_m);

/// The end (exclusive) of the run of labels equal to row[x] that starts at column x of a label
/// row of `width` entries. Compares eight labels at a time where SSE2 is there (always on x86-64):
/// the loops over runs in the labeler and in ComputeRegionStats spend much of their time here.
inline int LabelRunEnd(const int* row, int x, int width) {
  const int label = row[x];
  ++x;
#if defined(__SSE2__)
  const __m128i wanted = _mm_set1_epi32(label);
  for (; x + 8 <= width; x += 8) {
    const __m128i a = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x)), wanted);
    const __m128i b = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x + 4)), wanted);
    if (_mm_movemask_epi8(_mm_and_si128(a, b)) != 0xFFFF) break;
  }
#endif
  while (x < width && row[x] == label) ++x;
  return x;
}

/// True when `z_m` is a seen surface: finite and > 0 (the renderer writes exactly 0 elsewhere;
/// NaN and ±inf from a real sensor count as no surface too).
inline bool HasSurface(float z_m) {
  // NaN fails both comparisons, +inf the second, 0 and negative values the first. `&`, not `&&`:
  // no branch in the per-pixel loops.
  return (z_m > 0.0f) & (z_m <= std::numeric_limits<float>::max());
}

}  // namespace hapnav::perception
