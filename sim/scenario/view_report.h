#pragma once
// The files of the `snapshot` and `label` commands: PNG/TIFF bytes of a view's images and the
// regions table. Numbers use FormatNumber (sim/common/number_format.h), images are encoded without
// timestamps: the same view gives the same bytes.

#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "perception/region_map.h"
#include "perception/voxel_map.h"

namespace hapnav::sim {

/// Encodes `image` for a file extension (".png", ".tiff"); an RGB CV_8UC3 image is written as
/// RGB (converted to OpenCV's BGR first). Throws std::runtime_error when OpenCV cannot encode it.
std::vector<unsigned char> EncodeImage(const cv::Mat& image_rgb_or_gray, const std::string& extension);

/// Writes the bytes of EncodeImage to `out`.
void WriteImage(const cv::Mat& image_rgb_or_gray, const std::string& extension, std::ostream& out);

/// Largest depth a 16-bit micrometre PNG holds, m (65 535 µm).
inline constexpr double kMaxDepthUm16_m = 65535e-6;

/// Metric depth (CV_32FC1, m, 0 = none) → CV_16UC1 micrometres, rounded; pixels without a
/// surface or deeper than kMaxDepthUm16_m become 0 (counted in `*clipped` when given).
cv::Mat DepthToMicrometres16(const cv::Mat& depth_m, int* clipped = nullptr);

/// A depth file a user brings: a 16-bit PNG in micrometres (0 = none) or a float TIFF in metres,
/// read into CV_32FC1 metres. Throws std::invalid_argument naming the file when it cannot be read
/// or has another type.
cv::Mat ReadDepthImage(const std::string& file);

/// One object column set per region: the winner (0 when none), its name and support.
struct RegionObjectColumns {
  int object = 0;           ///< the clear winner (ClickMarker::winner), 0 when none
  std::string object_name;  ///< "" when none
  int support_pixels = 0;   ///< pixels of the region meeting its leading object
  int object_pixels = 0;    ///< pixels of the region meeting any object
  int empty_space_pixels = 0;
};

/// Columns: id, pixels, x, y, width, height (bounds, pixels), mean_r, mean_g, mean_b (8-bit
/// levels), mean_depth_m, and — when `objects` is given, one entry per region — object,
/// object_name (the label table's name, quoted as RFC 4180 when it holds a comma, a quote or a
/// line break: sim/common/csv_text.h), support_pixels, object_pixels, empty_space_pixels.
void WriteRegionsCsv(const perception::RegionMap& regions, const std::vector<RegionObjectColumns>* objects,
                     std::ostream& out);

}  // namespace hapnav::sim
