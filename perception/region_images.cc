#include "perception/region_images.h"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace hapnav::perception {
namespace {

void Check(const cv::Mat& colour, const cv::Mat& labels, const char* function) {
  if (colour.type() != CV_8UC3 || labels.type() != CV_32SC1 || colour.size() != labels.size()) {
    throw std::invalid_argument(std::string(function) + ": need a CV_8UC3 image and a CV_32SC1 label map of one size");
  }
}

}  // namespace

cv::Vec3b RegionColour(int id) {
  if (id == 0) return {0, 0, 0};
  // A 32-bit integer hash (Wang's) to a hue; full saturation, value ≥ 70 %.
  std::uint32_t h = static_cast<std::uint32_t>(id);
  h = (h ^ 61u) ^ (h >> 16);
  h *= 9u;
  h ^= h >> 4;
  h *= 0x27d4eb2du;
  h ^= h >> 15;
  const double hue = (h % 360u) / 60.0;
  const double value = 0.7 + 0.3 * ((h >> 9) % 100u) / 99.0;
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - static_cast<int>(hue);
  const double p = 0.0, q = value * (1.0 - f), t = value * f;
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0:
      r = value;
      g = t;
      b = p;
      break;
    case 1:
      r = q;
      g = value;
      b = p;
      break;
    case 2:
      r = p;
      g = value;
      b = t;
      break;
    case 3:
      r = p;
      g = q;
      b = value;
      break;
    case 4:
      r = t;
      g = p;
      b = value;
      break;
    default:
      r = value;
      g = p;
      b = q;
      break;
  }
  auto level = [](double x) { return static_cast<std::uint8_t>(x * 255.0 + 0.5); };
  return {level(r), level(g), level(b)};
}

cv::Mat ColourCodeLabels(const cv::Mat& labels) {
  if (labels.type() != CV_32SC1) throw std::invalid_argument("ColourCodeLabels: need a CV_32SC1 label map");
  cv::Mat out(labels.size(), CV_8UC3);
  for (int v = 0; v < labels.rows; ++v) {
    const int* row = labels.ptr<int>(v);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < labels.cols; ++u) o[u] = RegionColour(row[u]);
  }
  return out;
}

cv::Mat DrawRegionBorders(const cv::Mat& colour, const cv::Mat& labels, const cv::Vec3b& border) {
  Check(colour, labels, "DrawRegionBorders");
  cv::Mat out = colour.clone();
  for (int v = 0; v < labels.rows; ++v) {
    const int* row = labels.ptr<int>(v);
    const int* up = v > 0 ? labels.ptr<int>(v - 1) : nullptr;
    const int* down = v + 1 < labels.rows ? labels.ptr<int>(v + 1) : nullptr;
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const int l = row[u];
      const bool edge = (u > 0 && row[u - 1] != l) || (u + 1 < labels.cols && row[u + 1] != l) || (up && up[u] != l) ||
                        (down && down[u] != l);
      if (edge) o[u] = border;
    }
  }
  return out;
}

cv::Mat TintRegions(const cv::Mat& colour, const cv::Mat& labels, const std::vector<bool>& tinted,
                    const cv::Vec3b& tint) {
  Check(colour, labels, "TintRegions");
  cv::Mat out = colour.clone();
  for (int v = 0; v < labels.rows; ++v) {
    const int* row = labels.ptr<int>(v);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const int l = row[u];
      if (l <= 0 || static_cast<std::size_t>(l) >= tinted.size() || !tinted[static_cast<std::size_t>(l)]) continue;
      for (int c = 0; c < 3; ++c) o[u][c] = static_cast<std::uint8_t>((o[u][c] + tint[c] + 1) / 2);
    }
  }
  return out;
}

}  // namespace hapnav::perception
