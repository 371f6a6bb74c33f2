#include "haptics/label_volume.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace hapnav::haptics {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// An LPS-style direction (negative entries) rotated off the axes, anisotropic spacing, and a
// volume pose away from the world origin: every term of the index ↔ world map is exercised.
Mat3 TiltedLpsDirection() {
  const Mat3 lps = Vec3(-1.0, -1.0, 1.0).asDiagonal();
  return Eigen::AngleAxisd(0.4, Vec3(1.0, 2.0, -0.5).normalized()).toRotationMatrix() * lps;
}

Pose SomeVolumePose() {
  Pose X_WV = Pose::Identity();
  X_WV.linear() = Eigen::AngleAxisd(-1.1, Vec3(0.3, -1.0, 0.2).normalized()).toRotationMatrix();
  X_WV.translation() = Vec3(0.12, -0.31, 0.07);
  return X_WV;
}

LabelVolume TiltedVolume() {
  return LabelVolume(Index3(40, 30, 20), Vec3(-0.02, 0.015, 0.004), Vec3(0.7e-3, 0.5e-3, 1.2e-3), TiltedLpsDirection(),
                     SomeVolumePose());
}

void ExpectInvalid(const std::function<void()>& make, const std::string& fragment) {
  try {
    make();
    ADD_FAILURE() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("LabelVolume"), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(LabelVolumeTest, LabelsStartAtZeroAndStorageIsXFastest) {
  LabelVolume volume(Index3(3, 4, 5), Vec3::Zero(), Vec3::Constant(1e-3));
  ASSERT_EQ(volume.voxel_count(), 60u);
  for (Label l : volume.labels()) EXPECT_EQ(l, 0);
  EXPECT_EQ(volume.LinearIndex(Index3(1, 0, 0)), 1u);
  EXPECT_EQ(volume.LinearIndex(Index3(0, 1, 0)), 3u);
  EXPECT_EQ(volume.LinearIndex(Index3(0, 0, 1)), 12u);
  EXPECT_EQ(volume.LinearIndex(Index3(2, 3, 4)), 59u);
  volume.set(Index3(2, 1, 3), 7);
  EXPECT_EQ(volume.at(Index3(2, 1, 3)), 7);
  EXPECT_EQ(volume.labels()[2 + 3 * (1 + 4 * 3)], 7);
}

TEST(LabelVolumeTest, ContainsExactlyTheGrid) {
  const LabelVolume volume(Index3(3, 4, 5), Vec3::Zero(), Vec3::Constant(1e-3));
  EXPECT_TRUE(volume.Contains(Index3(0, 0, 0)));
  EXPECT_TRUE(volume.Contains(Index3(2, 3, 4)));
  EXPECT_FALSE(volume.Contains(Index3(-1, 0, 0)));
  EXPECT_FALSE(volume.Contains(Index3(3, 0, 0)));
  EXPECT_FALSE(volume.Contains(Index3(0, 4, 0)));
  EXPECT_FALSE(volume.Contains(Index3(0, 0, 5)));
}

TEST(LabelVolumeTest, IndexToWorldFollowsTheDocumentedFormula) {
  const LabelVolume volume = TiltedVolume();
  const Vec3 ijk(3.0, 7.5, 11.25);
  const Vec3 p_V = volume.origin() + volume.direction() * volume.spacing().asDiagonal() * ijk;
  // Same operations in a different grouping: a few ulps of |p| ≈ 0.3 m, far below 1e-15 m.
  EXPECT_LT((volume.IndexToVolume(ijk) - p_V).norm(), 1e-15);
  EXPECT_LT((volume.IndexToWorld(ijk) - SomeVolumePose() * p_V).norm(), 1e-15);
}

TEST(LabelVolumeTest, WorldToIndexInvertsIndexToWorldWithNegativeDirectionAndPose) {
  const LabelVolume volume = TiltedVolume();
  ASSERT_LT(volume.direction().minCoeff(), 0.0);
  const double h_min = volume.spacing().minCoeff();
  const double offsets = volume.X_WV().translation().norm() + volume.origin().norm();
  for (double i = -5.0; i <= 45.0; i += 3.7) {
    for (double j = -2.0; j <= 32.0; j += 4.1) {
      for (double k = -1.0; k <= 21.0; k += 2.9) {
        const Vec3 ijk(i, j, k);
        const Vec3 p_W = volume.IndexToWorld(ijk);
        // Each way is three chained 3×3 products and sums on metre-sized values: ≲ 20 ε of the
        // magnitudes involved, ÷ the smallest spacing in index units. 1e-12 ≈ 4500 ε is a safe cap.
        const double scale = (p_W.norm() + offsets) / h_min;
        EXPECT_LT((volume.WorldToIndex(p_W) - ijk).norm(), 1e-12 * scale) << ijk.transpose();
        const Vec3 back_W = volume.IndexToWorld(volume.WorldToIndex(p_W));
        EXPECT_LT((back_W - p_W).norm(), 1e-12 * (p_W.norm() + offsets)) << ijk.transpose();
      }
    }
  }
}

TEST(LabelVolumeTest, AffineAgreesWithWorldToIndex) {
  const LabelVolume volume = TiltedVolume();
  const Eigen::Matrix<double, 3, 4> affine = volume.WorldToIndexAffine();
  const double h_min = volume.spacing().minCoeff();
  for (const Vec3& p_W : {Vec3(0.1, -0.3, 0.05), Vec3(0.15, -0.29, 0.08), Vec3(0.0, 0.0, 0.0)}) {
    const Vec3 via_affine = affine.leftCols<3>() * p_W + affine.col(3);
    // Both evaluate the same map with different rounding; bound as in the round-trip test.
    const double scale = (p_W.norm() + volume.X_WV().translation().norm() + volume.origin().norm()) / h_min;
    EXPECT_LT((via_affine - volume.WorldToIndex(p_W)).norm(), 1e-12 * scale);
  }
}

TEST(LabelVolumeTest, SetPoseMovesTheVolume) {
  LabelVolume volume(Index3(2, 2, 2), Vec3::Zero(), Vec3::Constant(1e-3));
  Pose X_WV = Pose::Identity();
  X_WV.translation() = Vec3(1.0, 2.0, 3.0);
  volume.set_X_WV(X_WV);
  // Adding 1 m to a 1 mm value: rounding ≤ ε·3 m.
  EXPECT_LT((volume.IndexToWorld(Vec3(1, 0, 0)) - Vec3(1.001, 2.0, 3.0)).norm(), 4 * kEps * 3.0);
  Pose scaled = Pose::Identity();
  scaled.linear() *= 2.0;
  EXPECT_THROW(volume.set_X_WV(scaled), std::invalid_argument);
}

TEST(LabelVolumeTest, ConstructorRejectsEachBadInput) {
  const Index3 dims(4, 4, 4);
  const Vec3 origin = Vec3::Zero();
  const Vec3 spacing = Vec3::Constant(0.25e-3);
  ExpectInvalid([&] { (void)LabelVolume(Index3(0, 4, 4), origin, spacing); }, "dims");
  ExpectInvalid([&] { (void)LabelVolume(Index3(4, -1, 4), origin, spacing); }, "dims");
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, Vec3(0.25e-3, 0.0, 0.25e-3)); }, "spacing");
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, Vec3(0.25e-3, 0.25e-3, -1e-3)); }, "spacing");
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, Vec3(kNaN, 0.25e-3, 0.25e-3)); }, "spacing");
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, Vec3(kInf, 0.25e-3, 0.25e-3)); }, "spacing");
  ExpectInvalid([&] { (void)LabelVolume(dims, Vec3(0.0, kNaN, 0.0), spacing); }, "origin");
  ExpectInvalid([&] { (void)LabelVolume(dims, Vec3(0.0, 0.0, kInf), spacing); }, "origin");
  Mat3 singular = Mat3::Identity();
  singular.col(2) = singular.col(0) + singular.col(1);  // rank 2
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, spacing, singular); }, "direction");
  Mat3 tiny = Mat3::Identity() * 1e-5;  // det 1e-15: numerically singular
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, spacing, tiny); }, "direction");
  Mat3 not_finite = Mat3::Identity();
  not_finite(1, 2) = kNaN;
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, spacing, not_finite); }, "direction");
  Pose bad_pose = Pose::Identity();
  bad_pose.translation().x() = kNaN;
  ExpectInvalid([&] { (void)LabelVolume(dims, origin, spacing, Mat3::Identity(), bad_pose); }, "X_WV");
}

TEST(LabelVolumeTest, ErrorMessageQuotesTheBadValue) {
  try {
    (void)LabelVolume(Index3(4, 4, 4), Vec3::Zero(), Vec3(0.25e-3, 0.0, 0.25e-3));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(0.00025, 0, 0.00025)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapnav::haptics
