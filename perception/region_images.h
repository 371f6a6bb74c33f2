#pragma once
// Pictures of a region map for people: labels colour-coded, region borders over the view, and
// chosen regions tinted (the `snapshot` and `label` commands' PNGs). Pure pixel operations on
// RGB images (CV_8UC3, channel order R, G, B as in rendered_view.h) and label maps (CV_32SC1).

#include <vector>

#include <opencv2/core.hpp>

namespace hapnav::perception {

/// The colour of region `id` in ColourCodeLabels: black for 0, else a fixed hash of the id to a
/// saturated, bright colour, so the same id has the same colour in every picture.
cv::Vec3b RegionColour(int id);

/// CV_8UC3 RGB image of `labels`, each pixel RegionColour(label). Throws std::invalid_argument
/// when `labels` is not CV_32SC1.
cv::Mat ColourCodeLabels(const cv::Mat& labels);

/// A copy of `colour` (CV_8UC3) with every border pixel — one whose label differs from that of a
/// 4-neighbour — painted `border` (white by default). Throws std::invalid_argument on wrong types
/// or differing sizes.
cv::Mat DrawRegionBorders(const cv::Mat& colour, const cv::Mat& labels, const cv::Vec3b& border = {255, 255, 255});

/// A copy of `colour` whose pixels with label r are blended half-and-half with `tint` where
/// `tinted[r]` is true (`tinted` indexed by label, entry 0 ignored; labels past its end are not
/// tinted). Throws std::invalid_argument on wrong types or differing sizes.
cv::Mat TintRegions(const cv::Mat& colour, const cv::Mat& labels, const std::vector<bool>& tinted,
                    const cv::Vec3b& tint = {0, 230, 255});

}  // namespace hapnav::perception
