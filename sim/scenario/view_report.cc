#include "sim/scenario/view_report.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/common/csv_text.h"
#include "sim/common/number_format.h"

namespace hapnav::sim {

std::vector<unsigned char> EncodeImage(const cv::Mat& image, const std::string& extension) {
  cv::Mat bgr;  // a fresh matrix: converting in place would swap the caller's channels
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  } else {
    bgr = image;
  }
  std::vector<unsigned char> bytes;
  if (!cv::imencode(extension, bgr, bytes)) throw std::runtime_error("EncodeImage: OpenCV cannot encode " + extension);
  return bytes;
}

void WriteImage(const cv::Mat& image, const std::string& extension, std::ostream& out) {
  const std::vector<unsigned char> bytes = EncodeImage(image, extension);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

cv::Mat DepthToMicrometres16(const cv::Mat& depth_m, int* clipped) {
  if (depth_m.type() != CV_32FC1) throw std::invalid_argument("DepthToMicrometres16: need a CV_32FC1 depth image");
  cv::Mat out(depth_m.size(), CV_16UC1);
  int n = 0;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    std::uint16_t* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const double um = std::round(static_cast<double>(z[u]) * 1e6);
      const bool seen = perception::HasSurface(z[u]);
      if (seen && um > 65535.0) ++n;
      o[u] = seen && um <= 65535.0 ? static_cast<std::uint16_t>(um) : 0;
    }
  }
  if (clipped) *clipped = n;
  return out;
}

cv::Mat ReadDepthImage(const std::string& file) {
  const cv::Mat raw = cv::imread(file, cv::IMREAD_UNCHANGED);
  if (raw.empty())
    throw std::invalid_argument(file + ": cannot read the depth image (16-bit PNG in um or float TIFF in m)");
  cv::Mat depth;
  if (raw.type() == CV_16UC1) {
    raw.convertTo(depth, CV_32FC1, 1e-6);
  } else if (raw.type() == CV_32FC1) {
    depth = raw;
  } else {
    throw std::invalid_argument(file +
                                ": a depth image must be one channel of 16-bit integers (um) or 32-bit floats (m)");
  }
  return depth;
}

void WriteRegionsCsv(const perception::RegionMap& regions, const std::vector<RegionObjectColumns>* objects,
                     std::ostream& out) {
  out << "id,pixels,x,y,width,height,mean_r,mean_g,mean_b,mean_depth_m";
  if (objects) out << ",object,object_name,support_pixels,object_pixels,empty_space_pixels";
  out << '\n';
  for (const perception::RegionStats& r : regions.regions) {
    out << fmt::format("{},{},{},{},{},{},{},{},{},{}", r.id, r.pixel_count, r.bounds.x, r.bounds.y, r.bounds.width,
                       r.bounds.height, FormatNumber(r.mean_rgb[0]), FormatNumber(r.mean_rgb[1]),
                       FormatNumber(r.mean_rgb[2]), FormatNumber(r.mean_depth_m));
    if (objects) {
      const RegionObjectColumns& o = objects->at(static_cast<std::size_t>(r.id - 1));
      out << fmt::format(",{},{},{},{},{}", o.object, CsvField(o.object_name), o.support_pixels, o.object_pixels,
                         o.empty_space_pixels);
    }
    out << '\n';
  }
}

}  // namespace hapnav::sim
