#pragma once
// One rendered camera frame: colour, metric depth and, for evaluation only, object ids (docs/design.md §8).

#include <opencv2/core.hpp>

namespace hapnav::perception {

/// The images of one frame, all of the camera's size (rows = height, cols = width), row 0 at the
/// top of the image and pixel (u, v) at column u, row v, as in perception/pinhole_camera.h.
struct RenderedView {
  /// CV_8UC3 in **RGB** channel order (not OpenCV's usual BGR: convert before cv::imwrite).
  cv::Mat colour;
  /// CV_32FC1, metric depth z_C in metres (along the optical axis, not the ray length) of the
  /// surface seen at each pixel centre; exactly 0 where no surface was drawn.
  cv::Mat depth;
  /// CV_16UC1, the RenderObject::object_id seen at each pixel, 0 for background. Ground truth for
  /// tests and evaluation ONLY: region labelling and anything that stands in for what a real
  /// camera sees must never read it — use colour and depth.
  cv::Mat object_ids;
};

}  // namespace hapnav::perception
