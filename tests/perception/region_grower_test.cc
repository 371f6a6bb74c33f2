#include "perception/region_grower.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace hapnav::perception {
namespace {

// Synthetic views drawn analytically, 0.1 mm per pixel at ~60 mm (so 1 px = 1e-4 m laterally).
constexpr double kPixel_m = 1e-4;

cv::Vec3b Shade(const cv::Vec3d& albedo_levels, double shade, double noise = 0.0) {
  cv::Vec3b c;
  for (int ch = 0; ch < 3; ++ch) {
    c[ch] = static_cast<std::uint8_t>(std::clamp(std::lround(albedo_levels[ch] * shade + noise), 0l, 255l));
  }
  return c;
}

struct Disc {
  cv::Mat colour, depth, truth;
};

// A disc of radius 25 px on a plane of another hue at the same depth (0.08 m): only hue separates
// them. The disc's brightness ramps from ×0.6 to ×1.0 across it (a smooth shading gradient; the
// brightness ratio between neighbours is at most 1.016). Optional additive noise.
Disc MakeDisc(double noise_sigma = 0.0, unsigned seed = 1) {
  Disc d{cv::Mat(100, 120, CV_8UC3), cv::Mat(100, 120, CV_32FC1, cv::Scalar(0.08f)), cv::Mat(100, 120, CV_8UC1)};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma > 0 ? noise_sigma : 1.0);
  const cv::Vec3d disc(150, 110, 170), plane(222, 184, 160);  // tumour on brainstem: 13.7° apart
  for (int v = 0; v < 100; ++v) {
    for (int u = 0; u < 120; ++u) {
      const bool inside = (u - 60) * (u - 60) + (v - 50) * (v - 50) <= 25 * 25;
      const double n = noise_sigma > 0 ? noise_sigma * noise(rng) : 0.0;
      d.colour.at<cv::Vec3b>(v, u) = inside ? Shade(disc, 0.6 + 0.4 * (u - 35) / 50.0, n) : Shade(plane, 0.9, n);
      d.truth.at<std::uint8_t>(v, u) = inside ? 255 : 0;
    }
  }
  return d;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
}

TEST(RegionGrower, GrowsExactlyTheClickedDisc) {
  // Inside the disc neighbours differ by the ramp, ≤ 0.008·170 = 1.4 levels per channel (ΔE ≲ 0.8,
  // lab_colour.h: ≤ 0.55 ΔE per level), against T = 6; across its edge tumour and brainstem
  // colours differ by ΔE > 20 at the same depth. The rule compares the 3×3 median of the colours
  // (lab_colour.h ToEdgeLab8), which on two colours is the majority colour of each 3×3 window: the
  // grown region is the disc's mask under the same median (the rasterised circle loses the
  // one-pixel nub at each of its four extremes), pixel for pixel.
  Disc d = MakeDisc();
  cv::medianBlur(d.truth.clone(), d.truth, 3);
  RegionGrower grower;
  const GrownRegion r = grower.Grow(d.colour, d.depth, 60, 50);
  ASSERT_TRUE(r.grown()) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  EXPECT_EQ(r.outcome, GrowOutcome::kGrown);
  EXPECT_EQ(r.seed, cv::Point(60, 50));
  ASSERT_EQ(r.mask.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(r.mask != d.truth), 0);
  // Statistics, from the same pixels.
  EXPECT_EQ(r.stats.id, 1);
  EXPECT_EQ(r.stats.pixel_count, cv::countNonZero(d.truth));
  EXPECT_EQ(r.stats.bounds, cv::Rect(36, 26, 49, 49));  // the nubs at x = 35, 85 and y = 25, 75 gone
  const cv::Scalar mean = cv::mean(d.colour, d.truth);
  for (int ch = 0; ch < 3; ++ch)
    EXPECT_NEAR(r.stats.mean_rgb[ch], mean[ch], 1e-9);  // sums of integers: only the division rounds
  EXPECT_EQ(r.stats.mean_depth_m, static_cast<double>(0.08f));
  EXPECT_EQ(r.stats.representative, cv::Point(60, 50));  // the centroid of a symmetric disc

  // A click anywhere in the disc grows the same region; a click on the plane grows its complement.
  EXPECT_EQ(cv::countNonZero(grower.Grow(d.colour, d.depth, 40, 50).mask != d.truth), 0);
  cv::Mat outside;
  cv::bitwise_not(d.truth, outside);
  EXPECT_EQ(cv::countNonZero(grower.Grow(d.colour, d.depth, 2, 2).mask != outside), 0);
}

