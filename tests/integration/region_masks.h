#pragma once
// Test helpers shared by the perception accuracy tests: the labeller's regions scored against the
// renderer's object ids.

#include <cstdint>
#include <map>
#include <vector>

#include <opencv2/core.hpp>

#include "perception/region_map.h"

namespace hapnav::sim::accuracy {

/// Render id → pixel mask (CV_8UC1, 255 inside) of the union of the regions whose majority of
/// pixels shows that id (`ids`: CV_16UC1 render ids, 0 = nothing).
inline std::map<int, cv::Mat> MajorityMasks(const perception::RegionMap& regions, const cv::Mat& ids) {
  std::vector<std::map<int, int>> count(static_cast<std::size_t>(regions.region_count()) + 1);
  for (int v = 0; v < ids.rows; ++v) {
    for (int u = 0; u < ids.cols; ++u) {
      const int r = regions.labels.at<int>(v, u);
      if (r) ++count[static_cast<std::size_t>(r)][ids.at<std::uint16_t>(v, u)];
    }
  }
  std::map<int, cv::Mat> masks;
  for (int r = 1; r <= regions.region_count(); ++r) {
    int best = -1, id = 0;
    for (const auto& [k, n] : count[static_cast<std::size_t>(r)]) {
      if (n > best) best = n, id = k;
    }
    if (id == 0) continue;
    cv::Mat& m = masks[id];
    if (m.empty()) m = cv::Mat::zeros(ids.size(), CV_8UC1);
    m.setTo(255, regions.labels == r);
  }
  return masks;
}

/// Intersection over union of two masks (0 when either is empty; 1 when both are all zero).
inline double IoU(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return 0.0;
  const int inter = cv::countNonZero(a & b);
  const int uni = cv::countNonZero(a | b);
  return uni ? static_cast<double>(inter) / uni : 1.0;
}

}  // namespace hapnav::sim::accuracy
