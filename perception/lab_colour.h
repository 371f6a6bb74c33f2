#pragma once
// CIELAB colour of 8-bit images and the CIE76 colour difference ΔE*ab between two pixels: the
// perceptual colour distance of the region labeller and the click-seeded grower (region_labeler.h).
//
// Encoding. An image's RGB8 bytes are read as sRGB (IEC 61966-2-1: the transfer function, then the
// sRGB primaries to CIE XYZ under D65), as any viewer displays them — the renderer writes its
// linear light values straight to 8 bits, so its images are judged as they look, not as they were
// computed. L*, a*, b* follow CIE 15 (L* = 116·f(Y/Yn) − 16, f(t) = t^(1/3) above (6/29)³, linear
// below) and are stored in OpenCV's 8-bit Lab layout (that of cv::COLOR_RGB2Lab on CV_8UC3):
//   L8 = round(L* · 255/100) ∈ [0, 255],   a8 = round(a*) + 128,   b8 = round(b*) + 128,
// a* and b* clipped to [−128, 127] (saturated sRGB blues and greens reach |b*| ≈ 108). The rounding
// is at most 0.2 units in L* and 0.5 in a*, b*. The conversion is hapnav's own (srgb_lab.h: a
// decoding table, the matrix in float and a vectorised cube root), within 0.0025 in L*, 0.011 in
// a* and 0.0043 in b* of the double-precision formulas before rounding, so an encoded pixel is
// within √(0.2025² + 0.511² + 0.5043²) < 0.75 ΔE of its exact colour; the same bytes on every run
// and x86-64 machine. It differs from cv::cvtColor's fixed-point tables (and its 6-digit matrix
// and white) by at most 2 levels in a channel, on about 10 % of the channels of a sampled RGB cube
// — far below T (region_labeler.h); cv::cvtColor was half the labelling time.
//
// ΔE*ab (CIE76) = √(ΔL*² + Δa*² + Δb*²). In the 8-bit encoding, 2601·ΔE² is an exact integer:
//   2601·ΔE² = 400·ΔL8² + 2601·(Δa8² + Δb8²)     (since (100/255)² = 400/2601),
// at most 400·255² + 2·2601·255² < 2³¹, so rules compare it with 2601·T² in int32 arithmetic and
// give the same answer in vectorised and scalar code.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace hapnav::perception {

/// 2601·ΔE*ab² (CIE76) between two 8-bit Lab pixels (3 bytes each, L8 a8 b8): an exact integer.
inline std::int32_t ScaledDeltaE2(const std::uint8_t* p, const std::uint8_t* q) {
  const std::int32_t dl = p[0] - q[0], da = p[1] - q[1], db = p[2] - q[2];
  return 400 * dl * dl + 2601 * (da * da + db * db);
}

/// ΔE*ab (CIE76) between two 8-bit Lab pixels.
double DeltaE76(const std::uint8_t* lab_p, const std::uint8_t* lab_q);

/// Converts an RGB8 image (CV_8UC3, R first, read as sRGB) to 8-bit Lab (CV_8UC3, see above),
/// reusing `lab`'s buffer when it has the right size and type (and is not the image's). Throws
/// std::invalid_argument on an empty image or another type.
void ToLab8(const cv::Mat& rgb, cv::Mat& lab);

/// The colour the edge rule compares (region_labeler.h): ToLab8, then a 3×3 median of each of L8,
/// a8, b8 (replicated border; median3.h, the values of cv::medianBlur). The median removes sensor
/// noise — a neighbour difference's spread falls to about 0.45× (the median of 9 samples has 0.42×
/// a sample's σ for Gaussian noise; the two pixels' medians overlap in 6 of their 9 samples, which
/// correlates them further) — while keeping steps where they are, antialiased or not, and linear
/// shading gradients unchanged; structures at most 1 pixel wide vanish (the labeller absorbs
/// structures ≤ 2 pixels wide anyway). Writes the result interleaved to `lab` (CV_8UC3) and as
/// planes to `planes` (CV_8UC1, 3·rows × cols: the L8 rows, then the a8 rows, then the b8 rows), in
/// one pass over the image (conversion, median and interleaving row by row). Throws as ToLab8.
void ToEdgeLab8(const cv::Mat& rgb, cv::Mat& lab, cv::Mat& planes);

/// ToEdgeLab8's interleaved output one row at a time, converted when first asked for: for callers
/// that read only some rows of a view (the click-seeded grower, region_grower.h). Row y holds the
/// same bytes as row y of ToEdgeLab8's `lab`. Rows are converted in aligned blocks of 8 (with
/// the unfiltered rows around them, each converted once per Reset).
class EdgeLab8Rows {
 public:
  /// Starts on a new image (kept by reference count until the next Reset), reusing the buffers
  /// when the size is unchanged. Throws as ToLab8.
  void Reset(const cv::Mat& rgb);
  /// The 3·cols bytes L8 a8 b8 … of row y, 0 ≤ y < rows; valid until the next Reset.
  const std::uint8_t* Row(int y) {
    if (!done_[static_cast<std::size_t>(y)]) Convert(y);
    return lab_.ptr<std::uint8_t>(y);
  }

 private:
  void Convert(int y);
  void ConvertRow(int y);
  const std::uint8_t* Raw(int y);

  cv::Mat rgb_;
  cv::Mat raw_;  // row y: the unfiltered L8, a8 and b8 planes of the image's row y
  cv::Mat lab_;
  std::vector<std::uint8_t> raw_done_, done_, median_;
};

/// One colour (R, G, B in [0, 1], sRGB-encoded as stored in an 8-bit image, before rounding) as
/// 8-bit Lab: rounds to RGB8 and converts as ToLab8 does.
cv::Vec3b Lab8FromRgb(double r, double g, double b);

}  // namespace hapnav::perception
