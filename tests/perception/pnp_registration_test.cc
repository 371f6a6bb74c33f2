#include "perception/pnp_registration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace hapnav::perception {
namespace {

std::string InvalidMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no throw>";
}
bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A camera 0.1 m from the anatomy's centre, looking at it obliquely (a rotation about all axes).
PinholeCamera TrueCamera() {
  PinholeCamera camera;
  camera.X_WC = LookAt(Vec3(0.05, -0.08, 0.03), Vec3(0.01, 0.0, 0.0), Vec3(0, 0, 1));
  return camera;
}

double RotationError(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

std::vector<PointPair> ExactPairs(const PinholeCamera& camera, const std::vector<Vec3>& points) {
  std::vector<PointPair> pairs;
  for (const Vec3& p : points) {
    const auto uv = ProjectToPixel(camera, p);
    EXPECT_TRUE(uv.has_value());
    EXPECT_TRUE(uv->x() >= 0 && uv->x() < camera.intrinsics.width && uv->y() >= 0 && uv->y() < camera.intrinsics.height)
        << "test setup: point off the image";
    pairs.push_back({p, *uv});
  }
  return pairs;
}

// Points spread over a 30 mm box around the target, deterministic.
std::vector<Vec3> BoxPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.015, 0.015);
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) points.push_back(Vec3(0.01 + d(rng), d(rng), d(rng)));
  return points;
}

// Exact pairs: pixels carry only double rounding (~1e-13 px), and the Levenberg–Marquardt
// refinement runs to DBL_EPSILON, so the pose comes back to ~1e-12; 1e-9 m and 1e-9 rad leave
// three orders of margin, far inside the ~1e-6 m the registration needs.
constexpr double kExactPose = 1e-9;

TEST(PnpRegistration, RecoversAKnownPoseFromExactProjections) {
  const PinholeCamera camera = TrueCamera();
  for (const int n : {4, 6, 12}) {
    const PnpFit fit = FitCameraPose(camera.intrinsics, ExactPairs(camera, BoxPoints(n, 3)));
    EXPECT_LT((fit.X_WC.translation() - camera.X_WC.translation()).norm(), kExactPose) << n << " pairs";
    EXPECT_LT(RotationError(fit.X_WC, camera.X_WC), kExactPose) << n << " pairs";
    EXPECT_LT(fit.rms_reprojection_px, 1e-6);
    EXPECT_LT(fit.max_reprojection_px, 1e-6);
    EXPECT_EQ(fit.reprojection_px.size(), static_cast<std::size_t>(n));
    // X_WC, not X_CW: its origin is the eye and its z axis looks at the target.
    EXPECT_LT((fit.X_WC.translation() - Vec3(0.05, -0.08, 0.03)).norm(), kExactPose);
    EXPECT_GT(fit.X_WC.linear().col(2).dot((Vec3(0.01, 0, 0) - Vec3(0.05, -0.08, 0.03)).normalized()), 1 - 1e-12);
  }
}

TEST(PnpRegistration, RecoversAPoseFromFourCoplanarPoints) {
  // A 20 mm square on the plane x = 0.01 (a planar target, the case SOLVEPNP_ITERATIVE handles
  // only through a homography).
  const PinholeCamera camera = TrueCamera();
  const std::vector<Vec3> square = {Vec3(0.01, -0.01, -0.01), Vec3(0.01, 0.01, -0.01), Vec3(0.01, 0.01, 0.01),
                                    Vec3(0.01, -0.01, 0.01)};
  const PnpFit fit = FitCameraPose(camera.intrinsics, ExactPairs(camera, square));
  EXPECT_LT((fit.X_WC.translation() - camera.X_WC.translation()).norm(), kExactPose);
  EXPECT_LT(RotationError(fit.X_WC, camera.X_WC), kExactPose);
}

