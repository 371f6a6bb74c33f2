#pragma once
// A pinhole camera: intrinsics in pixels, pose in the world, near/far clip planes (docs/design.md §8).
//
// Frames: the camera frame C follows OpenCV — x to the right of the image, y down, z forward along
// the optical axis. X_WC maps camera coordinates to the world. Pixel (u, v): u is the column, v the
// row, and integer coordinates are pixel centres (OpenCV's convention), so the centre of a W×H image
// is ((W−1)/2, (H−1)/2). Depth is metric z_C (metres along the optical axis), not the ray length.

#include <optional>

#include "haptics/geometry_types.h"

namespace hapnav::perception {

using haptics::Pose;
using haptics::Vec3;

/// Intrinsics of an undistorted pinhole camera, pixels.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 600.0;
  double fy = 600.0;
  double cx = 319.5;
  double cy = 239.5;
};

/// A camera: intrinsics, pose X_WC, and the depth range [near_m, far_m] that the renderer draws.
struct PinholeCamera {
  CameraIntrinsics intrinsics;
  Pose X_WC = Pose::Identity();
  double near_m = 0.005;
  double far_m = 1.0;

  /// Throws std::invalid_argument "PinholeCamera: FIELD must be RULE, got VALUE" when the camera
  /// is unusable: non-positive size or focal length, non-finite values, or not 0 < near < far.
  void Validate() const;
};

/// Intrinsics for a vertical field of view `fov_y_rad` ∈ (0, π) on a width×height image with
/// square pixels and the principal point at the centre. Throws std::invalid_argument on a bad size
/// or angle, naming the value.
CameraIntrinsics IntrinsicsFromFieldOfView(int width, int height, double fov_y_rad);

/// The pose of a camera at `p_W_eye` looking at `p_W_target`, with the image's up direction as close
/// to `up_W` as possible (image y, pointing down, is then opposite to up). Throws
/// std::invalid_argument when eye and target coincide or `up_W` is parallel to the view direction.
Pose LookAt(const Vec3& p_W_eye, const Vec3& p_W_target, const Vec3& up_W);

/// The pixel (u, v) that world point p_W projects to, or nothing when it lies at or behind the
/// camera's plane z_C ≤ 0. The pixel may lie outside the image.
std::optional<Eigen::Vector2d> ProjectToPixel(const PinholeCamera& camera, const Vec3& p_W);

/// The world point seen at pixel (u, v) with metric depth `depth_m` (z_C), i.e. the inverse of
/// ProjectToPixel along that pixel's ray.
Vec3 BackProjectPixel(const PinholeCamera& camera, double u, double v, double depth_m);

}  // namespace hapnav::perception
