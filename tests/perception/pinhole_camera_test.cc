#include "perception/pinhole_camera.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hapnav::perception {
namespace {

using haptics::Mat3;

PinholeCamera OffsetCamera() {
  PinholeCamera camera;
  camera.intrinsics = {640, 480, 610.0, 590.0, 331.25, 228.75};
  camera.X_WC = LookAt(Vec3(0.1, -0.05, 0.2), Vec3(0.0, 0.01, 0.0), Vec3(0.0, 0.0, 1.0));
  return camera;
}

TEST(PinholeCamera, BackProjectThenProjectReturnsThePixel) {
  const PinholeCamera camera = OffsetCamera();
  // Both maps are a few double operations: round-off ~1e-16 relative, so 1e-9 px is generous.
  for (double u : {0.0, 17.3, 319.5, 639.0}) {
    for (double v : {0.0, 240.25, 479.0}) {
      for (double depth : {0.01, 0.2, 0.9}) {
        const Vec3 p_W = BackProjectPixel(camera, u, v, depth);
        const auto uv = ProjectToPixel(camera, p_W);
        ASSERT_TRUE(uv.has_value());
        EXPECT_NEAR(uv->x(), u, 1e-9);
        EXPECT_NEAR(uv->y(), v, 1e-9);
        EXPECT_NEAR((camera.X_WC.inverse() * p_W).z(), depth, 1e-12);  // depth is z_C
      }
    }
  }
}

TEST(PinholeCamera, ProjectThenBackProjectReturnsThePoint) {
  const PinholeCamera camera = OffsetCamera();
  const Vec3 p_W(0.03, 0.02, 0.01);
  const auto uv = ProjectToPixel(camera, p_W);
  ASSERT_TRUE(uv.has_value());
  const double z_C = (camera.X_WC.inverse() * p_W).z();
  EXPECT_LT((BackProjectPixel(camera, uv->x(), uv->y(), z_C) - p_W).norm(), 1e-12);
}

TEST(PinholeCamera, PointsAtOrBehindTheCameraDoNotProject) {
  PinholeCamera camera;
  EXPECT_FALSE(ProjectToPixel(camera, Vec3(0.1, 0.0, 0.0)).has_value());
  EXPECT_FALSE(ProjectToPixel(camera, Vec3(0.0, 0.0, -0.1)).has_value());
  // The optical axis lands on the principal point; image x right, y down.
  const auto centre = ProjectToPixel(camera, Vec3(0.0, 0.0, 0.3));
  ASSERT_TRUE(centre.has_value());
  EXPECT_DOUBLE_EQ(centre->x(), camera.intrinsics.cx);
  EXPECT_DOUBLE_EQ(centre->y(), camera.intrinsics.cy);
  const auto right_down = ProjectToPixel(camera, Vec3(0.01, 0.01, 0.3));
  EXPECT_GT(right_down->x(), camera.intrinsics.cx);
  EXPECT_GT(right_down->y(), camera.intrinsics.cy);
}

TEST(PinholeCamera, FieldOfViewSpansTheImageToItsPixelEdges) {
  const double fov = 0.9;
  PinholeCamera camera;
  camera.intrinsics = IntrinsicsFromFieldOfView(320, 240, fov);
  EXPECT_DOUBLE_EQ(camera.intrinsics.cx, 159.5);
  EXPECT_DOUBLE_EQ(camera.intrinsics.cy, 119.5);
  // Pixel centres are integers, so the image's top edge is v = −0.5 and its bottom edge H − 0.5.
  const double t = std::tan(0.5 * fov);
  EXPECT_NEAR(ProjectToPixel(camera, Vec3(0.0, -t, 1.0))->y(), -0.5, 1e-9);
  EXPECT_NEAR(ProjectToPixel(camera, Vec3(0.0, t, 1.0))->y(), 239.5, 1e-9);
}

TEST(PinholeCamera, LookAtIsOrthonormalAndLooksAtTheTarget) {
  const Vec3 eye(0.1, -0.05, 0.2), target(0.0, 0.01, 0.0), up(0.0, 0.0, 1.0);
  const Pose X_WC = LookAt(eye, target, up);
  const Mat3 R = X_WC.linear();
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);                           // right-handed
  EXPECT_LT((R.col(2) - (target - eye).normalized()).norm(), 1e-12);  // z_C toward the target
  EXPECT_NEAR(R.col(0).dot(up), 0.0, 1e-12);                          // image x level
  EXPECT_LT(R.col(1).dot(up), 0.0);                                   // image y (down) opposes up
  EXPECT_LT((X_WC.translation() - eye).norm(), 1e-15);
  PinholeCamera camera;
  camera.X_WC = X_WC;
  const auto uv = ProjectToPixel(camera, target);
  EXPECT_NEAR(uv->x(), camera.intrinsics.cx, 1e-9);
  EXPECT_NEAR(uv->y(), camera.intrinsics.cy, 1e-9);
}

TEST(PinholeCamera, BadInputsThrow) {
  const Vec3 eye(0.0, 0.0, 0.0);
  EXPECT_THROW(LookAt(eye, eye, Vec3::UnitY()), std::invalid_argument);
  EXPECT_THROW(LookAt(eye, Vec3(0.0, 0.0, 1.0), Vec3(0.0, 0.0, 2.0)), std::invalid_argument);
  EXPECT_THROW(LookAt(eye, Vec3(0.0, 0.0, 1.0), Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromFieldOfView(0, 480, 1.0), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromFieldOfView(640, 480, 0.0), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromFieldOfView(640, 480, M_PI), std::invalid_argument);

  EXPECT_NO_THROW(PinholeCamera{}.Validate());
  const auto expect_bad = [](auto&& change) {
    PinholeCamera camera;
    change(camera);
    EXPECT_THROW(camera.Validate(), std::invalid_argument);
  };
  expect_bad([](PinholeCamera& c) { c.intrinsics.width = 0; });
  expect_bad([](PinholeCamera& c) { c.intrinsics.fx = -1.0; });
  expect_bad([](PinholeCamera& c) { c.intrinsics.cy = std::numeric_limits<double>::quiet_NaN(); });
  expect_bad([](PinholeCamera& c) { c.near_m = 0.0; });
  expect_bad([](PinholeCamera& c) { c.far_m = c.near_m; });
  expect_bad([](PinholeCamera& c) { c.X_WC.translation().x() = std::numeric_limits<double>::infinity(); });
}

}  // namespace
}  // namespace hapnav::perception