TEST(PnpRegistration, ReprojectionErrorOfNoisyPixelsIsTheNoise) {
  // Gaussian pixel noise σ per axis on N pairs: the least-squares residual sum Σ|e_i|² is σ²·χ²
  // with k = 2N − 6 degrees of freedom (2 per pair, 6 taken by the pose), so the RMS over pairs
  // of the 2D residual, √(Σ|e_i|²/N), is ≈ σ·√(k/N) — σ√2 for large N, the length of a 2D noise
  // vector — with a relative standard deviation of about 1/√(2k) (5 % at N = 100); ±4 of those
  // bound a fit at the right optimum. A 2D residual is Rayleigh-distributed: the largest of N
  // exceeds 5σ with probability ≈ N·e^(−12.5) < 1e-3. The pose error: lateral
  // σ·z/(f·√N) ≈ 0.5·0.1/(600·10) m = 8 µm, along the axis ~z/spread = 3× that; 0.5 mm is >10×.
  const PinholeCamera camera = TrueCamera();
  const double sigma = 0.5;
  const int n = 100;
  std::vector<PointPair> pairs = ExactPairs(camera, BoxPoints(n, 5));
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, sigma);
  for (PointPair& p : pairs) p.uv += Eigen::Vector2d(noise(rng), noise(rng));

  const PnpFit fit = FitCameraPose(camera.intrinsics, pairs);
  const double k = 2.0 * n - 6.0;
  const double expected = sigma * std::sqrt(k / n);
  EXPECT_NEAR(fit.rms_reprojection_px, expected, 4.0 * expected / std::sqrt(2.0 * k));
  EXPECT_LT(fit.max_reprojection_px, 5.0 * sigma);
  EXPECT_GE(fit.max_reprojection_px, fit.rms_reprojection_px);
  double sum2 = 0.0;
  for (double e : fit.reprojection_px) sum2 += e * e;
  EXPECT_NEAR(fit.rms_reprojection_px, std::sqrt(sum2 / n), 1e-12);
  EXPECT_LT((fit.X_WC.translation() - camera.X_WC.translation()).norm(), 0.5e-3);
}

TEST(PnpRegistration, BadInputsThrowClearly) {
  const PinholeCamera camera = TrueCamera();
  const std::vector<PointPair> good = ExactPairs(camera, BoxPoints(6, 7));

  std::vector<PointPair> three(good.begin(), good.begin() + 3);
  EXPECT_TRUE(
      Contains(InvalidMessage([&] { FitCameraPose(camera.intrinsics, three); }), "at least 4 point pairs, got 3"));

  std::vector<PointPair> nan = good;
  nan[2].p_W.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InvalidMessage([&] { FitCameraPose(camera.intrinsics, nan); }), "pair 2"));
  std::vector<PointPair> inf = good;
  inf[4].uv.x() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Contains(InvalidMessage([&] { FitCameraPose(camera.intrinsics, inf); }), "pair 4"));

  // Five points on one line, and five copies of one point.
  std::vector<Vec3> line, same;
  for (int i = 0; i < 5; ++i) {
    line.push_back(Vec3(0.01, 0.0, 0.0) + i * Vec3(0.003, 0.002, -0.001));
    same.push_back(Vec3(0.01, 0.0, 0.0));
  }
  EXPECT_TRUE(Contains(InvalidMessage([&] { FitCameraPose(camera.intrinsics, ExactPairs(camera, line)); }),
                       "world points lie on one line"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { FitCameraPose(camera.intrinsics, ExactPairs(camera, same)); }),
                       "world points lie on one line"));

  // Non-collinear points whose pixels are collinear (seen edge-on).
  std::vector<PointPair> edge_on = good;
  for (std::size_t i = 0; i < edge_on.size(); ++i) edge_on[i].uv = Eigen::Vector2d(100.0 + 10.0 * i, 200.0 + 5.0 * i);
  EXPECT_TRUE(Contains(InvalidMessage([&] { FitCameraPose(camera.intrinsics, edge_on); }), "pixels lie on one line"));

  CameraIntrinsics bad = camera.intrinsics;
  bad.fx = 0.0;
  EXPECT_TRUE(Contains(InvalidMessage([&] { FitCameraPose(bad, good); }), "fx"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { FitCameraPose(bad, good); }), "FitCameraPose"));
}

// ---------------------------------------------------------------------------------------------
// Empty-space count. The tissue is the plane z_W = 0.1 m, seen face-on by a 64×48 camera at the
// origin (X_WC = identity): every pixel's depth is 0.1 (as a float), and the distance from a
// world point to the tissue is |z_W − 0.1|.

struct PlaneView {
  PinholeCamera camera;
  cv::Mat depth;
  RegionMap map;
};

