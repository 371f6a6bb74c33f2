#include "perception/lab_colour.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace hapnav::perception {

double DeltaE76(const std::uint8_t* lab_p, const std::uint8_t* lab_q) {
  return std::sqrt(static_cast<double>(ScaledDeltaE2(lab_p, lab_q)) / 2601.0);
}

void ToLab8(const cv::Mat& rgb, cv::Mat& lab) {
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    throw std::invalid_argument("ToLab8: the image must be a non-empty CV_8UC3 (RGB8), got type " +
                                std::to_string(rgb.type()));
  }
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
}

void ToEdgeLab8(const cv::Mat& rgb, cv::Mat& lab, cv::Mat& scratch) {
  ToLab8(rgb, scratch);
  cv::medianBlur(scratch, lab, 3);
}

cv::Vec3b Lab8FromRgb(double r, double g, double b) {
  const auto level = [](double v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * 255.0), 0l, 255l));
  };
  const cv::Mat rgb(1, 1, CV_8UC3, cv::Scalar(level(r), level(g), level(b)));
  cv::Mat lab;
  ToLab8(rgb, lab);
  return lab.at<cv::Vec3b>(0, 0);
}

}  // namespace hapnav::perception
