#include "perception/region_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "perception/vector_clones.h"

namespace hapnav::perception {
namespace {

// Built by appending: GCC 12 reports a false -Wrestrict for "(" + std::string at -O3.
std::string PixelText(int u, int v) {
  std::string text(1, '(');
  text.append(std::to_string(u)).append(", ").append(std::to_string(v)).append(")");
  return text;
}

struct RunSums {
  std::uint32_t missing;  // ≠ 0 when a pixel has no surface
  std::int64_t r, g, b;
  double depth;
};

// Sums over the pixels start..end−1 of one row, vectorised (perception/vector_clones.h).
HAPNAV_VECTOR_CLONES
RunSums SumRun(const std::uint8_t* __restrict rgb, const float* __restrict z, int start, int end) {
  RunSums out{0, 0, 0, 0, 0.0};
  // An integer reduction vectorises, a bool one does not.
  for (int i = start; i < end; ++i) out.missing |= static_cast<std::uint32_t>(!HasSurface(z[i]));
  // Colour sums without deinterleaving: the run's bytes are added into 96 lanes (32 pixels per
  // step, contiguous loads only), lane k holding channel k mod 3; pieces of at most 2^16 pixels
  // keep the 32-bit lanes below 255·2^16/32.
  const std::uint8_t* bytes = rgb + 3 * static_cast<std::ptrdiff_t>(start);
  for (int piece = start; piece < end; piece += 1 << 16) {
    const int count = 3 * (std::min(end, piece + (1 << 16)) - piece);
    std::uint32_t r = 0, g = 0, b = 0;
    int j = 0;
    if (count >= 96) {  // short runs (most, near edges) skip the lanes' setup
      std::uint32_t lanes[96] = {};
      for (; j + 96 <= count; j += 96) {
        for (int k = 0; k < 96; ++k) lanes[k] += bytes[j + k];
      }
      for (int k = 0; k < 96; k += 3) {
        r += lanes[k];
        g += lanes[k + 1];
        b += lanes[k + 2];
      }
    }
    for (; j < count; j += 3) {
      r += bytes[j];
      g += bytes[j + 1];
      b += bytes[j + 2];
    }
    out.r += r;
    out.g += g;
    out.b += b;
    bytes += count;
  }
  // Four depth accumulators break the dependency chain of the additions (sums of equal floats
  // in double stay exact in any order).
  double z_sum[4] = {0.0, 0.0, 0.0, 0.0};
  int i = start;
  for (; i + 4 <= end; i += 4) {
    for (int k = 0; k < 4; ++k) z_sum[k] += z[i + k];
  }
  for (; i < end; ++i) z_sum[0] += z[i];
  out.depth = (z_sum[0] + z_sum[1]) + (z_sum[2] + z_sum[3]);
  return out;
}

struct Sums {
  std::int64_t count = 0;
  std::int64_t r = 0, g = 0, b = 0;
  std::int64_t x = 0, y = 0;
  double depth = 0.0;
  int x_min = std::numeric_limits<int>::max(), y_min = std::numeric_limits<int>::max();
  int x_max = -1, y_max = -1;
};

}  // namespace

int RegionMap::RegionAt(int u, int v) const {
  if (u < 0 || v < 0 || u >= labels.cols || v >= labels.rows) {
    throw std::out_of_range("RegionMap::RegionAt: pixel " + PixelText(u, v) + " lies outside the " +
                            std::to_string(labels.cols) + "x" + std::to_string(labels.rows) + " image");
  }
  return labels.at<int>(v, u);
}

const RegionStats& RegionMap::region(int id) const {
  if (id < 1 || id > region_count()) {
    throw std::out_of_range("RegionMap::region: no region " + std::to_string(id) + " (the map has " +
                            std::to_string(region_count()) + ")");
  }
  return regions[static_cast<std::size_t>(id - 1)];
}

cv::Mat RegionMap::Mask(int id) const {
  region(id);  // throws for an unknown id
  cv::Mat mask;
  cv::compare(labels, cv::Scalar(id), mask, cv::CMP_EQ);
  return mask;
}

std::vector<RegionStats> ComputeRegionStats(const cv::Mat& labels, const cv::Mat& colour, const cv::Mat& depth_m) {
  const char* who = "ComputeRegionStats: ";
  if (labels.type() != CV_32SC1) throw std::invalid_argument(std::string(who) + "labels must be CV_32SC1");
  if (colour.type() != CV_8UC3) throw std::invalid_argument(std::string(who) + "colour must be CV_8UC3");
  if (depth_m.type() != CV_32FC1) throw std::invalid_argument(std::string(who) + "depth must be CV_32FC1");
  if (colour.size() != labels.size() || depth_m.size() != labels.size()) {
    throw std::invalid_argument(std::string(who) + "labels, colour and depth differ in size");
  }
  const int width = labels.cols;
  const int height = labels.rows;
  const std::int64_t max_id = static_cast<std::int64_t>(width) * height;

  // Pass 1, over runs of equal labels within a row: sums, bounds, and the runs for pass 2.
  struct Run {
    int y, x0, x1, id;  // x1 inclusive
  };
  std::vector<Run> runs;
  std::vector<Sums> sums(1);
  for (int y = 0; y < height; ++y) {
    const int* lab = labels.ptr<int>(y);
    const std::uint8_t* rgb = colour.ptr<std::uint8_t>(y);
    const float* z = depth_m.ptr<float>(y);
    for (int x = 0; x < width;) {
      const int id = lab[x];
      const int start = x;
      x = LabelRunEnd(lab, x, width);
      if (id == 0) continue;
      if (id < 0 || id > max_id) {
        throw std::invalid_argument(std::string(who) + "label " + std::to_string(id) + " at " + PixelText(start, y) +
                                    (id < 0 ? " is negative" : " exceeds the pixel count, so labels cannot be 1..N"));
      }
      if (static_cast<std::size_t>(id) >= sums.size()) sums.resize(static_cast<std::size_t>(id) + 1);
      Sums& s = sums[static_cast<std::size_t>(id)];
      const std::int64_t len = x - start;
      s.count += len;
      s.x += (static_cast<std::int64_t>(start) + (x - 1)) * len / 2;  // sum of start..x−1
      s.y += static_cast<std::int64_t>(y) * len;
      s.x_min = std::min(s.x_min, start);
      s.x_max = std::max(s.x_max, x - 1);
      s.y_min = std::min(s.y_min, y);
      s.y_max = y;
      const RunSums sum = SumRun(rgb, z, start, x);
      const bool surfaces = sum.missing == 0;
      if (!surfaces) {
        for (int k = start; k < x; ++k) {
          if (!HasSurface(z[k])) {
            throw std::invalid_argument(std::string(who) + "labelled pixel " + PixelText(k, y) +
                                        " has no surface (depth " + std::to_string(z[k]) + ")");
          }
        }
      }
      s.r += sum.r;
      s.g += sum.g;
      s.b += sum.b;
      s.depth += sum.depth;
      runs.push_back({y, start, x - 1, id});
    }
  }

  const std::size_t n = sums.size() - 1;
  std::vector<RegionStats> regions(n);
  std::vector<double> cx(n + 1), cy(n + 1), best(n + 1, std::numeric_limits<double>::infinity());
  for (std::size_t id = 1; id <= n; ++id) {
    const Sums& s = sums[id];
    if (s.count == 0) {
      throw std::invalid_argument(std::string(who) + "label " + std::to_string(id) +
                                  " does not occur, but larger ones do (labels must be 1..N)");
    }
    RegionStats& r = regions[id - 1];
    const double count = static_cast<double>(s.count);
    r.id = static_cast<int>(id);
    r.pixel_count = static_cast<int>(s.count);
    r.bounds = cv::Rect(s.x_min, s.y_min, s.x_max - s.x_min + 1, s.y_max - s.y_min + 1);
    r.mean_rgb =
        cv::Vec3d(static_cast<double>(s.r) / count, static_cast<double>(s.g) / count, static_cast<double>(s.b) / count);
    r.mean_depth_m = s.depth / count;
    cx[id] = static_cast<double>(s.x) / count;
    cy[id] = static_cast<double>(s.y) / count;
  }

  // Pass 2, per run: its pixel nearest to the centroid is the column nearest to cx, clamped to the
  // run (halfway ties to the left); across runs, strict < keeps the first in raster order.
  for (const Run& run : runs) {
    const auto i = static_cast<std::size_t>(run.id);
    const int x = std::clamp(static_cast<int>(std::ceil(cx[i] - 0.5)), run.x0, run.x1);
    const double dx = x - cx[i];
    const double dy = run.y - cy[i];
    const double d2 = dx * dx + dy * dy;
    if (d2 < best[i]) {
      best[i] = d2;
      regions[i - 1].representative = cv::Point(x, run.y);
    }
  }
  return regions;
}

}  // namespace hapnav::perception