TEST(RegionGrower, NoiseLeavesTheDiscIntact) {
  // σ = 1 level: a disc pixel is left out only if every edge to the region separates, which needs
  // noise of several σ on all four at once; crossing the edge needs the 13.7° turn undone.
  for (unsigned seed : {1u, 2u, 3u}) {
    const Disc d = MakeDisc(1.0, seed);
    const GrownRegion r = RegionGrower().Grow(d.colour, d.depth, 60, 50);
    ASSERT_TRUE(r.grown());
    EXPECT_GE(IoU(r.mask, d.truth), 0.995) << "seed " << seed;
    cv::Mat leaked;
    cv::bitwise_and(r.mask, 255 - d.truth, leaked);
    EXPECT_EQ(cv::countNonZero(leaked), 0) << "seed " << seed;
  }
}

TEST(RegionGrower, NerveAndTumourOfSimilarColourSeparateByDepth) {
  // A tumour (flattened dome, 35.5 px radius, front 58.9 mm) and a nerve of nearly its colour
  // (ΔE ≈ 3 at the tumour's brightest, below T = 6) lying 1.4 mm or more in front of it: a band of 11 rows ending
  // over the tumour's centre, with a tube's depth profile (radius 5.5 px). No surface elsewhere.
  const int width = 120, height = 100;
  cv::Mat colour(height, width, CV_8UC3, cv::Scalar(13, 13, 13));
  cv::Mat depth(height, width, CV_32FC1, cv::Scalar(0.0f));
  cv::Mat tumour(height, width, CV_8UC1, cv::Scalar(0)), nerve(height, width, CV_8UC1, cv::Scalar(0));
  const cv::Vec3d tumour_albedo(150, 110, 170), nerve_albedo(150, 118, 172);
  const double R = 35.5, rho = 5.5;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const double r = std::hypot(u - 60.0, v - 50.0);
      const double dy = v - 50.0;
      if (u <= 60 && std::abs(dy) < rho) {
        const double h = std::sqrt(rho * rho - dy * dy);
        depth.at<float>(v, u) = static_cast<float>(57.5e-3 - h * kPixel_m);
        // Evenly lit: the shading of an 11-pixel-wide tube under a side light steps by more than
        // ΔE 6 per pixel near its rims, which the colour rule would see (region_labeler.h).
        colour.at<cv::Vec3b>(v, u) = Shade(nerve_albedo, 0.9);
        nerve.at<std::uint8_t>(v, u) = 255;
      } else if (r < R) {
        const double h = std::sqrt(R * R - r * r);
        depth.at<float>(v, u) = static_cast<float>(60e-3 - 0.3 * h * kPixel_m);
        colour.at<cv::Vec3b>(v, u) = Shade(tumour_albedo, 0.25 + 0.75 * h / R);
        tumour.at<std::uint8_t>(v, u) = 255;
      }
    }
  }
  // Within each shape, neighbours step < 0.15 mm in depth (tolerance 0.2 mm + 0.003·58 mm =
  // 0.37 mm); between them the depth steps ≥ 1.4 mm, so neither region takes a pixel of the other.
  // What each may miss: the nerve, its band's end, where the 3×3 median of the colours (the
  // rule's input, lab_colour.h) turns the corner pixels dark (≤ 4 pixels); the tumour, its
  // outermost ring, where the dome's shading falls by up to 0.75·√(R² − (R − 1)²)/R = 0.18 of the
  // light within one pixel (ΔE > 6): at most one ring, 2πR ≈ 223 pixels, 5.6 % of its area.
  RegionGrower grower;
  const GrownRegion on_nerve = grower.Grow(colour, depth, 20, 50);
  ASSERT_TRUE(on_nerve.grown());
  EXPECT_EQ(cv::countNonZero(on_nerve.mask & ~nerve), 0);
  EXPECT_LE(cv::countNonZero(nerve & ~on_nerve.mask), 4);
  const GrownRegion on_tumour = grower.Grow(colour, depth, 80, 50);
  ASSERT_TRUE(on_tumour.grown());
  EXPECT_EQ(cv::countNonZero(on_tumour.mask & ~tumour), 0);
  EXPECT_LE(cv::countNonZero(tumour & ~on_tumour.mask), 223);
  EXPECT_NEAR(on_tumour.stats.mean_depth_m, cv::mean(depth, on_tumour.mask)[0], 1e-12);
}

