#include "haptics/tool_shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;
constexpr double kPi = std::numbers::pi;

// Distance from p to the solid body of `tool` (0 inside), computed directly from its definition.
double DistanceToBody(const ToolShape& tool, const Vec3& p) {
  if (tool.kind == ToolShapeKind::kCapsule) {
    const double z = std::clamp(p.z(), tool.radius_m, tool.length_m - tool.radius_m);
    return std::max(0.0, (p - Vec3(0, 0, z)).norm() - tool.radius_m);
  }
  const double rho = std::hypot(p.x(), p.y());
  const double dr = std::max(0.0, rho - tool.radius_m);
  const double dz = std::max({0.0, -p.z(), p.z() - tool.length_m});
  return std::hypot(dr, dz);
}

TEST(ToolShape, RejectsBadDimensions) {
  EXPECT_THROW((ToolShape{ToolShapeKind::kCylinder, 0.0, 10 * mm}).Validate(), std::invalid_argument);
  EXPECT_THROW((ToolShape{ToolShapeKind::kCylinder, 1 * mm, -1.0}).Validate(), std::invalid_argument);
  EXPECT_THROW((ToolShape{ToolShapeKind::kCylinder, NAN, 10 * mm}).Validate(), std::invalid_argument);
  EXPECT_THROW((ToolShape{ToolShapeKind::kCapsule, 1 * mm, 1.5 * mm}).Validate(), std::invalid_argument);
  EXPECT_THROW(AuraProfile(ToolShape{}, -1e-3), std::invalid_argument);
  EXPECT_NO_THROW((ToolShape{ToolShapeKind::kCapsule, 1 * mm, 2 * mm}).Validate());
}

TEST(ToolShape, CylinderAuraAreaMatchesClosedForm) {
  const ToolShape tool{ToolShapeKind::kCylinder, 1 * mm, 10 * mm};
  const double r = tool.radius_m, L = tool.length_m, d = 2 * mm;
  const RevolutionProfile aura = AuraProfile(tool, d);
  // Two discs, the side, and two quarter-torus rims of area 2π·δ(r·π/2 + δ) each.
  const double expected = 2 * kPi * r * r + 2 * kPi * (r + d) * L + 2 * 2 * kPi * d * (r * kPi / 2 + d);
  EXPECT_NEAR(aura.area(), expected, 1e-12 * expected);  // closed forms agree to rounding
  EXPECT_DOUBLE_EQ(aura.length(), 2 * r + kPi * d + L);
}

TEST(ToolShape, CapsuleAuraIsASphereCylinder) {
  const ToolShape tool{ToolShapeKind::kCapsule, 1 * mm, 10 * mm};
  const double R = 3 * mm, side = 10 * mm - 2 * mm;
  const RevolutionProfile aura = AuraProfile(tool, 2 * mm);
  EXPECT_NEAR(aura.area(), 4 * kPi * R * R + 2 * kPi * R * side, 1e-12);
}

class ProfilePoints : public ::testing::TestWithParam<ToolShapeKind> {};

TEST_P(ProfilePoints, StandAuraOffFromTheBodyWithUnitNormals) {
  const ToolShape tool{GetParam(), 1 * mm, 10 * mm};
  const double aura = 2 * mm;
  const RevolutionProfile p = AuraProfile(tool, aura);
  const int n = 997;
  for (int k = 0; k <= n; ++k) {
    Vec3 q, nrm;
    p.PointAt(p.length() * k / n, 0.37 * k, &q, &nrm);
    EXPECT_NEAR(nrm.norm(), 1.0, 1e-12);
    // The aura is the body grown by δ: every aura point is δ from the body, and stepping
    // inward along the normal by δ lands on the body's surface.
    EXPECT_NEAR(DistanceToBody(tool, q), aura, 1e-12);
    EXPECT_NEAR(DistanceToBody(tool, q - aura * nrm), 0.0, 1e-12);
  }
}

TEST_P(ProfilePoints, SupportPointMaximisesTheDirection) {
  const ToolShape tool{GetParam(), 1 * mm, 10 * mm};
  const RevolutionProfile p = AuraProfile(tool, 2 * mm);
  for (const Vec3& d : {Vec3(1, 1, 1), Vec3(0, 0, -1), Vec3(1, 0, 0), Vec3(-1, 2, 0.5)}) {
    const Vec3 s = p.SupportPoint(d);
    const Vec3 u = d.normalized();
    for (int k = 0; k <= 2000; ++k) {
      Vec3 q, nrm;
      p.PointAt(p.length() * k / 2000, 0.011 * k, &q, &nrm);
      EXPECT_LE(u.dot(q), u.dot(s) + 1e-12);  // support: no surface point lies further along d
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, ProfilePoints, ::testing::Values(ToolShapeKind::kCylinder, ToolShapeKind::kCapsule));

}  // namespace
}  // namespace hapnav::haptics