PlaneView MakePlaneView() {
  PlaneView view;
  view.camera.intrinsics = IntrinsicsFromFieldOfView(64, 48, 0.8);
  view.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.1f));
  view.depth(cv::Rect(0, 40, 64, 8)).setTo(0.0f);  // no surface in the bottom rows
  view.map.labels = cv::Mat(48, 64, CV_32SC1, cv::Scalar(1));
  view.map.labels(cv::Rect(0, 40, 64, 8)).setTo(0);
  view.map.labels(cv::Rect(10, 10, 20, 5)).setTo(2);
  const cv::Mat colour(48, 64, CV_8UC3, cv::Scalar(100, 100, 100));
  view.map.regions = ComputeRegionStats(view.map.labels, colour, view.depth);
  return view;
}

double DistanceToPlane(const Vec3& p_W) { return p_W.z() - 0.1; }  // signed: negative inside

TEST(EmptySpaceCount, CorrectRegistrationPutsEveryPixelOnTissue) {
  const PlaneView view = MakePlaneView();
  const EmptySpaceCount c = CountEmptySpacePixels(view.map, view.depth, view.camera, DistanceToPlane, 1e-6);
  EXPECT_EQ(c.checked_pixels, 64 * 40);  // the labelled pixels with a surface
  EXPECT_EQ(c.empty_pixels, 0);
  EXPECT_EQ(c.empty_fraction(), 0.0);
  // Only the float rounding of the depth: |0.1f − 0.1| < 2e-9 m.
  EXPECT_LT(c.max_distance_m, 2e-9);
}

TEST(EmptySpaceCount, AMisregisteredCameraPutsPixelsInEmptySpace) {
  // The registration under test puts the camera 2 mm behind where it was: every back-projected
  // point lands 2 mm in front of the tissue (distance −2 mm from the signed callback).
  PlaneView view = MakePlaneView();
  view.camera.X_WC.translation() = Vec3(0, 0, -2e-3);
  const EmptySpaceCount c = CountEmptySpacePixels(view.map, view.depth, view.camera, DistanceToPlane, 1e-3);
  EXPECT_EQ(c.empty_pixels, c.checked_pixels);
  EXPECT_EQ(c.empty_fraction(), 1.0);
  EXPECT_NEAR(c.max_distance_m, 2e-3, 1e-8);
  EXPECT_EQ(CountEmptySpacePixels(view.map, view.depth, view.camera, DistanceToPlane, 3e-3).empty_pixels, 0);
  // One region only.
  const EmptySpaceCount r2 = CountEmptySpacePixels(view.map, view.depth, view.camera, DistanceToPlane, 1e-3, 2);
  EXPECT_EQ(r2.checked_pixels, 20 * 5);
  EXPECT_EQ(r2.empty_pixels, 20 * 5);
}

TEST(EmptySpaceCount, BadInputsThrow) {
  const PlaneView view = MakePlaneView();
  auto count = [&](double tolerance) {
    return CountEmptySpacePixels(view.map, view.depth, view.camera, DistanceToPlane, tolerance);
  };
  EXPECT_TRUE(Contains(InvalidMessage([&] { count(-1.0); }), "tolerance"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { count(NAN); }), "tolerance"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { CountEmptySpacePixels(view.map, view.depth, view.camera, {}, 1e-3); }),
                       "callback is empty"));
  EXPECT_THROW(CountEmptySpacePixels(view.map, view.depth, view.camera, DistanceToPlane, 1e-3, 3), std::out_of_range);
  EXPECT_TRUE(Contains(InvalidMessage([&] {
                         CountEmptySpacePixels(view.map, view.depth.colRange(0, 32), view.camera, DistanceToPlane,
                                               1e-3);
                       }),
                       "labels' size"));
  PinholeCamera other = view.camera;
  other.intrinsics.width = 65;
  EXPECT_TRUE(Contains(
      InvalidMessage([&] { CountEmptySpacePixels(view.map, view.depth, other, DistanceToPlane, 1e-3); }), "65x48"));
  try {
    CountEmptySpacePixels(
        view.map, view.depth, view.camera, [](const Vec3&) { return NAN; }, 1e-3);
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), "pixel (0, 0)")) << e.what();
  }
}

}  // namespace
}  // namespace hapnav::perception
