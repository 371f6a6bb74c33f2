#include "perception/pinhole_camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"

namespace hapnav::perception {
CameraIntrinsics IntrinsicsFromFieldOfView(int width, int height, double fov_y_rad) {
  constexpr haptics::ConfigCheck Require("IntrinsicsFromFieldOfView");
  Require(width > 0, "width", "> 0", width);
  Require(height > 0, "height", "> 0", height);
  Require(std::isfinite(fov_y_rad) && fov_y_rad > 0.0 && fov_y_rad < M_PI, "fov_y_rad", "in (0, pi) rad", fov_y_rad);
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
  if (!(forward.norm() > 1e-12)) throw std::invalid_argument("LookAt: eye and target coincide");
  const Vec3 z = forward.normalized();
  const Vec3 x_raw = z.cross(up_W);  // image right = forward × up
  if (!(up_W.allFinite() && x_raw.norm() > 1e-9 * up_W.norm() && up_W.norm() > 0.0)) {
    throw std::invalid_argument("LookAt: up direction is zero or parallel to the view direction");
  }
  const Vec3 x = x_raw.normalized();
  const Vec3 y = z.cross(x);  // image down
  Pose X_WC = Pose::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = p_W_eye;
  return X_WC;
}

void PinholeCamera::Validate() const {
  constexpr haptics::ConfigCheck Require("PinholeCamera");
  const CameraIntrinsics& k = intrinsics;
  Require(k.width > 0, "intrinsics.width", "> 0", k.width);
  Require(k.height > 0, "intrinsics.height", "> 0", k.height);
  Require.Positive("intrinsics.fx", k.fx);
  Require.Positive("intrinsics.fy", k.fy);
  Require.Finite("intrinsics.cx", k.cx);
  Require.Finite("intrinsics.cy", k.cy);
  const auto non_finite = (!X_WC.matrix().array().isFinite()).count();
  Require(non_finite == 0, "X_WC", "finite (the count of non-finite entries shown)", non_finite);
  Require.Positive("near_m", near_m);
  Require(std::isfinite(far_m) && far_m > near_m, "far_m", "finite and > near_m", far_m);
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
