#pragma once
// The 3×3 median of an 8-bit plane, one row at a time and vectorised: the filter of the edge
// rule's Lab image (lab_colour.h ToEdgeLab8), the same values as cv::medianBlur(…, 3) with its
// replicated border.
//
// Method: the three pixels of each column are sorted (lo ≤ mid ≤ hi); the median of the nine is
// then med3(max of the three lo, med3 of the three mid, min of the three hi), the classic
// reduction of the median of nine after sorting columns (tests/perception/median3_test.cc checks
// it against cv::medianBlur on random planes). Each column is sorted once per row, into a buffer
// that the three medians containing it read. Only integer min and max, no branch: GCC vectorises
// both loops 32 pixels at a time under AVX2.

#include <cstdint>

namespace hapnav::perception {

/// out[x] = the median of the 3×3 window of (up, cur, down) at columns x − 1, x, x + 1, columns
/// outside [0, n) replaced by the nearest one (cv::BORDER_REPLICATE); rows are the caller's (pass
/// cur as up or down at the image border). n ≥ 1; out must not overlap the inputs.
void Median3x3Row(const std::uint8_t* up, const std::uint8_t* cur, const std::uint8_t* down, int n, std::uint8_t* out);

}  // namespace hapnav::perception
