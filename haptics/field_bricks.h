#pragma once
// The sample storage of a voxel distance field: a narrow band of 8³-sample bricks, each sample
// four 16-bit fixed-point channels {φ, ∂x φ, ∂y φ, ∂z φ} (docs/design.md §5, §9 field memory;
// docs/benchmarks.md "Distance fields").

#include <cstddef>
#include <cstdint>
#include <vector>

#include "haptics/geometry_types.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hapnav::haptics {

/// The samples of one field's sample box (dims per axis, x-fastest lattice), kept only in the
/// bricks that hold a corner of a cell with a corner below the band (Pack), and read as the
/// trilinear blend of a cell's 8 corners.
///
/// Layout: the box is cut into bricks of kBrick³ samples (brick b holds samples 8b .. 8b + 7 per
/// axis, no overlap); a table with one int32 per brick gives its first sample in the pool, or
/// kAbsent. A sample is 8 bytes, {φ/phi_step, g_x/gradient_step, g_y/…, g_z/…} as int16, so the
/// two corners of a cell along x are one 16-byte load when they share a brick.
///
/// Quantisation: φ (m) is rounded to the nearest multiple of phi_step (ties away from zero, so
/// Q(−a) = −Q(a) and a face between ∓s/2 samples still reads 0), phi_step = (h_min/2)·2^−k with
/// the largest k for which every stored |φ| fits in 32 767 steps: −h_min/2 is a step, so every
/// value ≤ −h_min/2 stays ≤ −h_min/2, and rounding is monotone, so min(exact, smoothed) stays ≤
/// exact. Error ≤ phi_step/2 per sample, and so per reading (a convex blend). The gradient (world
/// frame, dimensionless, |components| ≤ √3 for the samples' central differences) is rounded to
/// gradient_step = max |component| / 32 767: error ≤ gradient_step/2 per component. (The band's
/// φ near its outer edge is padding + a cell diagonal; the step is set by the larger of that and
/// the deepest inside sample, e.g. 0.24 µm for a 1 mm nerve at 0.25 mm voxels.)
///
/// Reading: Corners finds a cell's 8 samples, Blend blends them (trilinear, in float on the exact
/// int16 values), the caller scales by the steps; BlendPhi is Blend's φ alone, the same bits.
/// All are noexcept and allocation free; the storage is immutable after Pack.
///
/// Memory: kBytesPerSample per sample of a kept brick, plus 8 bytes per brick of the box (its
/// place in the pool, and for an absent brick its least φ, CornerMinimum).
class FieldBricks {
 public:
  static constexpr int kBrick = 8;
  static constexpr int kBrickSamples = kBrick * kBrick * kBrick;
  static constexpr std::int32_t kAbsent = -1;
  static constexpr std::size_t kBytesPerSample = 4 * sizeof(std::int16_t);

  FieldBricks() = default;

  /// Quantises and packs the dense samples: phi_m and gradient_W (3 per sample) over `dims`
  /// (x-fastest), keeping the bricks that hold a corner of a cell with a corner φ < band_m.
  /// h_min_m: the lattice's finest spacing (> 0).
  static FieldBricks Pack(const Index3& dims, const std::vector<float>& phi_m, const std::vector<float>& gradient_W,
                          double band_m, double h_min_m);

  /// An upper bound of the phi_step_m() that Pack(…, phi_m, …, band_m, h_min_m) chooses (twice the
  /// largest |φ| it may store over the steps): for a caller that must keep a margin of the
  /// rounding before packing.
  static double PhiStepBound(const std::vector<float>& phi_m, double band_m, double h_min_m);

  /// For any cell: the least over its 8 corners of the stored φ (m), or for a corner in an absent
  /// brick the least unquantised φ of that brick. Every corner's value, stored or not, is ≥ it
  /// − phi_step/2. For reading outside the band (VoxelDistanceField), not the inner loop.
  double CornerMinimum(int i, int j, int k) const noexcept;
  /// φ_m rounded as the samples are (to the nearest multiple of phi_step_m()).
  double Quantise(double phi_m) const noexcept;

