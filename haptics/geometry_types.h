#pragma once
// Basic geometric value types shared by every module. SI units (metres) throughout.
// Frame notation (docs/design.md §3): p_WS is the position of point S in frame W, X_WT the pose of frame T in W.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hapnav::haptics {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Index3 = Eigen::Vector3i;
/// Rigid transform X_AB: maps coordinates in frame B to frame A (p_A = X_AB * p_B).
using Pose = Eigen::Isometry3d;

/// Axis-aligned box in some frame, [lo, hi] per axis, metres.
struct Box3 {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
};

}  // namespace hapnav::haptics
