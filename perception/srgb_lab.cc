#include "perception/srgb_lab.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "perception/vector_clones.h"

namespace hapnav::perception {
namespace {

// Pixels per block: the float scratch (3 rows of 256 floats) stays on the stack, in L1.
constexpr int kBlock = 256;

// CIE 15: (6/29)³, 1/(3·(6/29)²) = 841/108 and 4/29.
constexpr float kEpsilon = 216.0f / 24389.0f;
constexpr float kLinearSlope = 841.0f / 108.0f;
constexpr float kLinearOffset = 4.0f / 29.0f;
// r₀ = t^(−1/3) to 3.5 %: the float's bits read as an integer are ≈ 2²³·(log₂ t + 127), so
// subtracting a third of them from this constant divides the exponent by −3.
constexpr std::int32_t kInverseCubeRootMagic = 0x54a21d2a;
constexpr int kNewtonSteps = 2;

// IEC 61966-2-1's matrix, each row divided by its sum (the D65 white: 0.9505, 1, 1.0890).
constexpr double kMatrix[3][3] = {
    {0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}};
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
  float r = std::bit_cast<float>(kInverseCubeRootMagic - static_cast<std::int32_t>(third));
  const float tc3 = tc * (1.0f / 3.0f);
  for (int k = 0; k < kNewtonSteps; ++k) {
    const float r2 = r * r;
    r = r * (4.0f / 3.0f - tc3 * (r2 * r));
  }
  return Select(cube, tc * (r * r), t * kLinearSlope + kLinearOffset);
}

// n ≤ kBlock pixels: decoding (table look-ups, gathered where AVX2 has them), XYZ and L*a*b*.
HAPNAV_VECTOR_CLONES
void LabBlock(const std::uint8_t* __restrict rgb, const float* __restrict table, int n, float* __restrict l_out,
              float* __restrict a_out, float* __restrict b_out) {
  for (int i = 0; i < n; ++i) {
    const float r = table[rgb[3 * i]], g = table[rgb[3 * i + 1]], b = table[rgb[3 * i + 2]];
    const float fx = LabF(kXr * r + kXg * g + kXb * b);
    const float fy = LabF(kYr * r + kYg * g + kYb * b);
    const float fz = LabF(kZr * r + kZg * g + kZb * b);
    l_out[i] = 116.0f * fy - 16.0f;
    a_out[i] = 500.0f * (fx - fy);
    b_out[i] = 200.0f * (fy - fz);
  }
}

// Rounds half up and clips to [0, 255], in integers (float min/max would not vectorise, see
// LabF): truncation toward 0 then the clamp is floor then the clamp (both give 0 below 0).
inline std::uint8_t Byte(float v) {
  return static_cast<std::uint8_t>(std::clamp(static_cast<std::int32_t>(v), 0, 255));
}

HAPNAV_VECTOR_CLONES
void EncodeBlock(const float* __restrict l, const float* __restrict a, const float* __restrict b, int n,
                 std::uint8_t* __restrict lab) {
  for (int i = 0; i < n; ++i) {
    lab[3 * i] = Byte(l[i] * (255.0f / 100.0f) + 0.5f);
    lab[3 * i + 1] = Byte(a[i] + 128.5f);
    lab[3 * i + 2] = Byte(b[i] + 128.5f);
  }
}

HAPNAV_VECTOR_CLONES
void EncodePlanarBlock(const float* __restrict l, const float* __restrict a, const float* __restrict b, int n,
                       std::uint8_t* __restrict l8, std::uint8_t* __restrict a8, std::uint8_t* __restrict b8) {
  for (int i = 0; i < n; ++i) {
    l8[i] = Byte(l[i] * (255.0f / 100.0f) + 0.5f);
    a8[i] = Byte(a[i] + 128.5f);
    b8[i] = Byte(b[i] + 128.5f);
  }
}

}  // namespace

void SrgbToLabRow(const std::uint8_t* rgb, int n, float* l, float* a, float* b) {
  const float* table = LinearTable().data();
  for (int i = 0; i < n; i += kBlock) LabBlock(rgb + 3 * i, table, std::min(kBlock, n - i), l + i, a + i, b + i);
}

void SrgbToLab8Row(const std::uint8_t* rgb, int n, std::uint8_t* lab) {
  const float* table = LinearTable().data();
  alignas(32) float l[kBlock], a[kBlock], b[kBlock];
  for (int i = 0; i < n; i += kBlock) {
    const int m = std::min(kBlock, n - i);
    LabBlock(rgb + 3 * i, table, m, l, a, b);
    EncodeBlock(l, a, b, m, lab + 3 * i);
  }
}

void SrgbToLab8Planes(const std::uint8_t* rgb, int n, std::uint8_t* l8, std::uint8_t* a8, std::uint8_t* b8) {
  const float* table = LinearTable().data();
  alignas(32) float l[kBlock], a[kBlock], b[kBlock];
  for (int i = 0; i < n; i += kBlock) {
    const int m = std::min(kBlock, n - i);
    LabBlock(rgb + 3 * i, table, m, l, a, b);
    EncodePlanarBlock(l, a, b, m, l8 + i, a8 + i, b8 + i);
  }
}

}  // namespace hapnav::perception
