#include "haptics/force_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "haptics/analytic_fields.h"
#include "haptics/untouchable_field.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;
constexpr double k = 350.0;

// The defaults of HapticsConfig are the paper's setting: cylinder tool r = 1 mm, cube26 on a 2 mm
// aura, k = 350 N/m, margin 0.
HapticsConfig PaperConfig() { return HapticsConfig{}; }

Pose TipAt(const Vec3& p) {
  Pose X = Pose::Identity();
  X.translation() = p;
  return X;
}

// The tool hovers with its tip 0.5 mm above the plane z = 0; the aura reaches 1.5 mm into it.
class PlaneContact : public ::testing::Test {
 protected:
  PlaneField plane{Vec3::Zero(), Vec3::UnitZ()};
  HapticsConfig config = PaperConfig();
  Pose X = TipAt(Vec3(0, 0, 0.5 * mm));

  // Σ over satellites of g(max(0, −φ)) computed straight from the satellite positions.
  double ExpectedSum() const {
    double sum = 0.0;
    for (const Satellite& s : MakeLayout(config.tool, config.layout).points) {
      sum += k * std::max(0.0, -(X * s.p_T).z());
    }
    return sum;
  }
  int ExpectedContacts() const {
    int n = 0;
    for (const Satellite& s : MakeLayout(config.tool, config.layout).points) n += (X * s.p_T).z() < 0.0;
    return n;
  }
};

TEST_F(PlaneContact, MaxNormalIsTheDeepestSatelliteAlongTheNormal) {
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
  const ForceResult r = model.Evaluate(X, plane);
  // The bottom satellite stands δ = 2 mm below the tip: it is 1.5 mm deep, the deepest.
  EXPECT_NEAR(r.force_W.norm(), k * 1.5 * mm, 1e-12);
  EXPECT_TRUE(r.force_W.normalized().isApprox(Vec3::UnitZ(), 1e-12));
  EXPECT_EQ(r.contacts, ExpectedContacts());
  EXPECT_FALSE(r.opposed);
  EXPECT_FALSE(r.fault);
  // Symmetric contact about the axis: no torque about the tip.
  EXPECT_LT(r.torque_W.norm(), 1e-15);
}

TEST_F(PlaneContact, SumVpsAndMeanFollowTheirFormulas) {
  const double sum = ExpectedSum();
  const int nc = ExpectedContacts();
  ASSERT_GT(nc, 1);
  ForceModel s = MakeForceModel(ForceModelKind::kSum, config);
  ForceModel v = MakeForceModel(ForceModelKind::kVps10, config);
  ForceModel m = MakeForceModel(ForceModelKind::kMean, config);
  EXPECT_NEAR(s.Evaluate(X, plane).force_W.z(), sum, 1e-12);
  EXPECT_NEAR(v.Evaluate(X, plane).force_W.z(), sum / std::max(1.0, nc / 10.0), 1e-12);
  EXPECT_NEAR(m.Evaluate(X, plane).force_W.z(), sum / nc, 1e-12);
}

TEST_F(PlaneContact, SurfaceAndTipModelsFeelNothingBeforeContact) {
  for (ForceModelKind kind : {ForceModelKind::kSurfaceSum, ForceModelKind::kSurfaceMean, ForceModelKind::kTipProbe}) {
    ForceModel model = MakeForceModel(kind, config);
    EXPECT_EQ(model.Evaluate(X, plane).force_W.norm(), 0.0) << ToString(kind);
    // 0.3 mm into the plane the tip reads 0.3 mm of penetration.
    const ForceResult in = model.Evaluate(TipAt(Vec3(0, 0, -0.3 * mm)), plane);
    EXPECT_GT(in.force_W.z(), 0.0) << ToString(kind);
  }
  ForceModel tip = MakeForceModel(ForceModelKind::kTipProbe, config);
  EXPECT_NEAR(tip.Evaluate(TipAt(Vec3(0, 0, -0.3 * mm)), plane).force_W.z(), k * 0.3 * mm, 1e-12);
}

TEST_F(PlaneContact, TorqueIsTheSumOfMomentsAboutTheTip) {
  // Tilt the plane so that contacts are asymmetric and the torque is non-zero.
  const PlaneField tilted(Vec3::Zero(), Vec3(0.4, 0.0, 1.0));
  ForceModel model = MakeForceModel(ForceModelKind::kSum, config);
  const ForceResult r = model.Evaluate(X, tilted);
  Vec3 expected = Vec3::Zero();
  for (const SatelliteState& s : model.satellite_states()) expected += (s.p_W - X.translation()).cross(s.force_W);
  EXPECT_GT(r.torque_W.norm(), 0.0);
  EXPECT_TRUE(r.torque_W.isApprox(expected, 1e-12));
}

TEST(ForceModel, FarFromTheRegionGivesNothing) {
  const SphereField sphere(Vec3(0, 0, -10 * mm), 1 * mm);
  for (ForceModelKind kind : AllForceModels()) {
    ForceModel model = MakeForceModel(kind, PaperConfig());
    const ForceResult r = model.Evaluate(TipAt(Vec3::Zero()), sphere);
    EXPECT_EQ(r.force_W.norm(), 0.0);
    EXPECT_EQ(r.contacts, 0);
  }
}

TEST(ForceModel, EmptyRegionGivesNothingAndNoFault) {
  const UntouchableField empty;
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, PaperConfig());
  const ForceResult r = model.Evaluate(TipAt(Vec3::Zero()), empty);
  EXPECT_EQ(r.force_W.norm(), 0.0);
  EXPECT_FALSE(r.fault);
}

TEST(ForceModel, NonFinitePoseIsAFaultWithZeroForce) {
  const PlaneField plane(Vec3::Zero(), Vec3::UnitZ());
  for (ForceModelKind kind : AllForceModels()) {
    ForceModel model = MakeForceModel(kind, PaperConfig());
    const ForceResult r = model.Evaluate(TipAt(Vec3(0, NAN, 0)), plane);
    EXPECT_TRUE(r.fault);
    EXPECT_EQ(r.force_W, Vec3::Zero());
    EXPECT_EQ(r.torque_W, Vec3::Zero());
  }
}

TEST(ForceModel, RejectsBadConstruction) {
  EXPECT_THROW(ForceModel(ForceModelKind::kSum, SatelliteSet{}, MappingFunction(), 0.0), std::invalid_argument);
  EXPECT_THROW(ForceModel(ForceModelKind::kSum, MakeLayout(ToolShape{}, LayoutConfig{}), MappingFunction(), -1.0),
               std::invalid_argument);
}

TEST(ForceModel, MarginStartsTheForceEarlier) {
  const PlaneField plane(Vec3::Zero(), Vec3::UnitZ());
  HapticsConfig c = PaperConfig();
  c.margin_m = 0.5 * mm;
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, c);
  // Tip 2.3 mm above the plane: the bottom satellite is 0.3 mm above it, inside the 0.5 mm margin.
  EXPECT_NEAR(model.Evaluate(TipAt(Vec3(0, 0, 2.3 * mm)), plane).force_W.z(), k * 0.2 * mm, 1e-12);
}

TEST(ForceModel, NamesRoundTrip) {
  for (ForceModelKind kind : AllForceModels()) EXPECT_EQ(ParseForceModelKind(ToString(kind)), kind);
  EXPECT_FALSE(ParseForceModelKind("maxnormal").has_value());
}

}  // namespace
}  // namespace hapnav::haptics
