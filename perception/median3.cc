#include "perception/median3.h"

#include <algorithm>

#include "perception/vector_clones.h"

namespace hapnav::perception {
namespace {

inline void Sort2(std::uint8_t& a, std::uint8_t& b) {
  const std::uint8_t lo = std::min(a, b);
  b = std::max(a, b);
  a = lo;
}

inline std::uint8_t Median3(std::uint8_t a, std::uint8_t b, std::uint8_t c) {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
}

// The median of columns l, c, r of the three rows (see median3.h).
inline std::uint8_t Median9(const std::uint8_t* up, const std::uint8_t* cur, const std::uint8_t* down, int l, int c,
                            int r) {
  std::uint8_t lo[3] = {up[l], up[c], up[r]};
  std::uint8_t mid[3] = {cur[l], cur[c], cur[r]};
  std::uint8_t hi[3] = {down[l], down[c], down[r]};
  for (int k = 0; k < 3; ++k) {
    Sort2(lo[k], mid[k]);
    Sort2(mid[k], hi[k]);
    Sort2(lo[k], mid[k]);
  }
  const std::uint8_t max_lo = std::max(std::max(lo[0], lo[1]), lo[2]);
  const std::uint8_t min_hi = std::min(std::min(hi[0], hi[1]), hi[2]);
  return Median3(max_lo, Median3(mid[0], mid[1], mid[2]), min_hi);
}

// Columns 1..n−2 in segments of up to kSegment. Each column of a segment and its two neighbours
// is first sorted once (the same lo ≤ mid ≤ hi as Median9's) into a buffer, then read by the
// three medians that contain it — a segment apart, so that the sorted columns are long written
// when the medians load them. Both loops run in pieces of kChunk with a fixed trip count, so that
// the vectorised loops have no scalar tail; the last piece is moved back and recomputes a few
// columns instead.
constexpr int kChunk = 32;
constexpr int kSegment = 16 * kChunk;

HAPNAV_VECTOR_CLONES
void SortColumns(const std::uint8_t* __restrict up, const std::uint8_t* __restrict cur,
                 const std::uint8_t* __restrict down, int n, std::uint8_t* __restrict lo, std::uint8_t* __restrict mid,
                 std::uint8_t* __restrict hi) {
  for (int start = 0; start < n; start += kChunk) {
    const int s = std::min(start, n - kChunk);
    for (int k = 0; k < kChunk; ++k) {
      std::uint8_t a = up[s + k], b = cur[s + k], c = down[s + k];
      Sort2(a, b);
      Sort2(b, c);
      Sort2(a, b);
      lo[s + k] = a;
      mid[s + k] = b;
      hi[s + k] = c;
    }
  }
}

// out[x] for x < n from the sorted columns x, x + 1, x + 2.
HAPNAV_VECTOR_CLONES
void MediansOfSorted(const std::uint8_t* __restrict lo, const std::uint8_t* __restrict mid,
                     const std::uint8_t* __restrict hi, int n, std::uint8_t* __restrict out) {
  for (int start = 0; start < n; start += kChunk) {
    const int s = std::min(start, n - kChunk);
    for (int k = 0; k < kChunk; ++k) {
      const int x = s + k;
      // By value: std::max's reference result would make GCC see a gather.
      const std::uint8_t l0 = lo[x], l1 = lo[x + 1], l2 = lo[x + 2];
      const std::uint8_t h0 = hi[x], h1 = hi[x + 1], h2 = hi[x + 2];
      const std::uint8_t max_lo = std::max(std::max(l0, l1), l2);
      const std::uint8_t min_hi = std::min(std::min(h0, h1), h2);
      out[x] = Median3(max_lo, Median3(mid[x], mid[x + 1], mid[x + 2]), min_hi);
    }
  }
}

void InteriorRow(const std::uint8_t* up, const std::uint8_t* cur, const std::uint8_t* down, int n, std::uint8_t* out) {
  if (n - 2 < kChunk) {
    for (int x = 1; x + 1 < n; ++x) out[x] = Median9(up, cur, down, x - 1, x, x + 1);
    return;
  }
  std::uint8_t lo[kSegment + 2], mid[kSegment + 2], hi[kSegment + 2];
  for (int first = 1; first + 1 < n; first += kSegment) {
    // Outputs first … first + count − 1, at least kChunk of them (the last segment moved back).
    const int count = std::min(kSegment, n - 1 - first);
    const int s = count < kChunk ? n - 1 - kChunk : first;
    const int m = std::max(count, kChunk);
    SortColumns(up + s - 1, cur + s - 1, down + s - 1, m + 2, lo, mid, hi);
    MediansOfSorted(lo, mid, hi, m, out + s);
  }
}

}  // namespace

void Median3x3Row(const std::uint8_t* up, const std::uint8_t* cur, const std::uint8_t* down, int n, std::uint8_t* out) {
  InteriorRow(up, cur, down, n, out);
  out[0] = Median9(up, cur, down, 0, 0, std::min(1, n - 1));
  if (n > 1) out[n - 1] = Median9(up, cur, down, n - 2, n - 1, n - 1);
}

}  // namespace hapnav::perception
