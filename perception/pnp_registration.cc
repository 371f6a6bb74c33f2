#include "perception/pnp_registration.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>

namespace hapnav::perception {
namespace {

constexpr double kCollinearSpread = 1e-6;

// Principal spreads (singular values of the centred points), largest first: the square roots of
// the eigenvalues of their scatter matrix Σ (p − mean)(p − mean)ᵀ (a kDim × kDim eigenproblem; the
// collinearity test reads ratios down to 1e-6, far above the 1e-8 that squaring leaves resolvable).
template <int kDim>
Eigen::Matrix<double, kDim, 1> Spreads(const std::vector<Eigen::Matrix<double, kDim, 1>>& points) {
  using Vec = Eigen::Matrix<double, kDim, 1>;
  using Mat = Eigen::Matrix<double, kDim, kDim>;
  Vec mean = Vec::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Mat scatter = Mat::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Vec ascending = Eigen::SelfAdjointEigenSolver<Mat>(scatter, Eigen::EigenvaluesOnly).eigenvalues();
  Vec spreads;
  for (int i = 0; i < kDim; ++i) spreads[i] = std::sqrt(std::max(0.0, ascending[kDim - 1 - i]));
  return spreads;
}

bool Collinear(double largest, double second) { return !(second > kCollinearSpread * largest); }

}  // namespace

PnpFit FitCameraPose(const CameraIntrinsics& intrinsics, const std::vector<PointPair>& pairs) {
  const std::string who = "FitCameraPose: ";
  PinholeCamera camera;
  camera.intrinsics = intrinsics;
  try {
    camera.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + e.what());
  }
  if (pairs.size() < 4) {
    throw std::invalid_argument(who + "needs at least 4 point pairs, got " + std::to_string(pairs.size()));
  }
  std::vector<Vec3> world;
  std::vector<Eigen::Vector2d> pixels;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!pairs[i].p_W.allFinite() || !pairs[i].uv.allFinite()) {
      throw std::invalid_argument(who + "pair " + std::to_string(i) + " has a non-finite coordinate");
    }
    world.push_back(pairs[i].p_W);
    pixels.push_back(pairs[i].uv);
  }
  const Vec3 world_spread = Spreads<3>(world);
  if (Collinear(world_spread(0), world_spread(1))) {
    throw std::invalid_argument(who + "the world points lie on one line (principal spreads " +
                                std::to_string(world_spread(0)) + " m, " + std::to_string(world_spread(1)) +
                                " m): the pose is not determined");
  }
  const Eigen::Vector2d pixel_spread = Spreads<2>(pixels);
  if (Collinear(pixel_spread(0), pixel_spread(1))) {
    throw std::invalid_argument(who + "the pixels lie on one line (principal spreads " +
                                std::to_string(pixel_spread(0)) + " px, " + std::to_string(pixel_spread(1)) +
                                " px): the camera sees the points edge-on and the pose is not determined");
  }

  cv::Mat object(static_cast<int>(pairs.size()), 3, CV_64F);
  cv::Mat image(static_cast<int>(pairs.size()), 2, CV_64F);
  for (int i = 0; i < object.rows; ++i) {
    for (int k = 0; k < 3; ++k) object.at<double>(i, k) = world[static_cast<std::size_t>(i)](k);
    for (int k = 0; k < 2; ++k) image.at<double>(i, k) = pixels[static_cast<std::size_t>(i)](k);
  }
  const cv::Matx33d K(intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 1.0);
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_SQPNP)) {
    throw std::runtime_error(who + "OpenCV's SQPnP found no pose for the " + std::to_string(pairs.size()) + " pairs");
  }
  // Down to the rounding of the data: exact pairs give a pose exact to ~1e-12 m.
  cv::solvePnPRefineLM(object, image, K, cv::noArray(), rvec, tvec,
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, DBL_EPSILON));

  // rvec, tvec: p_C = R·p_W + t, i.e. X_CW. Invert for X_WC.
  cv::Matx33d R_cv;
  cv::Rodrigues(rvec, R_cv);
  haptics::Mat3 R_CW;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R_CW(r, c) = R_cv(r, c);
  }
  const Vec3 t_CW(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  PnpFit fit;
  fit.X_WC.linear() = R_CW.transpose();
  fit.X_WC.translation() = -(R_CW.transpose() * t_CW);
  camera.X_WC = fit.X_WC;

  double sum2 = 0.0;
  int behind = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::optional<Eigen::Vector2d> uv = ProjectToPixel(camera, world[i]);
    if (!uv) {
      ++behind;
      continue;
    }
    const double e = (*uv - pixels[i]).norm();
    fit.reprojection_px.push_back(e);
    sum2 += e * e;
    fit.max_reprojection_px = std::max(fit.max_reprojection_px, e);
  }
  if (behind > 0) {
    throw std::runtime_error(who + "the fitted pose puts " + std::to_string(behind) + " of " +
                             std::to_string(pairs.size()) +
                             " points at or behind the camera: the pairs fit no pinhole view");
  }
  fit.rms_reprojection_px = std::sqrt(sum2 / static_cast<double>(pairs.size()));
  return fit;
}

EmptySpaceCount CountEmptySpacePixels(const RegionMap& map, const cv::Mat& depth_m, const PinholeCamera& camera,
                                      const std::function<double(const Vec3&)>& distance_to_tissue_m,
                                      double tolerance_m, std::optional<int> region) {
  const std::string who = "CountEmptySpacePixels: ";
  try {
    camera.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + e.what());
  }
  if (map.labels.type() != CV_32SC1) throw std::invalid_argument(who + "the map's labels must be CV_32SC1");
  if (depth_m.type() != CV_32FC1 || depth_m.size() != map.labels.size()) {
    throw std::invalid_argument(who + "depth must be CV_32FC1 (metres) of the labels' size");
  }
  if (camera.intrinsics.width != depth_m.cols || camera.intrinsics.height != depth_m.rows) {
    throw std::invalid_argument(who + "the camera's image is " + std::to_string(camera.intrinsics.width) + "x" +
                                std::to_string(camera.intrinsics.height) + " but the view is " +
                                std::to_string(depth_m.cols) + "x" + std::to_string(depth_m.rows));
  }
  if (!(std::isfinite(tolerance_m) && tolerance_m >= 0.0)) {
    throw std::invalid_argument(who + "tolerance must be finite and >= 0 m, got " + std::to_string(tolerance_m));
  }
  if (!distance_to_tissue_m) throw std::invalid_argument(who + "the distance callback is empty");
  if (region) map.region(*region);  // throws std::out_of_range for an unknown id

  EmptySpaceCount count;
  for (int v = 0; v < depth_m.rows; ++v) {
    const int* lab = map.labels.ptr<int>(v);
    const float* z = depth_m.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (lab[u] == 0 || (region && lab[u] != *region) || !HasSurface(z[u])) continue;
      const double d = distance_to_tissue_m(BackProjectPixel(camera, u, v, z[u]));
      if (!std::isfinite(d)) {
        throw std::runtime_error(who + "the distance callback returned " + std::to_string(d) + " at pixel (" +
                                 std::to_string(u) + ", " + std::to_string(v) + ")");
      }
      ++count.checked_pixels;
      if (std::fabs(d) > tolerance_m) ++count.empty_pixels;
      count.max_distance_m = std::max(count.max_distance_m, std::fabs(d));
    }
  }
  return count;
}

}  // namespace hapnav::perception
