#include "perception/median3.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "perception/lab_colour.h"

namespace hapnav::perception {
namespace {

cv::Mat RandomImage(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

cv::Mat Median(const cv::Mat& plane) {
  cv::Mat out(plane.size(), CV_8UC1);
  for (int y = 0; y < plane.rows; ++y) {
    Median3x3Row(plane.ptr<std::uint8_t>(std::max(y - 1, 0)), plane.ptr<std::uint8_t>(y),
                 plane.ptr<std::uint8_t>(std::min(y + 1, plane.rows - 1)), plane.cols, out.ptr<std::uint8_t>(y));
  }
  return out;
}

int Differences(const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(cv::Mat(a != b).reshape(1)); }

TEST(Median3, EqualsOpenCvsMedianBlurWithItsReplicatedBorder) {
  // Random planes (every pixel's window a different multiset) and sizes with 1- and 2-pixel sides,
  // and widths around the kernel's 32-pixel pieces and 512-pixel segments (a last segment shorter
  // than a piece is moved back).
  unsigned seed = 1;
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{1, 1},
                                                                   {1, 9},
                                                                   {9, 1},
                                                                   {2, 2},
                                                                   {3, 40},
                                                                   {37, 23},
                                                                   {64, 97},
                                                                   {3, 33},
                                                                   {3, 34},
                                                                   {3, 35},
                                                                   {4, 513},
                                                                   {4, 514},
                                                                   {4, 515},
                                                                   {4, 530},
                                                                   {4, 547},
                                                                   {3, 1027},
                                                                   {5, 1301}}) {
    const cv::Mat plane = RandomImage(rows, cols, CV_8UC1, seed++);
    cv::Mat expected;
    cv::medianBlur(plane, expected, 3);
    EXPECT_EQ(Differences(Median(plane), expected), 0) << rows << "x" << cols;
  }
  // Few distinct values: ties everywhere.
  cv::Mat binary = RandomImage(50, 70, CV_8UC1, 99);
  cv::threshold(binary, binary, 127, 255, cv::THRESH_BINARY);
  cv::Mat expected;
  cv::medianBlur(binary, expected, 3);
  EXPECT_EQ(Differences(Median(binary), expected), 0);
}

TEST(Median3, EdgeLabIsTheMedianOfTheLabImageInBothLayouts) {
  // ToEdgeLab8 fuses conversion, median and interleaving: the same bytes as ToLab8 then
  // cv::medianBlur, and its planes those of cv::split.
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{1, 1}, {2, 5}, {31, 1}, {48, 64}}) {
    const cv::Mat rgb = RandomImage(rows, cols, CV_8UC3, 7);
    cv::Mat lab, expected, lab_edge, planes;
    ToLab8(rgb, lab);
    cv::medianBlur(lab, expected, 3);
    ToEdgeLab8(rgb, lab_edge, planes);
    EXPECT_EQ(Differences(lab_edge, expected), 0) << rows << "x" << cols;
    ASSERT_EQ(planes.rows, 3 * rows);
    ASSERT_EQ(planes.cols, cols);
    cv::Mat split[3];
    cv::split(expected, split);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(Differences(planes.rowRange(c * rows, (c + 1) * rows), split[c]), 0) << c;
  }
}

TEST(Median3, EdgeLabRowsGiveToEdgeLab8sRowsInAnyOrder) {
  // The grower's row-by-row conversion: each row asked for, in a scattered order and repeatedly,
  // holds ToEdgeLab8's bytes; a second image of another size after Reset as well.
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{1, 1}, {2, 5}, {31, 1}, {48, 64}, {7, 33}}) {
    const cv::Mat rgb = RandomImage(rows, cols, CV_8UC3, 11);
    cv::Mat expected, planes;
    ToEdgeLab8(rgb, expected, planes);
    EdgeLab8Rows lazy;
    lazy.Reset(rgb);
    for (int k = 0; k < 2 * rows; ++k) {
      const int y = (k * 17 + 3) % rows;
      const cv::Mat row(1, cols, CV_8UC3, const_cast<std::uint8_t*>(lazy.Row(y)));
      EXPECT_EQ(Differences(row, expected.row(y)), 0) << rows << "x" << cols << " row " << y;
    }
  }
}

}  // namespace
}  // namespace hapnav::perception
