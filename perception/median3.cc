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

// Columns 1..n−2 in chunks of kChunk with a fixed trip count, so that the vectorised loop has no
// scalar tail (a tail of up to 31 pixels costs as much as the rest of a 640-pixel row); the last
// chunk is moved back to end at n − 2 and recomputes a few pixels instead.
constexpr int kChunk = 32;

HAPNAV_VECTOR_CLONES
void InteriorRow(const std::uint8_t* __restrict up, const std::uint8_t* __restrict cur,
                 const std::uint8_t* __restrict down, int n, std::uint8_t* __restrict out) {
  if (n - 2 < kChunk) {
    for (int x = 1; x + 1 < n; ++x) out[x] = Median9(up, cur, down, x - 1, x, x + 1);
    return;
  }
  for (int start = 1; start + 1 < n; start += kChunk) {
    const int s = std::min(start, n - 1 - kChunk);
    for (int k = 0; k < kChunk; ++k) out[s + k] = Median9(up, cur, down, s + k - 1, s + k, s + k + 1);
  }
}

}  // namespace

void Median3x3Row(const std::uint8_t* up, const std::uint8_t* cur, const std::uint8_t* down, int n, std::uint8_t* out) {
  InteriorRow(up, cur, down, n, out);
  out[0] = Median9(up, cur, down, 0, 0, std::min(1, n - 1));
  if (n > 1) out[n - 1] = Median9(up, cur, down, n - 2, n - 1, n - 1);
}

}  // namespace hapnav::perception
