#include "perception/region_grower.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "haptics/config_check.h"

namespace hapnav::perception {
namespace {

// Built by appending: GCC 12 reports a false -Wrestrict for "(" + std::string at -O3.
std::string PixelText(int u, int v) {
  std::string text(1, '(');
  text.append(std::to_string(u)).append(", ").append(std::to_string(v)).append(")");
  return text;
}

}  // namespace

void RegionGrowerConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("RegionGrowerConfig");
  edges.Validate(Require.owner(), "edges.");
  if (max_seed_hue_angle_rad) {
    const double a = *max_seed_hue_angle_rad;
    Require(std::isfinite(a) && a >= 0.0 && a <= M_PI / 2, "max_seed_hue_angle_rad", "in [0, pi/2] rad", a);
  }
  const double n = seed_noise_levels;
  Require(std::isfinite(n) && n >= 0.0 && n <= 255.0, "seed_noise_levels", "in [0, 255] levels", n);
}

RegionGrower::RegionGrower(const RegionGrowerConfig& config)
    : config_((config.Validate(), config)), edge_(config.edges) {}

GrownRegion RegionGrower::Grow(const cv::Mat& colour, const cv::Mat& depth_m, int u, int v) {
  const char* who = "RegionGrower::Grow";
  if (colour.empty() || colour.type() != CV_8UC3) {
    throw std::invalid_argument(std::string(who) + ": colour must be a non-empty CV_8UC3 (RGB8) image");
  }
  if (depth_m.type() != CV_32FC1 || depth_m.size() != colour.size()) {
    throw std::invalid_argument(std::string(who) + ": depth must be CV_32FC1 (metres) of the colour image's size");
  }
  const int width = colour.cols;
  const int height = colour.rows;
  if (u < 0 || v < 0 || u >= width || v >= height) {
    throw std::out_of_range(std::string(who) + ": click " + PixelText(u, v) + " lies outside the " +
                            std::to_string(width) + "x" + std::to_string(height) + " image");
  }

  GrownRegion result;
  result.seed = cv::Point(u, v);
  result.mask = cv::Mat::zeros(height, width, CV_8UC1);
  const float z_seed = depth_m.at<float>(v, u);
  if (!HasSurface(z_seed)) {
    result.reason =
        std::string(who) + ": pixel " + PixelText(u, v) + " shows no surface (depth " + std::to_string(z_seed) + " m)";
    return result;
  }

  // To-seed hue bound in the hue rule's form: |c × s|² ≤ sin²θ_s·|c|²|s|² + n²/2·(|c|² + |s|²).
  const std::uint8_t* s = colour.ptr<std::uint8_t>(v) + 3 * u;
  const double sr = s[0], sg = s[1], sb = s[2];
  const double ns2 = sr * sr + sg * sg + sb * sb;
  const bool seed_bound = config_.max_seed_hue_angle_rad.has_value();
  const double seed_sin2 = seed_bound ? std::pow(std::sin(*config_.max_seed_hue_angle_rad), 2) : 0.0;
  const double half_noise2 = 0.5 * config_.seed_noise_levels * config_.seed_noise_levels;
  auto near_seed_hue = [&](const std::uint8_t* c) {
    if (!seed_bound) return true;
    const double r = c[0], g = c[1], b = c[2];
    const double cx = g * sb - b * sg, cy = b * sr - r * sb, cz = r * sg - g * sr;
    const double nc2 = r * r + g * g + b * b;
    return cx * cx + cy * cy + cz * cz <= seed_sin2 * (nc2 * ns2) + half_noise2 * (nc2 + ns2);
  };

  lab_rows_.Reset(colour);
  std::uint8_t* mask = result.mask.ptr<std::uint8_t>(0);  // freshly allocated: continuous
  queue_.clear();
  queue_.push_back(v * width + u);
  mask[v * width + u] = 255;
  std::int64_t sum_r = 0, sum_g = 0, sum_b = 0, sum_x = 0, sum_y = 0;
  double sum_z = 0.0;
  int x_min = u, x_max = u, y_min = v, y_max = v;
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int p = queue_[head];
    const int y = p / width;
    const int x = p - y * width;
    const std::uint8_t* c_p = colour.ptr<std::uint8_t>(y) + 3 * x;
    // The Lab rows of p and its vertical neighbours (the only rows this pixel's edges read).
    const std::uint8_t* lab_row = lab_rows_.Row(y);
    const std::uint8_t* lab_up = y > 0 ? lab_rows_.Row(y - 1) : nullptr;
    const std::uint8_t* lab_down = y + 1 < height ? lab_rows_.Row(y + 1) : nullptr;
    const std::uint8_t* lab_p = lab_row + 3 * x;
    const float z_p = depth_m.ptr<float>(y)[x];
    sum_r += c_p[0];
    sum_g += c_p[1];
    sum_b += c_p[2];
    sum_x += x;
    sum_y += y;
    sum_z += z_p;
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
    auto visit = [&](int q, int qx, int qy) {
      if (mask[q] != 0) return;
      const std::uint8_t* c_q = colour.ptr<std::uint8_t>(qy) + 3 * qx;
      const std::uint8_t* lab_q = (qy < y ? lab_up : qy > y ? lab_down : lab_row) + 3 * qx;
      if (edge_.Separated(lab_p, lab_q, z_p, depth_m.ptr<float>(qy)[qx]) || !near_seed_hue(c_q)) return;
      mask[q] = 255;
      queue_.push_back(q);
    };
    if (x > 0) visit(p - 1, x - 1, y);
    if (x + 1 < width) visit(p + 1, x + 1, y);
    if (y > 0) visit(p - width, x, y - 1);
    if (y + 1 < height) visit(p + width, x, y + 1);
  }

  const auto count = static_cast<double>(queue_.size());
  RegionStats& st = result.stats;
  st.id = 1;
  st.pixel_count = static_cast<int>(queue_.size());
  st.bounds = cv::Rect(x_min, y_min, x_max - x_min + 1, y_max - y_min + 1);
  st.mean_rgb = cv::Vec3d(static_cast<double>(sum_r) / count, static_cast<double>(sum_g) / count,
                          static_cast<double>(sum_b) / count);
  st.mean_depth_m = sum_z / count;
  // The region's pixel nearest to its centroid, ties to the first in raster order (as RegionMap).
  const double cx = static_cast<double>(sum_x) / count;
  const double cy = static_cast<double>(sum_y) / count;
  double best = std::numeric_limits<double>::infinity();
  for (int y = y_min; y <= y_max; ++y) {
    const std::uint8_t* row = result.mask.ptr<std::uint8_t>(y);
    for (int x = x_min; x <= x_max; ++x) {
      if (row[x] == 0) continue;
      const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      if (d2 < best) {
        best = d2;
        st.representative = cv::Point(x, y);
      }
    }
  }
  result.outcome = GrowOutcome::kGrown;
  return result;
}

}  // namespace hapnav::perception
