#include "haptics/tool_surface_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>

#include "haptics/analytic_fields.h"

namespace hapnav::haptics {
namespace {

ToolShape Cylinder() {
  ToolShape t;
  t.kind = ToolShapeKind::kCylinder;
  t.radius_m = 1e-3;
  t.length_m = 45e-3;
  return t;
}

Pose Tilted(const Vec3& tip_W, double tilt_rad, double azimuth_rad) {
  Pose X = Pose::Identity();
  X.linear() =
      (Eigen::AngleAxisd(azimuth_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(tilt_rad, Vec3::UnitX())).toRotationMatrix();
  X.translation() = tip_W;
  return X;
}

// A flat-ended cylinder standing on the plane z = 0 with its axis tilted by θ: its lowest point is
// on the bottom rim, r·sin θ below the tip. The sample holds 64 rim points, so the nearest one to
// the lowest point is at most π/64 of arc away and sits r·(1 − cos(π/64))·sin θ higher: the
// sampled distance exceeds the true one by at most that, and never falls below it (every sample
// point lies on the surface).
TEST(ToolSurfaceDistance, TiltedCylinderAgainstAPlaneReadsItsRim) {
  const ToolShape tool = Cylinder();
  const ToolSurfaceDistance distance(tool);
  const PlaneField plane(Vec3::Zero(), Vec3::UnitZ());
  for (double tilt : {0.0, 0.2, 0.7, 1.2}) {
    for (double azimuth : {0.0, 0.05, 1.0, 2.5}) {
      for (double tip_z : {-0.6e-3, 0.0, 2e-3}) {
        const Pose X_WT = Tilted(Vec3(1e-3, -2e-3, tip_z), tilt, azimuth);
        const double exact = tip_z - tool.radius_m * std::sin(tilt);
        const double bound = tool.radius_m * (1.0 - std::cos(std::numbers::pi / 64)) * std::sin(tilt) + 1e-15;
        const double read = distance(X_WT, plane);
        EXPECT_GE(read, exact - 1e-15) << tilt << " " << azimuth << " " << tip_z;
        EXPECT_LE(read, exact + bound) << tilt << " " << azimuth << " " << tip_z;
      }
    }
  }
}

// min of φ over the sample, every point read.
double BruteForceMinimum(const ToolSurfaceDistance& distance, const Pose& X_WT, const DistanceField& field) {
  double brute = std::numeric_limits<double>::infinity();
  for (const Vec3& p_T : distance.points_T()) brute = std::min(brute, field.Evaluate(X_WT * p_T).phi_m);
  return brute;
}

// Culling is exact: the result equals the brute-force minimum over the same sample, bit for bit.
TEST(ToolSurfaceDistance, CullingGivesTheBruteForceMinimum) {
  for (const ToolShapeKind kind : {ToolShapeKind::kCylinder, ToolShapeKind::kCapsule}) {
    ToolShape tool = Cylinder();
    tool.kind = kind;
    const ToolSurfaceDistance distance(tool);
    const CapsuleField nerve(Vec3(-10e-3, 0, 0), Vec3(10e-3, 0, 0), 0.75e-3);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
      const Pose X_WT = Tilted(Vec3(3e-3 * u(rng), 3e-3 * u(rng), 3e-3 * u(rng)), 1.5 * u(rng), 3.0 * u(rng));
      EXPECT_EQ(distance(X_WT, nerve), BruteForceMinimum(distance, X_WT, nerve)) << "trial " << trial;
    }
  }
}

// A union is taken part by part, nearest first, each with its own Lipschitz bound: still the
// brute-force minimum of the union's φ over the sample, bit for bit (min is exact in floating
// point, and every skip is one the bound allows). Three nerves at different distances, so that
// the nearest part changes from pose to pose; also the empty union (+∞) and a non-finite pose.
TEST(ToolSurfaceDistance, UnionPartByPartGivesTheBruteForceMinimum) {
  const ToolSurfaceDistance distance(Cylinder());
  const UnionField nerves({std::make_shared<CapsuleField>(Vec3(-10e-3, 0, 0), Vec3(10e-3, 0, 0), 0.75e-3),
                           std::make_shared<CapsuleField>(Vec3(0, -10e-3, 4e-3), Vec3(0, 10e-3, 4e-3), 1e-3),
                           std::make_shared<SphereField>(Vec3(3e-3, 3e-3, -3e-3), 1.5e-3)});
  ASSERT_EQ(nerves.part_count(), 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Pose X_WT = Tilted(Vec3(6e-3 * u(rng), 6e-3 * u(rng), 6e-3 * u(rng)), 1.5 * u(rng), 3.0 * u(rng));
    EXPECT_EQ(distance(X_WT, nerves), BruteForceMinimum(distance, X_WT, nerves)) << "trial " << trial;
  }
  EXPECT_EQ(distance(Pose::Identity(), UnionField({})), std::numeric_limits<double>::infinity());
  Pose bad = Pose::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(distance(bad, nerves)));
}

TEST(ToolSurfaceDistance, RejectsAnInvalidTool) {
  ToolShape tool = Cylinder();
  tool.radius_m = -1.0;
  EXPECT_THROW(ToolSurfaceDistance{tool}, std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::haptics

namespace hapnav::haptics {
namespace {

// Depth is max(0, −min φ) over the same sample: equal, bit for bit, to the distance's reading
// wherever the tool is inside, and exactly 0 elsewhere.
TEST(ToolSurfaceDistanceDepth, IsTheNegativePartOfTheDistance) {
  const ToolSurfaceDistance distance(Cylinder());
  const CapsuleField nerve(Vec3(-10e-3, 0, 0), Vec3(10e-3, 0, 0), 0.75e-3);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Pose X_WT = Tilted(Vec3(4e-3 * u(rng), 4e-3 * u(rng), 4e-3 * u(rng)), 1.5 * u(rng), 3.0 * u(rng));
    const double d = distance(X_WT, nerve);
    if (d < 0) ++inside;
    EXPECT_EQ(distance.Depth(X_WT, nerve), d < 0 ? -d : 0.0) << "trial " << trial;
  }
  EXPECT_GT(inside, 10);  // both cases were exercised
  EXPECT_LT(inside, 290);
}

}  // namespace
}  // namespace hapnav::haptics
