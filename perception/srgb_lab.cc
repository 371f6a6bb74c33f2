#include "perception/srgb_lab.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "perception/vector_clones.h"

namespace hapnav::perception {
namespace {

// CIE 15: (6/29)³, 1/(3·(6/29)²) = 841/108 and 4/29.
constexpr float kEpsilon = 216.0f / 24389.0f;
constexpr float kLinearSlope = 841.0f / 108.0f;
constexpr float kLinearOffset = 4.0f / 29.0f;
// r₀ = t^(−1/3) to 3.5 %: a float's bits read as an integer are ≈ 2²³·(log₂ t + 127), so this
// constant minus a third of them is ≈ 2²³·(−log₂ t / 3 + 127), the bits of t^(−1/3) (the
// constant's low bits are tuned for the smallest maximum error over a binade).
constexpr std::int32_t kCubeRootMagic = 0x2a511800;

// IEC 61966-2-1's matrix, each row divided by its sum (the D65 white: 0.9505, 1, 1.0890).
constexpr double kMatrix[3][3] = {{0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}};
constexpr double kWhite[3] = {0.9505, 1.0, 1.0890};
#define HAPNAV_M(i, j) static_cast<float>(kMatrix[i][j] / kWhite[i])
constexpr float kXr = HAPNAV_M(0, 0), kXg = HAPNAV_M(0, 1), kXb = HAPNAV_M(0, 2);
constexpr float kYr = HAPNAV_M(1, 0), kYg = HAPNAV_M(1, 1), kYb = HAPNAV_M(1, 2);
constexpr float kZr = HAPNAV_M(2, 0), kZg = HAPNAV_M(2, 1), kZb = HAPNAV_M(2, 2);
#undef HAPNAV_M

// sRGB decoding of every byte, in double, rounded to float once.
const std::array<float, 256>& LinearTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int c = 0; c < 256; ++c) {
      const double v = c / 255.0;
      t[static_cast<std::size_t>(c)] =
          static_cast<float>(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table;
}

// Bits of `yes` where mask is all ones, of `no` where it is 0.
inline float Select(std::int32_t mask, float yes, float no) {
  return std::bit_cast<float>((std::bit_cast<std::int32_t>(yes) & mask) | (std::bit_cast<std::int32_t>(no) & ~mask));
}

// CIE 15's f(t) for t ≥ 0, without branches or float compare-and-select (which GCC's default
// -ftrapping-math keeps from vectorising): both segments are computed — the root of max(t, ε),
// so never of 0 — and one picked by a bit mask.
inline float LabF(float t) {
  const std::int32_t cube = -static_cast<std::int32_t>(t > kEpsilon);
  const float tc = Select(cube, t, kEpsilon);
  const float third = static_cast<float>(std::bit_cast<std::int32_t>(tc)) * (1.0f / 3.0f);
  const float y = std::bit_cast<float>(kCubeRootMagic + static_cast<std::int32_t>(third));
  const float y3 = y * y * y;
  const float root = y * (y3 + (tc + tc)) / ((y3 + y3) + tc);
  return Select(cube, root, t * kLinearSlope + kLinearOffset);
}

// One pixel: decoding (three table look-ups), XYZ and L*a*b*.
inline void LabPixel(const std::uint8_t* rgb, const float* table, float& l, float& a, float& b) {
  const float lr = table[rgb[0]], lg = table[rgb[1]], lb = table[rgb[2]];
  const float fx = LabF(kXr * lr + kXg * lg + kXb * lb);
  const float fy = LabF(kYr * lr + kYg * lg + kYb * lb);
  const float fz = LabF(kZr * lr + kZg * lg + kZb * lb);
  l = 116.0f * fy - 16.0f;
  a = 500.0f * (fx - fy);
  b = 200.0f * (fy - fz);
}

// Rounds half up and clips to [0, 255], in integers (float min/max would not vectorise, see
// LabF): truncation toward 0 then the clamp is floor then the clamp (both give 0 below 0).
inline std::uint8_t Byte(float v) {
  return static_cast<std::uint8_t>(std::clamp(static_cast<std::int32_t>(v), 0, 255));
}

// One pixel as 8-bit Lab, written to l8[i], a8[i], b8[i] (stride 1 for planes, 3 interleaved).
inline void Lab8Pixel(const std::uint8_t* rgb, const float* table, std::uint8_t* l8, std::uint8_t* a8,
                      std::uint8_t* b8) {
  float l, a, b;
  LabPixel(rgb, table, l, a, b);
  *l8 = Byte(l * (255.0f / 100.0f) + 0.5f);
  *a8 = Byte(a + 128.5f);
  *b8 = Byte(b + 128.5f);
}

// The kernels run over a row in chunks of kChunk pixels, a fixed trip count that GCC vectorises
// without a scalar tail (a scalar pixel costs about as much as a vector of 8); the last chunk is
// moved back to end at n and recomputes up to kChunk − 1 pixels. Rows shorter than a chunk run
// pixel by pixel.
constexpr int kChunk = 32;

HAPNAV_VECTOR_CLONES
void LabKernel(const std::uint8_t* __restrict rgb, const float* __restrict table, int n, float* __restrict l,
               float* __restrict a, float* __restrict b) {
  if (n < kChunk) {
    for (int i = 0; i < n; ++i) LabPixel(rgb + 3 * i, table, l[i], a[i], b[i]);
    return;
  }
  for (int start = 0; start < n; start += kChunk) {
    const int s = std::min(start, n - kChunk);
    for (int k = 0; k < kChunk; ++k) LabPixel(rgb + 3 * (s + k), table, l[s + k], a[s + k], b[s + k]);
  }
}

// kStride 1: three planes; 3: interleaved (l8, a8, b8 = lab, lab + 1, lab + 2).
// Inlined into each clone below, so that it is compiled for that clone's target.
template <int kStride>
[[gnu::always_inline]] inline void Lab8Kernel(const std::uint8_t* __restrict rgb, const float* __restrict table, int n,
                                              std::uint8_t* __restrict l8, std::uint8_t* __restrict a8,
                                              std::uint8_t* __restrict b8) {
  if (n < kChunk) {
    for (int i = 0; i < n; ++i) {
      Lab8Pixel(rgb + 3 * i, table, l8 + kStride * i, a8 + kStride * i, b8 + kStride * i);
    }
    return;
  }
  // Stage by stage over the chunk (the same operations per pixel as Lab8Pixel, so the same
  // bytes): the vectors of one stage are independent, which keeps more of them in flight than
  // one pixel group's chain of dependent steps.
  for (int start = 0; start < n; start += kChunk) {
    const int s = std::min(start, n - kChunk);
    float t[3][kChunk];
    for (int k = 0; k < kChunk; ++k) {
      const std::uint8_t* px = rgb + 3 * (s + k);
      const float lr = table[px[0]], lg = table[px[1]], lb = table[px[2]];
      t[0][k] = kXr * lr + kXg * lg + kXb * lb;
      t[1][k] = kYr * lr + kYg * lg + kYb * lb;
      t[2][k] = kZr * lr + kZg * lg + kZb * lb;
    }
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < kChunk; ++k) t[c][k] = LabF(t[c][k]);
    }
    for (int k = 0; k < kChunk; ++k) {
      const int i = s + k;
      const float fx = t[0][k], fy = t[1][k], fz = t[2][k];
      const float l = 116.0f * fy - 16.0f;
      const float a = 500.0f * (fx - fy);
      const float b = 200.0f * (fy - fz);
      l8[kStride * i] = Byte(l * (255.0f / 100.0f) + 0.5f);
      a8[kStride * i] = Byte(a + 128.5f);
      b8[kStride * i] = Byte(b + 128.5f);
    }
  }
}

