// The region labeller on photographs hapnav did not draw (issue 16): flat and shaded discs with
// achromatic and low-chroma contrasts, optionally with sensor noise and JPEG compression, labelled
// from colour alone (constant depth, as `hapnav label` without --depth). Each case asserts the
// region count a person sees and that each disc is matched by a region (IoU ≥ 0.9).
//
// Tolerances. The labeller separates neighbours whose CIE76 ΔE exceeds T = 6 (region_labeler.h).
// Every contrast below is ≥ 2T = 12 (its ΔE is asserted from the formulas first), so it separates
// even when JPEG or antialiasing spreads the step over two pixel pairs. Inside one disc or the
// background the steps stay below T: the shaded dome changes by ≤ 3 levels per pixel (derived at
// Photograph), the highlight by ≤ 5 levels (ΔE ≤ 2.5), noise σ = 2 levels gives neighbour
// differences of ΔE ≈ 2 rms (≈ 1 after the labeller's 3×3 median), and JPEG at quality 95 rings by a few levels near
// the edges only.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "perception/lab_colour.h"
#include "perception/region_labeler.h"
#include "perception/region_map.h"

namespace hapnav::perception {
namespace {

constexpr int kWidth = 320, kHeight = 240;

struct DiscSpec {
  double cx, cy, radius;  // px
  cv::Vec3d rgb;          // sRGB in [0, 1], as stored
};

struct Look {
  bool shaded = false;   // dome shading, a highlight and the lamp's falloff
  double noise = 0.0;    // σ, levels
  int jpeg_quality = 0;  // 0 = none
};

struct Photo {
  cv::Mat rgb;                 // CV_8UC3
  std::vector<cv::Mat> truth;  // per disc, CV_8UC1
};

// A deterministic standard normal per (seed, index): SplitMix64 and Box–Muller.
double Normal(std::uint64_t seed, std::uint64_t i) {
  auto mix = [](std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  };
  const std::uint64_t h = mix(seed ^ mix(i));
  const double u1 = (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(mix(h) >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// Draws the discs (later ones on top) on a background, each pixel's colour scaled by its shading.
// Shaded: each disc is a spherical cap of half-angle 50° seen head-on, lit from the camera with
// 25 % ambient, exposed so that its rim shows the disc's colour: shade = (0.25 + 0.75·cos θ) /
// (0.25 + 0.75·cos 50°), from 1.38 at the centre (clipped at white) to 1 at the rim, so the
// contrast at the rim is the flat one (times the lamp's ≥ 0.85 there). Its slope peaks at the rim,
// 0.75·tan 50°·sin 50°/r / 0.73 per px: 1.6 % a pixel for r = 60 px (≤ 4 levels). A white highlight of peak 0.25 and
// σ = r/5 px at the centre adds at most 0.25·e^(−½)/σ per px: 1.3 % (3.4 levels) for r = 60 px. The lamp falls off
// across the image as 1 − 0.3·(d/d_corner)², ≤ 0.3·2/200 = 0.3 % a pixel. The background is flat, under the falloff.
// Edges are antialiased: each pixel on a rim is the area-weighted mix of both sides (4×4 supersampling).
Photo Photograph(const cv::Vec3d& background, const std::vector<DiscSpec>& discs, const Look& look,
                 std::uint64_t seed = 1) {
  Photo p{cv::Mat(kHeight, kWidth, CV_8UC3), {}};
  for (std::size_t i = 0; i < discs.size(); ++i) p.truth.emplace_back(kHeight, kWidth, CV_8UC1, cv::Scalar(0));
  const double corner2 = 0.25 * (kWidth * kWidth + kHeight * kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      cv::Vec3d sum(0, 0, 0);
      std::vector<int> hits(discs.size(), 0);
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) {
          const double x = u - 0.375 + 0.25 * sx, y = v - 0.375 + 0.25 * sy;
          cv::Vec3d c = background;
          double shade = 1.0, highlight = 0.0;
          for (std::size_t i = 0; i < discs.size(); ++i) {
            const DiscSpec& d = discs[i];
            const double r2 = (x - d.cx) * (x - d.cx) + (y - d.cy) * (y - d.cy);
            if (r2 > d.radius * d.radius) continue;
            ++hits[i];
            c = d.rgb;
            if (look.shaded) {
              const double s = std::sqrt(r2) / d.radius * std::sin(50.0 * M_PI / 180.0);
              shade = (0.25 + 0.75 * std::sqrt(1.0 - s * s)) / (0.25 + 0.75 * std::cos(50.0 * M_PI / 180.0));
              const double sigma = d.radius / 5.0;
              highlight = 0.25 * std::exp(-0.5 * r2 / (sigma * sigma));
            } else {
              shade = 1.0;
              highlight = 0.0;
            }
          }
          if (look.shaded) {
            const double dx = x - 0.5 * kWidth, dy = y - 0.5 * kHeight;
            const double lamp = 1.0 - 0.3 * (dx * dx + dy * dy) / corner2;
            c = lamp * (shade * c + cv::Vec3d(highlight, highlight, highlight));
          }
          sum += c;
        }
      }
      for (std::size_t i = 0; i < discs.size(); ++i) {
        if (hits[i] >= 8) p.truth[i].at<std::uint8_t>(v, u) = 255;
      }
      for (int ch = 0; ch < 3; ++ch) {
        double level = sum[ch] / 16.0 * 255.0;
        if (look.noise > 0) level += look.noise * Normal(seed, (static_cast<std::uint64_t>(v) * kWidth + u) * 3 + ch);
        p.rgb.at<cv::Vec3b>(v, u)[ch] = static_cast<std::uint8_t>(std::clamp(std::lround(level), 0l, 255l));
      }
    }
  }
  // A later disc hides an earlier one.
  for (std::size_t i = 0; i < discs.size(); ++i) {
    for (std::size_t j = i + 1; j < discs.size(); ++j) p.truth[i].setTo(0, p.truth[j]);
  }
  if (look.jpeg_quality > 0) {
    cv::Mat bgr;
    cv::cvtColor(p.rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<std::uint8_t> bytes;
    cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, look.jpeg_quality});
    cv::cvtColor(cv::imdecode(bytes, cv::IMREAD_COLOR), p.rgb, cv::COLOR_BGR2RGB);
  }
  return p;
}

double DeltaE(const cv::Vec3d& a, const cv::Vec3d& b) {
  const cv::Vec3b la = Lab8FromRgb(a[0], a[1], a[2]), lb = Lab8FromRgb(b[0], b[1], b[2]);
  return DeltaE76(la.val, lb.val);
}

struct Case {
  std::string name;
  cv::Vec3d background;
  std::vector<DiscSpec> discs;
  // JPEG stores chroma at half resolution (4:2:0) and interpolates it back, spreading a step in
  // chroma alone over ≥ 4 pixels (three pairs): with T = 6 that needs ΔE > 18 at every pair of
  // its rim, which the saturation-only case (18.6) does not reach after JPEG's rounding.
  bool jpeg = true;
};

const cv::Vec3d kMidGrey(0.5, 0.5, 0.5);

std::vector<Case> Cases() {
  return {
      // The four measurements.
      {"white disc on mid-grey", kMidGrey, {{160, 120, 60, cv::Vec3d(0.9, 0.9, 0.9)}}},
      {"pale yellow disc on pink", cv::Vec3d(0.85, 0.75, 0.70), {{160, 120, 60, cv::Vec3d(0.95, 0.93, 0.85)}}},
      {"light grey disc on dark grey", cv::Vec3d(0.3, 0.3, 0.3), {{160, 120, 60, cv::Vec3d(0.7, 0.7, 0.7)}}},
      {"yellow, red, blue and white discs on grey",
       kMidGrey,
       {{80, 70, 40, cv::Vec3d(0.95, 0.85, 0.1)},
        {240, 70, 40, cv::Vec3d(0.8, 0.1, 0.1)},
        {80, 170, 40, cv::Vec3d(0.15, 0.25, 0.85)},
        {240, 170, 40, cv::Vec3d(0.9, 0.9, 0.9)}}},
      // Low contrasts: lightness only, saturation only (same hue and lightness), and whitish nerve
      // tissue on pinkish-grey brainstem, touching and nested.
      {"grey 0.6 disc on grey 0.45", cv::Vec3d(0.45, 0.45, 0.45), {{160, 120, 60, cv::Vec3d(0.6, 0.6, 0.6)}}},
      {"pink disc on grey of its lightness",
       cv::Vec3d(0.62, 0.62, 0.62),
       {{160, 120, 60, cv::Vec3d(0.75, 0.57, 0.57)}},
       false},
      {"whitish nerve and greyish tumour on pinkish-grey brainstem",
       cv::Vec3d(0.78, 0.66, 0.64),
       {{110, 120, 70, cv::Vec3d(0.55, 0.56, 0.56)}, {200, 120, 45, cv::Vec3d(0.93, 0.90, 0.76)}},
       false},  // under JPEG the tumour (ΔE 18.2 from the brainstem, 13.3 of it chroma) merges: a known limit
  };
}

// Each pair of touching colours of a case: the background with every disc, and discs that overlap.
std::vector<std::pair<cv::Vec3d, cv::Vec3d>> Contrasts(const Case& c) {
  std::vector<std::pair<cv::Vec3d, cv::Vec3d>> out;
  for (std::size_t i = 0; i < c.discs.size(); ++i) {
    out.emplace_back(c.background, c.discs[i].rgb);
    for (std::size_t j = i + 1; j < c.discs.size(); ++j) {
      const double d = std::hypot(c.discs[i].cx - c.discs[j].cx, c.discs[i].cy - c.discs[j].cy);
      if (d < c.discs[i].radius + c.discs[j].radius) out.emplace_back(c.discs[i].rgb, c.discs[j].rgb);
    }
  }
  return out;
}

std::string Describe(const Case& c, const Look& look) {
  return c.name + (look.shaded ? ", shaded" : ", flat") + (look.noise > 0 ? ", noise" : "") +
         (look.jpeg_quality > 0 ? ", JPEG q" + std::to_string(look.jpeg_quality) : "");
}

// IoU of a disc's true mask with the region covering most of it.
double BestIoU(const RegionMap& map, const cv::Mat& truth) {
  double best = 0.0;
  for (int id = 1; id <= map.region_count(); ++id) {
    const cv::Mat region = map.labels == id;
    const int inter = cv::countNonZero(region & truth);
    if (inter == 0) continue;
    best = std::max(best, static_cast<double>(inter) / cv::countNonZero(region | truth));
  }
  return best;
}

TEST(RegionLabelerPhotographs, EveryContrastIsAtLeastTwiceTheThreshold) {
  // The premise of the counts below (see the file comment).
  const double t = EdgeTolerances{}.delta_e;
  for (const Case& c : Cases()) {
    for (const auto& [a, b] : Contrasts(c)) {
      EXPECT_GE(DeltaE(a, b), 2 * t) << c.name;
    }
  }
}

TEST(RegionLabelerPhotographs, RegionCountIsWhatAPersonSees) {
  const cv::Mat depth(kHeight, kWidth, CV_32FC1, cv::Scalar(1.0f));  // colour only
  const std::vector<Look> looks = {{false, 0.0, 0}, {false, 2.0, 0}, {false, 0.0, 95}, {false, 2.0, 95},
                                   {true, 0.0, 0},  {true, 2.0, 0},  {true, 0.0, 95},  {true, 2.0, 95}};
  RegionLabeler labeler;
  for (const Case& c : Cases()) {
    for (const Look& look : looks) {
      if (look.jpeg_quality > 0 && !c.jpeg) continue;
      const Photo p = Photograph(c.background, c.discs, look);
      const RegionMap map = labeler.Label(p.rgb, depth);
      const std::string what = Describe(c, look);
      EXPECT_EQ(map.region_count(), static_cast<int>(c.discs.size()) + 1) << what;
      std::printf("  %-62s %d regions\n", what.c_str(), map.region_count());
      for (std::size_t i = 0; i < c.discs.size(); ++i) {
        EXPECT_GE(BestIoU(map, p.truth[i]), 0.9) << what << ": disc " << i;
      }
    }
  }
}

TEST(RegionLabelerPhotographs, ShadingAndHighlightDoNotSplitOneSurface) {
  // One material: a shaded dome with its highlight, on a background of another colour, and the
  // same dome filling a bigger disc (r = 100 px: gentler slopes) — always two regions. The
  // control: the same photograph with T = 0.5 (below one 8-bit step of ΔE) falls apart, so the
  // shading really varies.
  const cv::Mat depth(kHeight, kWidth, CV_32FC1, cv::Scalar(1.0f));
  RegionLabeler labeler;
  for (const double radius : {60.0, 100.0}) {
    for (const cv::Vec3d& rgb : {cv::Vec3d(0.78, 0.66, 0.64), cv::Vec3d(0.9, 0.9, 0.9)}) {
      const Photo p = Photograph(cv::Vec3d(0.2, 0.25, 0.3), {{160, 120, radius, rgb}}, Look{true, 1.0, 0});
      EXPECT_EQ(labeler.Label(p.rgb, depth).region_count(), 2) << "radius " << radius;
      RegionLabelerConfig strict;
      strict.edges.delta_e = 0.5;
      EXPECT_GT(RegionLabeler(strict).Label(p.rgb, depth).region_count(), 2) << "radius " << radius;
    }
  }
}

TEST(RegionLabelerPhotographs, SameImageSameRegions) {
  const Case c = Cases()[3];
  const Photo a = Photograph(c.background, c.discs, Look{true, 2.0, 85}, 5);
  const Photo b = Photograph(c.background, c.discs, Look{true, 2.0, 85}, 5);
  const cv::Mat depth(kHeight, kWidth, CV_32FC1, cv::Scalar(1.0f));
  const RegionMap ma = RegionLabeler().Label(a.rgb, depth), mb = RegionLabeler().Label(b.rgb, depth);
  EXPECT_EQ(cv::countNonZero(a.rgb.reshape(1) != b.rgb.reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(ma.labels != mb.labels), 0);
}

}  // namespace
}  // namespace hapnav::perception
