#include "haptics/analytic_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

namespace hapnav::haptics {
namespace {

// Exact answers below are computed in double from O(1e-2 m) inputs: rounding ≲ 1e-17 m per
// operation, a few dozen operations → 1e-15 m.
constexpr double kExact = 1e-15;

std::string InvalidMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no throw>";
}
bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Pose SomePose() {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(0.9, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  X.translation() = Vec3(0.01, -0.02, 0.03);
  return X;
}

std::vector<std::shared_ptr<const DistanceField>> AllShapes() {
  return {std::make_shared<PlaneField>(Vec3(0.01, 0, 0), Vec3(1, 2, 2)),
          std::make_shared<SphereField>(Vec3(0.01, 0.02, -0.01), 0.015),
          std::make_shared<CapsuleField>(Vec3(-0.02, 0, 0), Vec3(0.03, 0.01, 0.0), 1e-3),
          std::make_shared<BoxField>(SomePose(), Vec3(0.01, 0.02, 0.005))};
}

TEST(AnalyticFields, PlaneIsExactAndNormalised) {
  const PlaneField plane(Vec3(0.01, 0, 0), Vec3(0, 3, 4));
  EXPECT_LT((plane.normal_W() - Vec3(0, 0.6, 0.8)).norm(), kExact);
  const FieldSample s = plane.Evaluate(Vec3(5, 0.03, 0.04));
  EXPECT_NEAR(s.phi_m, 0.05, kExact);
  EXPECT_NEAR(plane.Evaluate(Vec3(-2, -0.03, -0.04)).phi_m, -0.05, kExact);
  EXPECT_TRUE(s.in_bounds);
  EXPECT_LT((s.normal_W - Vec3(0, 0.6, 0.8)).norm(), kExact);
}

TEST(AnalyticFields, SphereIsExactWithADefinedNormalAtTheCentre) {
  const SphereField sphere(Vec3(1, 2, 3), 0.5);
  EXPECT_NEAR(sphere.Evaluate(Vec3(1, 2, 4)).phi_m, 0.5, kExact);
  EXPECT_NEAR(sphere.Evaluate(Vec3(1.3, 2.4, 3)).phi_m, 0.0, kExact);
  EXPECT_NEAR(sphere.Evaluate(Vec3(1, 2.1, 3)).phi_m, -0.4, kExact);
  EXPECT_LT((sphere.Evaluate(Vec3(1, 2, 1)).normal_W - Vec3(0, 0, -1)).norm(), kExact);
  const FieldSample centre = sphere.Evaluate(Vec3(1, 2, 3));
  EXPECT_EQ(centre.phi_m, -0.5);
  EXPECT_EQ(centre.normal_W, Vec3::UnitX());
}

TEST(AnalyticFields, CapsuleIsExactBesideAndBeyondTheSegment) {
  const CapsuleField nerve(Vec3(0, 0, 0), Vec3(0.04, 0, 0), 1e-3);
  EXPECT_NEAR(nerve.Evaluate(Vec3(0.02, 0.003, 0.004)).phi_m, 0.004, kExact);   // beside: 5 mm − 1 mm
  EXPECT_NEAR(nerve.Evaluate(Vec3(0.043, 0.0, 0.004)).phi_m, 0.004, kExact);    // beyond b: 5 mm − 1 mm
  EXPECT_NEAR(nerve.Evaluate(Vec3(-0.003, -0.004, 0.0)).phi_m, 0.004, kExact);  // beyond a
  EXPECT_NEAR(nerve.Evaluate(Vec3(0.01, 0.0005, 0.0)).phi_m, -0.0005, kExact);
  EXPECT_LT((nerve.Evaluate(Vec3(0.02, 0.003, 0.004)).normal_W - Vec3(0, 0.6, 0.8)).norm(), kExact);
  // On the axis: the documented perpendicular, u × e with e the least aligned world axis
  // (y, lowest index among the tie y/z): x × y = z.
  const FieldSample axis = nerve.Evaluate(Vec3(0.02, 0, 0));
  EXPECT_EQ(axis.phi_m, -1e-3);
  EXPECT_LT((axis.normal_W - Vec3::UnitZ()).norm(), kExact);
  // Off an oblique axis by w ⊥ axis: the normal is w (rounding of the closest point ~1e-17
  // against |w| = 1e-4 → 1e-12).
  const Vec3 a(0.01, 0.02, 0.03), b(0.03, -0.01, 0.05);
  const CapsuleField oblique(a, b, 2e-3);
  const Vec3 w = (b - a).cross(Vec3(1, 1, 0)).normalized();
  EXPECT_LT((oblique.Evaluate(0.5 * (a + b) + 1e-4 * w).normal_W - w).norm(), 1e-12);
  EXPECT_NEAR(oblique.Evaluate(0.5 * (a + b) + 1e-4 * w).phi_m, 1e-4 - 2e-3, kExact);
  // a = b is a ball.
  const CapsuleField ball(Vec3(1, 1, 1), Vec3(1, 1, 1), 0.1);
  EXPECT_NEAR(ball.Evaluate(Vec3(1, 1, 1.5)).phi_m, 0.4, kExact);
  EXPECT_EQ(ball.Evaluate(Vec3(1, 1, 1)).normal_W, Vec3::UnitX());
}

TEST(AnalyticFields, BoxIsExactInsideAndOutInItsOwnFrame) {
  const Pose X_WB = SomePose();
  const BoxField box(X_WB, Vec3(0.01, 0.02, 0.005));
  const Mat3 R = X_WB.linear();
  auto at = [&](const Vec3& p_B) { return box.Evaluate(X_WB * p_B); };
  // Face, edge and corner regions, and inside (nearest face, ties to the lowest axis).
  EXPECT_NEAR(at(Vec3(0.013, 0.01, 0.0)).phi_m, 0.003, kExact);
  EXPECT_LT((at(Vec3(0.013, 0.01, 0.0)).normal_W - R.col(0)).norm(), 1e-14);
  EXPECT_NEAR(at(Vec3(0.013, -0.024, 0.0)).phi_m, 0.005, kExact);
  EXPECT_LT((at(Vec3(0.013, -0.024, 0.0)).normal_W - R * Vec3(0.6, -0.8, 0)).norm(), 1e-14);
  EXPECT_NEAR(at(Vec3(-0.012, 0.023, -0.011)).phi_m, 7e-3, kExact);
  EXPECT_NEAR(at(Vec3(0.002, 0.001, 0.004)).phi_m, -0.001, kExact);
  EXPECT_LT((at(Vec3(0.002, 0.001, 0.004)).normal_W - R.col(2)).norm(), 1e-14);
  EXPECT_NEAR(at(Vec3(-0.008, 0.0, 0.0)).phi_m, -0.002, kExact);
  EXPECT_LT((at(Vec3(-0.008, 0.0, 0.0)).normal_W + R.col(0)).norm(), 1e-14);
  const FieldSample centre = box.Evaluate(X_WB.translation());
  EXPECT_NEAR(centre.phi_m, -0.005, kExact);
  EXPECT_LT((centre.normal_W - R.col(2)).norm(), 1e-14);  // nearest face: z, the + side
}

TEST(AnalyticFields, AllAreOneLipschitzWithUnitNormals) {
  // Exact distances are 1-Lipschitz: |φ(p) − φ(q)| ≤ |p − q| up to rounding (1e-15 m).
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> coord(-0.05, 0.05);
  for (const auto& field : AllShapes()) {
    for (int n = 0; n < 20000; ++n) {
      const Vec3 p(coord(rng), coord(rng), coord(rng));
      const Vec3 q = p + 1e-3 * Vec3(coord(rng), coord(rng), coord(rng));
      const FieldSample a = field->Evaluate(p), b = field->Evaluate(q);
      ASSERT_LE(std::abs(a.phi_m - b.phi_m), (p - q).norm() + kExact);
      ASSERT_NEAR(a.normal_W.norm(), 1.0, 1e-14);
      ASSERT_TRUE(a.in_bounds);
    }
  }
}

TEST(AnalyticFields, NormalIsTheGradientWhereSmooth) {
  // Central differences with step ε of a function with |∇²φ| ≤ 1/r (sphere, capsule) or 0
  // (plane) differ from the gradient by ≤ ε/r per component (mean value theorem). Points
  // are kept ≥ 5 mm from the centre/axis: √3·1e-7/5e-3 = 3.5e-5; rounding 2·1e-17/ε ≈ 1e-10.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> coord(-0.05, 0.05);
  const auto shapes = AllShapes();
  const double eps = 1e-7;
  for (int s = 0; s < 3; ++s) {
    for (int n = 0; n < 2000; ++n) {
      const Vec3 p(coord(rng), coord(rng), coord(rng));
      if (s == 1 && (p - Vec3(0.01, 0.02, -0.01)).norm() < 5e-3) continue;
      if (s == 2 && shapes[2]->Evaluate(p).phi_m < 4e-3) continue;
      Vec3 g;
      for (int a = 0; a < 3; ++a) {
        const Vec3 e = eps * Vec3::Unit(a);
        g[a] = (shapes[s]->Evaluate(p + e).phi_m - shapes[s]->Evaluate(p - e).phi_m) / (2 * eps);
      }
      ASSERT_LT((g - shapes[s]->Evaluate(p).normal_W).norm(), 4e-5) << s;
    }
  }
}

// A field with a fixed answer, to check how the union picks and propagates.
class FixedField final : public DistanceField {
 public:
  FixedField(double phi, Vec3 normal, bool in_bounds) : sample_{phi, normal, in_bounds} {}
  FieldSample Evaluate(const Vec3&) const noexcept override { return sample_; }

 private:
  FieldSample sample_;
};

TEST(AnalyticFields, UnionIsTheMinimumWithTheMinimisersNormal) {
  const auto shapes = AllShapes();
  const UnionField all(shapes);
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> coord(-0.05, 0.05);
  for (int n = 0; n < 5000; ++n) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    std::size_t arg = 0;
    for (std::size_t i = 1; i < shapes.size(); ++i)
      if (shapes[i]->Evaluate(p).phi_m < shapes[arg]->Evaluate(p).phi_m) arg = i;
    const FieldSample u = all.Evaluate(p), m = shapes[arg]->Evaluate(p);
    ASSERT_EQ(u.phi_m, m.phi_m);
    ASSERT_EQ(u.normal_W, m.normal_W);
  }
  // Ties go to the first member; in_bounds comes from the minimiser.
  const UnionField tie({std::make_shared<FixedField>(0.1, Vec3::UnitY(), false),
                        std::make_shared<FixedField>(0.1, Vec3::UnitZ(), true),
                        std::make_shared<FixedField>(0.2, Vec3::UnitX(), true)});
  EXPECT_EQ(tie.Evaluate(Vec3::Zero()).normal_W, Vec3::UnitY());
  EXPECT_FALSE(tie.Evaluate(Vec3::Zero()).in_bounds);
  const FieldSample empty = UnionField({}).Evaluate(Vec3::Zero());
  EXPECT_EQ(empty.phi_m, std::numeric_limits<double>::infinity());
  EXPECT_EQ(empty.normal_W, Vec3::Zero());
}

TEST(AnalyticFields, ConstructorsRejectBadParametersNamingClassAndValue) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(Contains(InvalidMessage([] { PlaneField(Vec3::Zero(), Vec3::Zero()); }), "PlaneField"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { PlaneField(Vec3(nan, 0, 0), Vec3::UnitX()); }), "point_W"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { PlaneField(Vec3::Zero(), Vec3(0, inf, 0)); }), "normal_W"));
  EXPECT_TRUE(Contains(InvalidMessage([] { SphereField(Vec3::Zero(), -0.25); }),
                       "SphereField: radius_m must be finite and > 0, got -0.25"));
  EXPECT_TRUE(
      Contains(InvalidMessage([] { SphereField(Vec3::Zero(), 0.0); }), "radius_m must be finite and > 0, got 0"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { SphereField(Vec3(0, 0, inf), 1.0); }), "centre_W"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { CapsuleField(Vec3::Zero(), Vec3::UnitX(), nan); }), "CapsuleField"));
  EXPECT_TRUE(Contains(InvalidMessage([&] { CapsuleField(Vec3(nan, 0, 0), Vec3::UnitX(), 1.0); }), "a_W"));
  EXPECT_TRUE(Contains(InvalidMessage([] { BoxField(Pose::Identity(), Vec3(1, 0, 1)); }),
                       "BoxField: half_extents_m[1] must be finite and > 0, got 0"));
  Pose scaled = Pose::Identity();
  scaled.linear() *= 2.0;
  EXPECT_TRUE(Contains(InvalidMessage([&] { BoxField(scaled, Vec3::Ones()); }), "orthonormal"));
  EXPECT_TRUE(Contains(InvalidMessage([] { UnionField({nullptr}); }), "UnionField: member 0 is null"));
}

}  // namespace
}  // namespace hapnav::haptics