TEST(RegionGrower, SeedHueBoundStopsASlowHueDrift) {
  // Colours turning by exactly 1° per column at constant brightness and depth (rotation in a
  // plane through the origin of RGB space): every neighbour step, 230·2·sin 0.5° = 4 levels of
  // RGB (ΔE < 3), passes the neighbour rule (T = 6), so without
  // a to-seed bound one click takes the whole image. With a bound of 14.5° from a seed in column
  // 30, columns 16…44 (≤ 14° away) join and 15, 45 (15°) do not; 8-bit rounding moves a colour by
  // ≤ 0.2° at brightness 230 and the noise widening adds ≤ 0.02°, inside the 0.5° margins.
  const int width = 61, height = 20;
  const cv::Vec3d a = cv::normalize(cv::Vec3d(1, 0.8, 0.3));
  cv::Vec3d b(0.2, 0.6, 1.0);
  b = cv::normalize(b - b.dot(a) * a);
  cv::Mat colour(height, width, CV_8UC3), depth(height, width, CV_32FC1, cv::Scalar(0.06f));
  for (int u = 0; u < width; ++u) {
    const double phi = (u - 10) * M_PI / 180.0;  // −10° … 50°: every channel positive
    const cv::Vec3d c = 230.0 * (std::cos(phi) * a + std::sin(phi) * b);
    for (int v = 0; v < height; ++v) colour.at<cv::Vec3b>(v, u) = Shade(c, 1.0);
  }
  RegionGrowerConfig unbounded;
  unbounded.max_seed_hue_angle_rad = std::nullopt;
  EXPECT_EQ(RegionGrower(unbounded).Grow(colour, depth, 30, 10).stats.pixel_count, width * height);

  RegionGrowerConfig bounded;
  bounded.max_seed_hue_angle_rad = 14.5 * M_PI / 180.0;
  const GrownRegion r = RegionGrower(bounded).Grow(colour, depth, 30, 10);
  EXPECT_EQ(r.stats.bounds, cv::Rect(16, 0, 29, height));
  EXPECT_EQ(r.stats.pixel_count, 29 * height);
}

TEST(RegionGrower, BackgroundClickIsAnOutcomeAndOutsideIsAnError) {
  cv::Mat colour(10, 12, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::Mat depth(10, 12, CV_32FC1, cv::Scalar(0.05f));
  depth.at<float>(4, 3) = 0.0f;
  depth.at<float>(5, 3) = std::numeric_limits<float>::quiet_NaN();
  RegionGrower grower;
  for (const cv::Point p : {cv::Point(3, 4), cv::Point(3, 5)}) {
    const GrownRegion r = grower.Grow(colour, depth, p.x, p.y);
    EXPECT_FALSE(r.grown());
    EXPECT_EQ(r.outcome, GrowOutcome::kNoSurface);
    EXPECT_NE(r.reason.find("(3, " + std::to_string(p.y) + ")"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("no surface"), std::string::npos) << r.reason;
    EXPECT_EQ(r.mask.size(), colour.size());
    EXPECT_EQ(cv::countNonZero(r.mask), 0);
    EXPECT_EQ(r.stats.pixel_count, 0);
  }
  // The two holes are excluded from the grown region; everything else joins.
  EXPECT_EQ(grower.Grow(colour, depth, 0, 0).stats.pixel_count, 10 * 12 - 2);
  EXPECT_THROW(grower.Grow(colour, depth, -1, 0), std::out_of_range);
  EXPECT_THROW(grower.Grow(colour, depth, 12, 0), std::out_of_range);
  EXPECT_THROW(grower.Grow(colour, depth, 0, 10), std::out_of_range);
}

TEST(RegionGrower, ConfigAndImagesAreValidated) {
  auto message = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "<no throw>";
  };
  RegionGrowerConfig s;
  s.edges.depth_rel = -0.1;
  EXPECT_NE(
      message([&] { RegionGrower g(s); }).find("RegionGrowerConfig: edges.depth_rel must be finite and >= 0, got -0.1"),
      std::string::npos);
  s = RegionGrowerConfig{};
  s.max_seed_hue_angle_rad = 2.0;
  EXPECT_NE(message([&] {
              RegionGrower g(s);
            }).find("RegionGrowerConfig: max_seed_hue_angle_rad must be in [0, pi/2] rad, got 2"),
            std::string::npos);
  s.max_seed_hue_angle_rad = NAN;
  EXPECT_NE(message([&] { RegionGrower g(s); }).find("max_seed_hue_angle_rad"), std::string::npos);
  s = RegionGrowerConfig{};
  s.seed_noise_levels = -1.0;
  EXPECT_NE(message([&] { RegionGrower g(s); }).find("RegionGrowerConfig: seed_noise_levels"), std::string::npos);

  RegionGrower grower;
  const cv::Mat rgb(4, 5, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat z(4, 5, CV_32FC1, cv::Scalar(0.1f));
  EXPECT_NE(message([&] { grower.Grow(cv::Mat(), z, 0, 0); }).find("CV_8UC3"), std::string::npos);
  EXPECT_NE(message([&] { grower.Grow(rgb, cv::Mat(4, 5, CV_64FC1), 0, 0); }).find("CV_32FC1"), std::string::npos);
  EXPECT_NE(message([&] { grower.Grow(rgb, cv::Mat(5, 4, CV_32FC1), 0, 0); }).find("size"), std::string::npos);
}

}  // namespace
}  // namespace hapnav::perception