HAPNAV_VECTOR_CLONES
void Lab8PlanesKernel(const std::uint8_t* __restrict rgb, const float* __restrict table, int n,
                      std::uint8_t* __restrict l8, std::uint8_t* __restrict a8, std::uint8_t* __restrict b8) {
  Lab8Kernel<1>(rgb, table, n, l8, a8, b8);
}

HAPNAV_VECTOR_CLONES
void Lab8InterleavedKernel(const std::uint8_t* __restrict rgb, const float* __restrict table, int n,
                           std::uint8_t* __restrict lab) {
  Lab8Kernel<3>(rgb, table, n, lab, lab + 1, lab + 2);
}

}  // namespace

void SrgbToLabRow(const std::uint8_t* rgb, int n, float* l, float* a, float* b) {
  LabKernel(rgb, LinearTable().data(), n, l, a, b);
}

void SrgbToLab8Row(const std::uint8_t* rgb, int n, std::uint8_t* lab) {
  Lab8InterleavedKernel(rgb, LinearTable().data(), n, lab);
}

void SrgbToLab8Planes(const std::uint8_t* rgb, int n, std::uint8_t* l8, std::uint8_t* a8, std::uint8_t* b8) {
  Lab8PlanesKernel(rgb, LinearTable().data(), n, l8, a8, b8);
}

}  // namespace hapnav::perception
