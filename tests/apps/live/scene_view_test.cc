#include "apps/live/scene_view.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hapnav::apps {
namespace {

using haptics::Vec3;

// The camera's pose is a LookAt of millimetre-to-decimetre numbers: a handful of roundings, 1e-9 px.
constexpr double kPixelTol = 1e-9;

TEST(OrbitCamera, LooksAtItsTargetFromItsDistance) {
  OrbitCamera orbit;
  orbit.target_W = Vec3(0.02, 0.003, 0.01);
  const perception::PinholeCamera c = orbit.Camera(480, 480);
  const auto centre = perception::ProjectToPixel(c, orbit.target_W);
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x(), c.intrinsics.cx, kPixelTol);
  EXPECT_NEAR(centre->y(), c.intrinsics.cy, kPixelTol);
  EXPECT_NEAR((c.X_WC.translation() - orbit.target_W).norm(), orbit.distance_m, 1e-12);
  EXPECT_LT(c.near_m, orbit.distance_m);
  EXPECT_GT(c.far_m, orbit.distance_m);
}

TEST(OrbitCamera, OrbitKeepsThePitchOffThePolesAndZoomWithinItsRange) {
  OrbitCamera orbit;
  const double yaw = orbit.yaw_rad;
  orbit.Orbit(100, 0);  // 100 px right: 1 rad about z
  EXPECT_NEAR(orbit.yaw_rad, yaw - 1.0, 1e-12);
  orbit.Orbit(0, 1e6);
  EXPECT_EQ(orbit.pitch_rad, 1.5);
  orbit.Orbit(0, -1e6);
  EXPECT_EQ(orbit.pitch_rad, -1.5);
  const double d = orbit.distance_m;
  orbit.Zoom(1);
  EXPECT_NEAR(orbit.distance_m, 0.85 * d, 1e-15);
  orbit.Zoom(1000);
  EXPECT_EQ(orbit.distance_m, 0.005);
  orbit.Zoom(-1000);
  EXPECT_EQ(orbit.distance_m, 2.0);
}

TEST(OrbitCamera, PanMovesTheTargetWithThePointer) {
  OrbitCamera orbit;
  const perception::PinholeCamera before = orbit.Camera(480, 480);
  const Vec3 p = orbit.target_W;
  orbit.Pan(10, 0, 480);
  // The old target now sits 10 px right of the centre: it moved with the pointer's drag.
  const auto moved = perception::ProjectToPixel(orbit.Camera(480, 480), p);
  ASSERT_TRUE(moved.has_value());
  EXPECT_NEAR(moved->x(), before.intrinsics.cx + 10, 1e-6);
  EXPECT_NEAR(moved->y(), before.intrinsics.cy, 1e-6);
}

}  // namespace
}  // namespace hapnav::apps
