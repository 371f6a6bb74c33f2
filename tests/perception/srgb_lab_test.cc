#include "perception/srgb_lab.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "perception/lab_colour.h"

namespace hapnav::perception {
namespace {

// The reference: IEC 61966-2-1 and CIE 15 in double precision, the white (Xn, Yn, Zn) being the
// matrix times (1, 1, 1), as srgb_lab.h states.
std::array<double, 3> ReferenceLab(int r8, int g8, int b8) {
  auto decode = [](int c) {
    const double v = c / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double r = decode(r8), g = decode(g8), b = decode(b8);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.9505;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.0890;
  auto f = [](double t) {
    const double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
  };
  return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

// Every grey level and a cube sampled every 5 levels (0, 5, …, 255 per channel: 140 608 colours).
std::vector<std::uint8_t> TestColours() {
  std::vector<std::uint8_t> rgb;
  for (int v = 0; v < 256; ++v) rgb.insert(rgb.end(), {std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)});
  for (int r = 0; r < 256; r += 5) {
    for (int g = 0; g < 256; g += 5) {
      for (int b = 0; b < 256; b += 5) rgb.insert(rgb.end(), {std::uint8_t(r), std::uint8_t(g), std::uint8_t(b)});
    }
  }
  return rgb;
}

// Tolerances of the float conversion. The cube root (one Halley step from a bit estimate) is
// within ±2.1e-5 (relative, f ≤ 1) of the exact root over every float of its segment; float
// rounding of the table and the matrix adds a few 1e-7, so |Δf| ≤ 2.2e-5. L* = 116 f_y − 16, and
// a* = 500 (f_x − f_y), b* = 200 (f_y − f_z) take the errors of two roots of either sign: hence
// |ΔL*| ≤ 116·2.2e-5 = 2.6e-3, |Δa*| ≤ 500·4.4e-5 = 0.022, |Δb*| ≤ 200·4.4e-5 = 8.8e-3.
constexpr double kTolL = 2.6e-3, kTolA = 0.022, kTolB = 8.8e-3;

TEST(SrgbLab, FloatConversionMatchesTheCieFormulasInDouble) {
  const std::vector<std::uint8_t> rgb = TestColours();
  const int n = static_cast<int>(rgb.size() / 3);
  std::vector<float> l(n), a(n), b(n);
  SrgbToLabRow(rgb.data(), n, l.data(), a.data(), b.data());
  double max_l = 0, max_a = 0, max_b = 0;
  for (int i = 0; i < n; ++i) {
    const auto ref = ReferenceLab(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    max_l = std::max(max_l, std::abs(l[i] - ref[0]));
    max_a = std::max(max_a, std::abs(a[i] - ref[1]));
    max_b = std::max(max_b, std::abs(b[i] - ref[2]));
  }
  RecordProperty("max_error_L", std::to_string(max_l));
  RecordProperty("max_error_a", std::to_string(max_a));
  RecordProperty("max_error_b", std::to_string(max_b));
  std::printf("max |error| vs double: L* %.2e, a* %.2e, b* %.2e\n", max_l, max_a, max_b);
  EXPECT_LE(max_l, kTolL);
  EXPECT_LE(max_a, kTolA);
  EXPECT_LE(max_b, kTolB);
}

TEST(SrgbLab, EightBitEncodingRoundsTheReference) {
  // L8 = round(L*·2.55) and a8 = round(a*) + 128: each within half a level plus the float error
  // (scaled by 2.55 for L8) of the exact value; no test colour reaches the a*, b* clip.
  const std::vector<std::uint8_t> rgb = TestColours();
  const int n = static_cast<int>(rgb.size() / 3);
  std::vector<std::uint8_t> lab(rgb.size()), l8(n), a8(n), b8(n);
  SrgbToLab8Row(rgb.data(), n, lab.data());
  SrgbToLab8Planes(rgb.data(), n, l8.data(), a8.data(), b8.data());
  int plane_mismatches = 0;
  for (int i = 0; i < n; ++i) {
    const auto ref = ReferenceLab(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    ASSERT_NEAR(lab[3 * i], ref[0] * 2.55, 0.5 + 2.55 * kTolL) << i;
    ASSERT_NEAR(lab[3 * i + 1] - 128.0, ref[1], 0.5 + kTolA) << i;
    ASSERT_NEAR(lab[3 * i + 2] - 128.0, ref[2], 0.5 + kTolB) << i;
    plane_mismatches += (l8[i] != lab[3 * i]) + (a8[i] != lab[3 * i + 1]) + (b8[i] != lab[3 * i + 2]);
  }
  EXPECT_EQ(plane_mismatches, 0);
}

TEST(SrgbLab, GreysAreNeutralAndLightnessGrowsWithLevel) {
  // a* = b* = 0 exactly for greys (the white is the matrix's row sums); the float error (≤ 0.0125)
  // cannot move them off 128. L8 never decreases with the grey level and spans 0..255.
  std::vector<std::uint8_t> rgb;
  for (int v = 0; v < 256; ++v) rgb.insert(rgb.end(), {std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)});
  std::vector<std::uint8_t> lab(rgb.size());
  SrgbToLab8Row(rgb.data(), 256, lab.data());
  for (int v = 0; v < 256; ++v) {
    EXPECT_EQ(lab[3 * v + 1], 128) << v;
    EXPECT_EQ(lab[3 * v + 2], 128) << v;
    if (v > 0) {
      EXPECT_GE(lab[3 * v], lab[3 * (v - 1)]) << v;
    }
  }
  EXPECT_EQ(lab[0], 0);
  EXPECT_EQ(lab[3 * 255], 255);
}

TEST(SrgbLab, CloseToOpenCvsLab) {
  // cv::cvtColor's 8-bit Lab uses a 6-digit matrix and white and fixed-point tables; on the sampled
  // cube it differs from ours by at most 2 levels in a channel — 2 levels are ΔE ≤ 2 (0.8 in L8),
  // a third of T = 6.
  const std::vector<std::uint8_t> rgb = TestColours();
  const int n = static_cast<int>(rgb.size() / 3);
  const cv::Mat image(1, n, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat ours, theirs;
  ToLab8(image, ours);
  cv::cvtColor(image, theirs, cv::COLOR_RGB2Lab);
  cv::Mat diff;
  cv::absdiff(ours.reshape(1), theirs.reshape(1), diff);
  double max_diff = 0;
  cv::minMaxLoc(diff, nullptr, &max_diff);
  std::printf("max |ours - cv::cvtColor| = %.0f levels; channels differing: %.2f %%\n", max_diff,
              100.0 * cv::countNonZero(diff) / static_cast<double>(diff.total()));
  EXPECT_LE(max_diff, 2.0);
}

TEST(SrgbLab, RowsOfAnyLengthAndInPlaceImages) {
  // Lengths around the kernel's block of 256 pixels give the same bytes as one long row; ToLab8
  // onto its own input converts (the output gets a buffer of its own).
  const std::vector<std::uint8_t> rgb = TestColours();
  std::vector<std::uint8_t> whole(rgb.size());
  SrgbToLab8Row(rgb.data(), static_cast<int>(rgb.size() / 3), whole.data());
  for (const int len : {0, 1, 7, 255, 256, 257, 1000}) {
    std::vector<std::uint8_t> part(3 * static_cast<std::size_t>(len) + 1, 77);
    SrgbToLab8Row(rgb.data(), len, part.data());
    EXPECT_TRUE(std::equal(part.begin(), part.end() - 1, whole.begin())) << len;
    EXPECT_EQ(part.back(), 77) << len;  // nothing written past the row
  }
  cv::Mat image(3, 100, CV_8UC3);
  std::copy(rgb.begin(), rgb.begin() + 900, image.data);
  cv::Mat expected;
  ToLab8(image, expected);
  ToLab8(image, image);
  EXPECT_EQ(cv::countNonZero(cv::Mat(expected != image).reshape(1)), 0);
}

}  // namespace
}  // namespace hapnav::perception
