#include "haptics/satellite_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;
const ToolShape kTool{ToolShapeKind::kCylinder, 1 * mm, 10 * mm};

double DistanceToCylinder(const Vec3& p) {
  const double dr = std::max(0.0, std::hypot(p.x(), p.y()) - kTool.radius_m);
  const double dz = std::max({0.0, -p.z(), p.z() - kTool.length_m});
  return std::hypot(dr, dz);
}

void ExpectOnAura(const SatelliteSet& set, double aura) {
  for (const Satellite& s : set.points) {
    EXPECT_NEAR(s.n_T.norm(), 1.0, 1e-12);
    EXPECT_NEAR(DistanceToCylinder(s.p_T), aura, 1e-12);
    EXPECT_NEAR(DistanceToCylinder(s.root_T), 0.0, 1e-12);
    EXPECT_TRUE(s.root_T.isApprox(s.p_T - aura * s.n_T, 1e-12));
  }
}

TEST(SatelliteLayout, Cube26HasTheNeighbourhoodDirections) {
  LayoutConfig o;
  o.aura_m = 2 * mm;
  const SatelliteSet set = MakeLayout(kTool, o);
  ASSERT_EQ(set.points.size(), 26u);
  ExpectOnAura(set, 2 * mm);
  std::set<std::tuple<int, int, int>> dirs;
  for (const Satellite& s : set.points) {
    // Each normal is (i, j, k)/|(i, j, k)|: scaling the largest component to 1 recovers it.
    const Vec3 d = s.n_T / s.n_T.cwiseAbs().maxCoeff();
    dirs.insert({int(std::lround(d.x())), int(std::lround(d.y())), int(std::lround(d.z()))});
  }
  EXPECT_EQ(dirs.size(), 26u);
  // The 8 side points (k = 0) sit at mid-shaft.
  int mid = 0;
  for (const Satellite& s : set.points) mid += std::abs(s.p_T.z() - 5 * mm) < 1e-12;
  EXPECT_EQ(mid, 8);
}

TEST(SatelliteLayout, RingsCount) {
  LayoutConfig o;
  o.kind = LayoutKind::kRings;
  o.rings = 4;
  o.per_ring = 6;
  const SatelliteSet set = MakeLayout(kTool, o);
  EXPECT_EQ(set.points.size(), 4u * 6u + 2u);
  ExpectOnAura(set, o.aura_m);
}

TEST(SatelliteLayout, FibonacciIsAreaUniform) {
  LayoutConfig o;
  o.kind = LayoutKind::kFibonacci;
  o.count = 2000;
  const SatelliteSet set = MakeLayout(kTool, o);
  ASSERT_EQ(set.points.size(), 2000u);
  ExpectOnAura(set, o.aura_m);
  // Points are placed at area fractions (k + ½)/N, so the side (area fraction a_side) holds
  // N·a_side points up to ±1 for each of its two borders.
  const RevolutionProfile p = AuraProfile(kTool, o.aura_m);
  const double side_fraction = 2 * std::numbers::pi * (p.a + p.b) * (p.z1 - p.z0) / p.area();
  int on_side = 0;
  for (const Satellite& s : set.points) on_side += std::abs(s.n_T.z()) < 1e-12;
  EXPECT_NEAR(on_side, side_fraction * 2000, 2.0);
}

TEST(SatelliteLayout, SurfaceAndTip) {
  LayoutConfig o;
  o.kind = LayoutKind::kSurface;
  o.count = 50;
  const SatelliteSet surface = MakeLayout(kTool, o);
  EXPECT_EQ(surface.aura_m, 0.0);
  ExpectOnAura(surface, 0.0);
  o.kind = LayoutKind::kTip;
  o.aura_m = 0.0;
  const SatelliteSet tip = MakeLayout(kTool, o);
  ASSERT_EQ(tip.points.size(), 1u);
  EXPECT_TRUE(tip.points[0].p_T.isZero());
  EXPECT_TRUE(tip.points[0].n_T.isApprox(-Vec3::UnitZ()));
}

TEST(SatelliteLayout, RejectsBadOptions) {
  LayoutConfig o;
  o.aura_m = -1.0;
  EXPECT_THROW(MakeLayout(kTool, o), std::invalid_argument);
  o = {};
  o.kind = LayoutKind::kFibonacci;
  o.count = 0;
  EXPECT_THROW(MakeLayout(kTool, o), std::invalid_argument);
  o = {};
  o.kind = LayoutKind::kRings;
  o.per_ring = 0;
  EXPECT_THROW(MakeLayout(kTool, o), std::invalid_argument);
  EXPECT_THROW(MakeLayout(ToolShape{ToolShapeKind::kCylinder, 0.0, 1.0}, LayoutConfig{}), std::invalid_argument);
}

TEST(SatelliteLayout, NamesRoundTrip) {
  for (LayoutKind k :
       {LayoutKind::kCube26, LayoutKind::kRings, LayoutKind::kFibonacci, LayoutKind::kSurface, LayoutKind::kTip}) {
    EXPECT_EQ(ParseLayoutKind(ToString(k)), k);
  }
  EXPECT_FALSE(ParseLayoutKind("cube27").has_value());
}

TEST(SatelliteLayout, DenserLayoutsHaveSmallerGaps) {
  LayoutConfig o;
  o.kind = LayoutKind::kFibonacci;
  o.count = 26;
  const double g26 = LargestNormalGap(MakeLayout(kTool, o));
  o.count = 386;
  const double g386 = LargestNormalGap(MakeLayout(kTool, o));
  EXPECT_LT(g386, g26);
  // cube26 normals are the 26 neighbourhood directions; the direction furthest from all of them
  // lies strictly inside a cube-face triangle, less than the 54.7° between a face and a corner.
  o.kind = LayoutKind::kCube26;
  EXPECT_LT(LargestNormalGap(MakeLayout(kTool, o)), std::acos(1 / std::sqrt(3.0)));
}

}  // namespace
}  // namespace hapnav::haptics
