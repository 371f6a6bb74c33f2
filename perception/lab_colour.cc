#include "perception/lab_colour.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "perception/median3.h"
#include "perception/srgb_lab.h"
#include "perception/vector_clones.h"

namespace hapnav::perception {
namespace {

void CheckRgb8(const cv::Mat& rgb, const char* who) {
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    throw std::invalid_argument(std::string(who) + ": the image must be a non-empty CV_8UC3 (RGB8), got type " +
                                std::to_string(rgb.type()));
  }
}

// An output that shares the input's buffer gets a buffer of its own (the conversion is not
// in place); `keep` holds the input's data meanwhile.
void Unshare(cv::Mat& out, const cv::Mat& keep) {
  if (out.u != nullptr && out.u == keep.u) out.release();
}

HAPNAV_VECTOR_CLONES
void InterleaveRow(const std::uint8_t* __restrict l, const std::uint8_t* __restrict a, const std::uint8_t* __restrict b,
                   int n, std::uint8_t* __restrict lab) {
  for (int i = 0; i < n; ++i) {
    lab[3 * i] = l[i];
    lab[3 * i + 1] = a[i];
    lab[3 * i + 2] = b[i];
  }
}

}  // namespace

double DeltaE76(const std::uint8_t* lab_p, const std::uint8_t* lab_q) {
  return std::sqrt(static_cast<double>(ScaledDeltaE2(lab_p, lab_q)) / 2601.0);
}

void ToLab8(const cv::Mat& rgb, cv::Mat& lab) {
  CheckRgb8(rgb, "ToLab8");
  const cv::Mat src = rgb;
  Unshare(lab, src);
  lab.create(src.rows, src.cols, CV_8UC3);
  for (int y = 0; y < src.rows; ++y) SrgbToLab8Row(src.ptr<std::uint8_t>(y), src.cols, lab.ptr<std::uint8_t>(y));
}

void ToEdgeLab8(const cv::Mat& rgb, cv::Mat& lab, cv::Mat& planes) {
  CheckRgb8(rgb, "ToEdgeLab8");
  const cv::Mat src = rgb;
  Unshare(lab, src);
  Unshare(planes, src);
  const int h = src.rows;
  const int w = src.cols;
  lab.create(h, w, CV_8UC3);
  planes.create(3 * h, w, CV_8UC1);
  // One pass, row by row. Row y's unfiltered Lab is kept as three planes (L8, a8, b8, w bytes
  // each) in lab's row y itself, until the medians of rows y − 1, y, y + 1 have read it; then
  // that row receives its interleaved median.
  auto convert = [&](int y) {
    std::uint8_t* row = lab.ptr<std::uint8_t>(y);
    SrgbToLab8Planes(src.ptr<std::uint8_t>(y), w, row, row + w, row + 2 * w);
  };
  auto plane = [&](int c, int y) { return planes.ptr<std::uint8_t>(c * h + y); };
  auto interleave = [&](int y) { InterleaveRow(plane(0, y), plane(1, y), plane(2, y), w, lab.ptr<std::uint8_t>(y)); };
  convert(0);
  for (int y = 0; y < h; ++y) {
    if (y + 1 < h) convert(y + 1);
    const std::uint8_t* up = lab.ptr<std::uint8_t>(std::max(y - 1, 0));
    const std::uint8_t* cur = lab.ptr<std::uint8_t>(y);
    const std::uint8_t* down = lab.ptr<std::uint8_t>(std::min(y + 1, h - 1));
    for (int c = 0; c < 3; ++c) Median3x3Row(up + c * w, cur + c * w, down + c * w, w, plane(c, y));
    if (y >= 1) interleave(y - 1);
  }
  interleave(h - 1);
}

void EdgeLab8Rows::Reset(const cv::Mat& rgb) {
  CheckRgb8(rgb, "EdgeLab8Rows::Reset");
  rgb_ = rgb;
  Unshare(raw_, rgb_);
  Unshare(lab_, rgb_);
  raw_.create(rgb_.rows, 3 * rgb_.cols, CV_8UC1);
  lab_.create(rgb_.rows, rgb_.cols, CV_8UC3);
  raw_done_.assign(static_cast<std::size_t>(rgb_.rows), 0);
  done_.assign(static_cast<std::size_t>(rgb_.rows), 0);
  median_.resize(3 * static_cast<std::size_t>(rgb_.cols));
}

const std::uint8_t* EdgeLab8Rows::Raw(int y) {
  std::uint8_t* row = raw_.ptr<std::uint8_t>(y);
  if (!raw_done_[static_cast<std::size_t>(y)]) {
    const int w = rgb_.cols;
    SrgbToLab8Planes(rgb_.ptr<std::uint8_t>(y), w, row, row + w, row + 2 * w);
    raw_done_[static_cast<std::size_t>(y)] = 1;
  }
  return row;
}

// Rows come in aligned blocks of kBlock (a region reaching a row mostly reaches its neighbours
// too; converting them together keeps the work streaming, as in ToEdgeLab8).
void EdgeLab8Rows::Convert(int y) {
  constexpr int kBlock = 8;
  const int first = y / kBlock * kBlock;
  const int last = std::min(first + kBlock, rgb_.rows);
  for (int r = first; r < last; ++r) {
    if (!done_[static_cast<std::size_t>(r)]) ConvertRow(r);
  }
}

// As ToEdgeLab8's loop body for row y (the same kernels on the same rows, so the same bytes).
void EdgeLab8Rows::ConvertRow(int y) {
  const int w = rgb_.cols;
  const int h = rgb_.rows;
  const std::uint8_t* up = Raw(std::max(y - 1, 0));
  const std::uint8_t* cur = Raw(y);
  const std::uint8_t* down = Raw(std::min(y + 1, h - 1));
  std::uint8_t* m = median_.data();
  for (int c = 0; c < 3; ++c) Median3x3Row(up + c * w, cur + c * w, down + c * w, w, m + c * w);
  InterleaveRow(m, m + w, m + 2 * w, w, lab_.ptr<std::uint8_t>(y));
  done_[static_cast<std::size_t>(y)] = 1;
}

cv::Vec3b Lab8FromRgb(double r, double g, double b) {
  const auto level = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0l, 255l)); };
  const std::uint8_t rgb[3] = {level(r), level(g), level(b)};
  cv::Vec3b lab;
  SrgbToLab8Row(rgb, 1, lab.val);
  return lab;
}

}  // namespace hapnav::perception
