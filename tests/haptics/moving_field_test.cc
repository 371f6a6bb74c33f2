#include "haptics/moving_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "haptics/analytic_fields.h"

namespace hapnav::haptics {
namespace {

// Inputs are O(0.1 m); the moved field applies one rotation and one translation each way
// (≈ 10 roundings of ≈ 1.1e-16 relative to 0.1 m ≈ 1e-16 m each), the reference analytic field
// one subtraction and a norm: agreement to 1e-15 m in φ is ≥ 10× that. The unit normal's
// error is ≈ 1e-16 m / |p − c| (a norm divides by it): 1e-14 holds for |p − c| ≳ 0.1 mm, which
// the fixed-seed samples (in a 0.2 m cube) keep to.
constexpr double kPhiTol = 1e-15;
constexpr double kNormalTol = 1e-14;

Pose SomePose() {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(1.1, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  X.translation() = Vec3(0.03, -0.05, 0.02);
  return X;
}

std::vector<Vec3> QueryPoints() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Vec3> points;
  for (int i = 0; i < 200; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

void ExpectSameField(const DistanceField& moved, const DistanceField& exact) {
  for (const Vec3& p : QueryPoints()) {
    const FieldSample a = moved.Evaluate(p), b = exact.Evaluate(p);
    EXPECT_NEAR(a.phi_m, b.phi_m, kPhiTol) << p.transpose();
    EXPECT_LT((a.normal_W - b.normal_W).norm(), kNormalTol) << p.transpose();
    EXPECT_EQ(a.in_bounds, b.in_bounds);
  }
}

TEST(MovingField, BatchedReadingsAreEvaluateBitForBit) {
  const MovingField moved(std::make_shared<SphereField>(Vec3(0.01, 0.02, -0.03), 0.04), SomePose());
  const std::vector<Vec3> points = QueryPoints();  // more than a chunk
  std::vector<FieldSample> many(points.size());
  std::vector<double> phis(points.size());
  moved.EvaluateMany(points.data(), static_cast<int>(points.size()), many.data());
  moved.PhiMany(points.data(), static_cast<int>(points.size()), phis.data());
  for (std::size_t m = 0; m < points.size(); ++m) {
    const FieldSample one = moved.Evaluate(points[m]);
    ASSERT_EQ(one.phi_m, many[m].phi_m);
    ASSERT_EQ(one.phi_m, phis[m]);
    ASSERT_EQ(one.normal_W, many[m].normal_W);
  }
}

TEST(MovingField, TranslatedSphereIsTheSphereAtTheMovedCentre) {
  const Vec3 c_O(0.01, 0.0, -0.02);
  auto sphere_O = std::make_shared<SphereField>(c_O, 0.015);
  Pose X_WO = Pose::Identity();
  X_WO.translation() = Vec3(0.02, -0.01, 0.04);
  MovingField moved(sphere_O, X_WO);
  ExpectSameField(moved, SphereField(X_WO * c_O, 0.015));
}

TEST(MovingField, RotatedAndTranslatedPlaneAndSphereAreExact) {
  const Pose X_WO = SomePose();
  const Vec3 point_O(0.01, 0.02, 0.0), normal_O = Vec3(0, 3, 4).normalized();
  MovingField plane(std::make_shared<PlaneField>(point_O, normal_O), X_WO);
  ExpectSameField(plane, PlaneField(X_WO * point_O, X_WO.linear() * normal_O));
  const Vec3 c_O(-0.01, 0.02, 0.005);
  MovingField sphere(std::make_shared<SphereField>(c_O, 0.02), X_WO);
  ExpectSameField(sphere, SphereField(X_WO * c_O, 0.02));
}

TEST(MovingField, SetPoseMovesTheFieldAndIdentityIsTheInnerField) {
  auto plane_O = std::make_shared<PlaneField>(Vec3::Zero(), Vec3::UnitZ());
  MovingField moved(plane_O);
  ExpectSameField(moved, *plane_O);
  // Pulsation-like motion: lift by 1 mm, then tilt; each pose gives the moved exact plane.
  for (int k = 0; k < 5; ++k) {
    Pose X_WO = Pose::Identity();
    X_WO.linear() = Eigen::AngleAxisd(0.2 * k, Vec3::UnitX()).toRotationMatrix();
    X_WO.translation() = Vec3(0, 0, 1e-3 * k);
    moved.set_X_WO(X_WO);
    EXPECT_TRUE(moved.X_WO().isApprox(X_WO));
    ExpectSameField(moved, PlaneField(X_WO.translation(), X_WO.linear() * Vec3::UnitZ()));
  }
}

TEST(MovingField, EmptyRegionAndNonFiniteQueriesPassThrough) {
  MovingField empty(std::make_shared<UnionField>(std::vector<std::shared_ptr<const DistanceField>>{}), SomePose());
  const FieldSample s = empty.Evaluate(Vec3(0.01, 0.02, 0.03));
  EXPECT_EQ(s.phi_m, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.normal_W, Vec3::Zero());
  MovingField sphere(std::make_shared<SphereField>(Vec3::Zero(), 0.01), SomePose());
  EXPECT_TRUE(std::isnan(sphere.Evaluate(Vec3(std::nan(""), 0, 0)).phi_m));
}

TEST(MovingField, RejectsNullInnerAndNonRigidPoses) {
  EXPECT_THROW(MovingField(nullptr), std::invalid_argument);
  MovingField moved(std::make_shared<SphereField>(Vec3::Zero(), 0.01), SomePose());
  Pose scaled = SomePose();
  scaled.linear() *= 1.01;
  EXPECT_THROW(moved.set_X_WO(scaled), std::invalid_argument);
  Pose mirrored = Pose::Identity();
  mirrored.linear()(0, 0) = -1;
  EXPECT_THROW(moved.set_X_WO(mirrored), std::invalid_argument);
  Pose nan_pose = SomePose();
  nan_pose.translation().x() = std::nan("");
  EXPECT_THROW(moved.set_X_WO(nan_pose), std::invalid_argument);
  EXPECT_TRUE(moved.X_WO().isApprox(SomePose()));  // a refused pose keeps the previous one
}

}  // namespace
}  // namespace hapnav::haptics
