#pragma once
// Registration of a real snapshot (docs/design.md §8): the camera pose X_WC from ≥ 4 pairs of world points
// and the pixels where they appear, with the reprojection error reported; and a check of a
// registration on a labelled view — how many labelled pixels back-project into empty space.
//
// Frames: X_WC is the camera's pose in the world, camera frame as in pinhole_camera.h (OpenCV:
// x right, y down, z forward). OpenCV's solvePnP returns the other direction, X_CW (rvec, tvec map
// world points into the camera); FitCameraPose inverts it. Pixels: (u, v) = (column, row),
// integer values at pixel centres, undistorted.

#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "perception/pinhole_camera.h"
#include "perception/region_map.h"

namespace hapnav::perception {

/// One world point and the pixel where the snapshot shows it.
struct PointPair {
  Vec3 p_W;            ///< metres, world frame
  Eigen::Vector2d uv;  ///< pixels, (column, row)
};

struct PnpFit {
  Pose X_WC = Pose::Identity();
  /// √(mean over pairs of |π(X_WC⁻¹·p_W) − uv|²), the 2D residual: ≈ σ√2 for pixel noise of σ
  /// per axis (σ·√((2N − 6)/N) exactly in expectation of the square, N pairs).
  double rms_reprojection_px = 0.0;
  double max_reprojection_px = 0.0;
  std::vector<double> reprojection_px;  ///< per pair, in input order
};

/// Fits X_WC to the pairs: SQPnP (Terzakis & Lourakis, ECCV 2020; OpenCV SOLVEPNP_SQPNP), then
/// Levenberg–Marquardt on the reprojection error (cv::solvePnPRefineLM). SQPnP is chosen over
/// SOLVEPNP_ITERATIVE because it needs no initial guess and finds the global minimum of its
/// (object-space) error for any n ≥ 3, planar or not, where ITERATIVE starts from a DLT that needs
/// ≥ 6 non-coplanar points (or a homography for planar ones) and can settle in a local minimum;
/// the LM step then moves to the reprojection-error (maximum-likelihood under pixel noise) optimum.
/// The residuals are measured with ProjectToPixel, the camera model the renderer uses.
///
/// Throws std::invalid_argument, with a message naming FitCameraPose and the problem, for fewer
/// than 4 pairs, a non-finite coordinate (naming the pair), invalid intrinsics, world points that
/// are (nearly) all on one line or pixels that are — the second principal spread below 1e-6 of the
/// first, where the pose is not determined. Throws std::runtime_error when OpenCV finds no pose or
/// the fitted pose puts a point at or behind the camera (pairs that fit no pinhole view).
PnpFit FitCameraPose(const CameraIntrinsics& intrinsics, const std::vector<PointPair>& pairs);

/// The result of CountEmptySpacePixels.
struct EmptySpaceCount {
  int checked_pixels = 0;       ///< labelled pixels (of the chosen region, or all) with a surface
  int empty_pixels = 0;         ///< of those, back-projected farther than the tolerance from tissue
  double max_distance_m = 0.0;  ///< largest |distance| seen over the checked pixels
  double empty_fraction() const {
    return checked_pixels == 0 ? 0.0 : static_cast<double>(empty_pixels) / checked_pixels;
  }
};

/// Counts the labelled pixels of `map` whose surface point, back-projected through `camera` (its
/// pose X_WC being the registration under test) with the view's depth, lies farther than
/// `tolerance_m` from the nearest tissue surface: under a correct registration every seen pixel
/// lies on tissue, so a non-zero count is the sign of mis-registration. `distance_to_tissue_m`
/// gives the distance (m) from a world point to the nearest tissue surface — signed (negative
/// inside) or unsigned; its magnitude is compared, so a point deep inside tissue counts too. It is
/// called once per checked pixel (a callback keeps perception independent of sim/; this is not the
/// 1 kHz path). `region` restricts the count to one region id; nullopt counts all regions.
///
/// Throws std::invalid_argument for an invalid camera, a depth image that is not CV_32FC1 of the
/// labels' size, a camera whose image size differs, a negative or non-finite tolerance, an empty
/// callback; std::out_of_range for an unknown region id; std::runtime_error naming the pixel when
/// the callback returns a non-finite distance.
EmptySpaceCount CountEmptySpacePixels(const RegionMap& map, const cv::Mat& depth_m, const PinholeCamera& camera,
                                      const std::function<double(const Vec3&)>& distance_to_tissue_m,
                                      double tolerance_m, std::optional<int> region = std::nullopt);

}  // namespace hapnav::perception