  double phi_step_m() const noexcept { return phi_step_; }
  double gradient_step() const noexcept { return gradient_step_; }
  std::size_t brick_count() const noexcept { return pool_.size() / (4 * kBrickSamples); }
  std::size_t table_size() const noexcept { return table_.size(); }
  /// Bytes of the pool, the table and the absent bricks' minima.
  std::size_t memory_bytes() const noexcept {
    return pool_.size() * sizeof(std::int16_t) + table_.size() * (sizeof(std::int32_t) + sizeof(float));
  }

  /// Where the 8 corners of a cell are (Corners).
  enum class Cell : std::uint8_t {
    kAbsent,    ///< a corner is in an absent brick: the cell is outside the band
    kOneBrick,  ///< all in one brick, at fixed offsets from corner[0] (the only one set)
    kSpread,    ///< across bricks: corner[0 .. 8) set
  };

  /// The 8 corners of the cell with lower corner (i, j, k) (0 ≤ i ≤ dims.x − 2, …), corner c =
  /// x + 2y + 4z. Inline, as Blend: they are the haptic read's inner loop.
  Cell Corners(int i, int j, int k, const std::int16_t* corner[8]) const noexcept {
    constexpr int kMask = kBrick - 1;
    const std::size_t bx = static_cast<std::size_t>(bricks_.x()), bxy = bx * static_cast<std::size_t>(bricks_.y());
    const int li = i & kMask, lj = j & kMask, lk = k & kMask;
    if (li != kMask && lj != kMask && lk != kMask) [[likely]] {
      // The whole cell in one brick: corners at fixed offsets from the first.
      const std::int32_t first = table_[static_cast<std::size_t>(i >> 3) + bx * static_cast<std::size_t>(j >> 3) +
                                        bxy * static_cast<std::size_t>(k >> 3)];
      if (first == kAbsent) return Cell::kAbsent;
      corner[0] = pool_.data() + first + 4 * (li + kBrick * (lj + kBrick * lk));
      return Cell::kOneBrick;
    }
    bool present = true;
    for (int c = 0; c < 8; ++c) {
      const int x = i + (c & 1), y = j + ((c >> 1) & 1), z = k + ((c >> 2) & 1);
      const std::int32_t first = table_[static_cast<std::size_t>(x >> 3) + bx * static_cast<std::size_t>(y >> 3) +
                                        bxy * static_cast<std::size_t>(z >> 3)];
      present &= first != kAbsent;
      const int local = (x & kMask) + kBrick * ((y & kMask) + kBrick * (z & kMask));
      corner[c] = pool_.data() + (first == kAbsent ? 0 : first) + 4 * local;
    }
    return present ? Cell::kSpread : Cell::kAbsent;
  }

  /// The trilinear blend of a cell's 8 corners (as Corners gave them, `cell` not kAbsent) in steps
  /// (scale by phi_step_m(), gradient_step()), all four channels at once: along x, then y, then
  /// z, the same operations whichever the layout.
  static void Blend(Cell cell, const std::int16_t* const c[8], float tx, float ty, float tz, float out[4]) noexcept {
    if (cell == Cell::kOneBrick) {
      BlendOneBrick(c[0], tx, ty, tz, out);
    } else {
      BlendCorners(c, tx, ty, tz, out);
    }
  }

