#include "perception/pinhole_camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hapnav::perception {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

CameraIntrinsics IntrinsicsFromFieldOfView(int width, int height, double fov_y_rad) {
  Require(width > 0 && height > 0, "IntrinsicsFromFieldOfView: image size must be positive, got " +
                                       std::to_string(width) + "x" + std::to_string(height));
  Require(std::isfinite(fov_y_rad) && fov_y_rad > 0.0 && fov_y_rad < M_PI,
          "IntrinsicsFromFieldOfView: fov_y must lie in (0, pi) rad, got " + std::to_string(fov_y_rad));
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fov_y_rad);
  k.fx = k.fy;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

Pose LookAt(const Vec3& p_W_eye, const Vec3& p_W_target, const Vec3& up_W) {
  const Vec3 forward = p_W_target - p_W_eye;
  Require(forward.norm() > 1e-12, "LookAt: eye and target coincide");
  const Vec3 z = forward.normalized();
  const Vec3 x_raw = z.cross(up_W);  // image right = forward × up
  Require(up_W.allFinite() && x_raw.norm() > 1e-9 * up_W.norm() && up_W.norm() > 0.0,
          "LookAt: up direction is zero or parallel to the view direction");
  const Vec3 x = x_raw.normalized();
  const Vec3 y = z.cross(x);  // image down
  Pose X_WC = Pose::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = p_W_eye;
  return X_WC;
}

void ValidateCamera(const PinholeCamera& camera) {
  const CameraIntrinsics& k = camera.intrinsics;
  Require(k.width > 0 && k.height > 0,
          "camera: width and height must be positive, got " + std::to_string(k.width) + "x" + std::to_string(k.height));
  Require(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0.0 && k.fy > 0.0,
          "camera: fx and fy must be finite and positive");
  Require(std::isfinite(k.cx) && std::isfinite(k.cy), "camera: cx and cy must be finite");
  Require(camera.X_WC.matrix().allFinite(), "camera: pose is not finite");
  Require(std::isfinite(camera.near_m) && std::isfinite(camera.far_m) && camera.near_m > 0.0 &&
              camera.near_m < camera.far_m,
          "camera: need 0 < near < far, got near " + std::to_string(camera.near_m) + " m, far " +
              std::to_string(camera.far_m) + " m");
}

std::optional<Eigen::Vector2d> ProjectToPixel(const PinholeCamera& camera, const Vec3& p_W) {
  const Vec3 p_C = camera.X_WC.inverse() * p_W;
  if (!(p_C.z() > 0.0)) return std::nullopt;
  const CameraIntrinsics& k = camera.intrinsics;
  return Eigen::Vector2d(k.fx * p_C.x() / p_C.z() + k.cx, k.fy * p_C.y() / p_C.z() + k.cy);
}

Vec3 BackProjectPixel(const PinholeCamera& camera, double u, double v, double depth_m) {
  const CameraIntrinsics& k = camera.intrinsics;
  const Vec3 p_C((u - k.cx) / k.fx * depth_m, (v - k.cy) / k.fy * depth_m, depth_m);
  return camera.X_WC * p_C;
}

}  // namespace hapnav::perception
