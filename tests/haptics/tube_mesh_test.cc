#include "haptics/tube_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

TEST(TubeMesh, StraightTubeIsAClosedOutwardCapsule) {
  const double r = 1 * mm, L = 10 * mm;
  const TriangleMesh tube = MakeTubeMesh({Vec3::Zero(), Vec3(L, 0, 0)}, r, 32, 8);
  EXPECT_TRUE(AnalyzeTopology(tube).watertight());
  // An inscribed polyhedron of a capsule: its volume lies below πr²L + 4/3πr³ and above that of
  // the capsule shrunk to the polygon's inradius r·cos(π/sides) (the caps' rings add their own
  // chord error, bounded the same way with the rings' angular step).
  const double exact = std::numbers::pi * r * r * L + 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double shrink = std::cos(std::numbers::pi / 32) * std::cos(0.5 * std::numbers::pi / 9);
  EXPECT_LT(SignedVolume(tube), exact);
  EXPECT_GT(SignedVolume(tube), exact * std::pow(shrink, 3));
}

TEST(TubeMesh, CurvedTubeStaysWatertightAndKeepsItsRadius) {
  const std::vector<Vec3> centre =
      SmoothCurve({Vec3::Zero(), Vec3(5 * mm, 2 * mm, 0), Vec3(10 * mm, 0, 3 * mm), Vec3(15 * mm, -1 * mm, 5 * mm)});
  const double r = 0.75 * mm;
  const TriangleMesh tube = MakeTubeMesh(centre, r);
  EXPECT_TRUE(AnalyzeTopology(tube).watertight());
  EXPECT_GT(SignedVolume(tube), 0.0);
  // Every vertex lies on the tube: at distance r from the centre polyline, up to the polyline's
  // chord error between samples (the curve bends gently, so well under 1 % of r).
  for (const Vec3& p : tube.vertices) {
    double best = 1e9;
    for (std::size_t i = 0; i + 1 < centre.size(); ++i) {
      const Vec3 d = centre[i + 1] - centre[i];
      const double t = std::clamp((p - centre[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - centre[i] - t * d).norm());
    }
    EXPECT_NEAR(best, r, 0.01 * r);
  }
}

TEST(TubeMesh, SmoothCurvePassesThroughItsControlPoints) {
  const std::vector<Vec3> control = {Vec3::Zero(), Vec3(1, 1, 0), Vec3(2, 0, 1)};
  const std::vector<Vec3> curve = SmoothCurve(control, 5);
  ASSERT_EQ(curve.size(), 11u);
  EXPECT_TRUE(curve[0].isApprox(control[0]));
  EXPECT_TRUE(curve[5].isApprox(control[1]));  // Catmull–Rom interpolates its control points
  EXPECT_TRUE(curve[10].isApprox(control[2]));
}

TEST(TubeMesh, RejectsBadInput) {
  EXPECT_THROW(MakeTubeMesh({Vec3::Zero()}, 1.0), std::invalid_argument);
  EXPECT_THROW(MakeTubeMesh({Vec3::Zero(), Vec3::UnitX()}, 0.0), std::invalid_argument);
  EXPECT_THROW(MakeTubeMesh({Vec3::Zero(), Vec3::Zero()}, 1.0), std::invalid_argument);
  EXPECT_THROW(MakeTubeMesh({Vec3::Zero(), Vec3::UnitX()}, 1.0, 2), std::invalid_argument);
  EXPECT_THROW(SmoothCurve({Vec3::Zero()}), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::haptics