  /// Blend's φ channel alone (the same bits: the same float operations on lane 0), in steps.
  static float BlendPhi(Cell cell, const std::int16_t* const c[8], float tx, float ty, float tz) noexcept {
    float v[8];
    if (cell == Cell::kOneBrick) {
      for (int n = 0; n < 8; ++n) v[n] = c[0][4 * ((n & 1) + kBrick * (((n >> 1) & 1) + kBrick * ((n >> 2) & 1)))];
    } else {
      for (int n = 0; n < 8; ++n) v[n] = c[n][0];
    }
    const float x00 = LerpScalar(v[0], v[1], tx), x10 = LerpScalar(v[2], v[3], tx);
    const float x01 = LerpScalar(v[4], v[5], tx), x11 = LerpScalar(v[6], v[7], tx);
    return LerpScalar(LerpScalar(x00, x10, ty), LerpScalar(x01, x11, ty), tz);
  }
  static float LerpScalar(float a, float b, float t) noexcept { return a + t * (b - a); }

#if defined(__SSE2__)
  /// The four channels of one sample as floats (steps, unscaled).
  static __m128 Load(const std::int16_t* s) noexcept {
    const __m128i v = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(s));
    return _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(v, v), 16));
  }
  static __m128 Lerp(__m128 a, __m128 b, __m128 t) noexcept { return _mm_add_ps(a, _mm_mul_ps(t, _mm_sub_ps(b, a))); }
  // Corners (x, x + 1) of a row of one brick: one 16-byte load.
  static void LoadPair(const std::int16_t* s, __m128* lo, __m128* hi) noexcept {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s));
    *lo = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(v, v), 16));
    *hi = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpackhi_epi16(v, v), 16));
  }
  static void BlendOneBrick(const std::int16_t* c0, float tx, float ty, float tz, float out[4]) noexcept {
    const __m128 x = _mm_set1_ps(tx), y = _mm_set1_ps(ty), z = _mm_set1_ps(tz);
    __m128 c[8];
    LoadPair(c0, &c[0], &c[1]);
    LoadPair(c0 + 4 * kBrick, &c[2], &c[3]);
    LoadPair(c0 + 4 * kBrick * kBrick, &c[4], &c[5]);
    LoadPair(c0 + 4 * kBrick * (kBrick + 1), &c[6], &c[7]);
    const __m128 x00 = Lerp(c[0], c[1], x), x10 = Lerp(c[2], c[3], x);
    const __m128 x01 = Lerp(c[4], c[5], x), x11 = Lerp(c[6], c[7], x);
    _mm_storeu_ps(out, Lerp(Lerp(x00, x10, y), Lerp(x01, x11, y), z));
  }
  static void BlendCorners(const std::int16_t* const c[8], float tx, float ty, float tz, float out[4]) noexcept {
    const __m128 x = _mm_set1_ps(tx), y = _mm_set1_ps(ty), z = _mm_set1_ps(tz);
    const __m128 x00 = Lerp(Load(c[0]), Load(c[1]), x), x10 = Lerp(Load(c[2]), Load(c[3]), x);
    const __m128 x01 = Lerp(Load(c[4]), Load(c[5]), x), x11 = Lerp(Load(c[6]), Load(c[7]), x);
    _mm_storeu_ps(out, Lerp(Lerp(x00, x10, y), Lerp(x01, x11, y), z));
  }
#else
  static float Lerp(float a, float b, float t) noexcept { return a + t * (b - a); }
  static void BlendOneBrick(const std::int16_t* c0, float tx, float ty, float tz, float out[4]) noexcept {
    const std::int16_t* c[8];
    for (int n = 0; n < 8; ++n) c[n] = c0 + 4 * ((n & 1) + kBrick * (((n >> 1) & 1) + kBrick * ((n >> 2) & 1)));
    BlendCorners(c, tx, ty, tz, out);
  }
  static void BlendCorners(const std::int16_t* const c[8], float tx, float ty, float tz, float out[4]) noexcept {
    for (int ch = 0; ch < 4; ++ch) {
      const float x00 = Lerp(c[0][ch], c[1][ch], tx), x10 = Lerp(c[2][ch], c[3][ch], tx);
      const float x01 = Lerp(c[4][ch], c[5][ch], tx), x11 = Lerp(c[6][ch], c[7][ch], tx);
      out[ch] = Lerp(Lerp(x00, x10, ty), Lerp(x01, x11, ty), tz);
    }
  }
#endif

 private:
  Index3 dims_ = Index3::Zero();
  Index3 bricks_ = Index3::Zero();  // bricks per axis
  double phi_step_ = 1.0;
  double gradient_step_ = 1.0;
  std::vector<float> absent_min_m_;  // per brick: for an absent one, its least φ (m)
  std::vector<std::int32_t> table_;  // per brick, x-fastest: first int16 of the brick in pool_, or kAbsent
  std::vector<std::int16_t> pool_;   // per brick, per sample (x-fastest in the brick): φ, g_x, g_y, g_z
};

}  // namespace hapnav::haptics
