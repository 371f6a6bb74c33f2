#include "haptics/stalk_march.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/voxel_distance_field.h"

namespace hapnav::haptics {
namespace {

constexpr double kTol = StalkMarch::kHitTolerance_m;

struct MarchRun {
  double reading = 0.0;
  double t_hit = 0.0;
  Vec3 normal = Vec3::Zero();
  int readings = 0;
  double furthest_t = 0.0;  // the furthest point along the stalk the march read
};

MarchRun MarchToEnd(const DistanceField& field, const Vec3& root, const Vec3& s, double aura, double margin,
                    double level_tolerance = 0.0) {
  StalkMarch march;
  march.Begin(root, s, aura, margin, level_tolerance);
  MarchRun run;
  while (!march.done()) {
    run.furthest_t = std::max(run.furthest_t, (march.pending_W() - root).dot(s));
    march.Feed(field.Evaluate(march.pending_W()));
    ++run.readings;
  }
  run.reading = march.reading_m();
  run.t_hit = march.crossing_t_m();
  run.normal = march.normal_W();
  return run;
}

// The first t in [0, aura] where φ(root + t·s) = margin, by a scan in steps of 1 µm (no
// crossing of the level can hide between two samples on the fields below: their level sets
// have radii of curvature ≥ 1 mm) and bisection to 1e-13 m. NaN if there is none.
double ScanFirstCrossing(const DistanceField& field, const Vec3& root, const Vec3& s, double aura, double margin) {
  auto g = [&](double t) { return field.Phi(root + t * s) - margin; };
  constexpr double kStep = 1e-6;
  double lo = 0.0;
  for (double hi = kStep; hi <= aura + kStep; lo = hi, hi += kStep) {
    if (g(hi) > 0.0) continue;
    for (int i = 0; i < 60 && hi - lo > 1e-13; ++i) {
      const double mid = 0.5 * (lo + hi);
      (g(mid) > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  return std::nan("");
}

// A 1 mm ball; stalks run along +x at a lateral offset b, from 2.2 mm before its centre, so they
// meet the level sphere of radius R + m at t* = 2.2 mm − √((R + m)² − b²) with incidence
// cos = √((R + m)² − b²) / (R + m).
TEST(StalkMarch, FindsTheFirstCrossingOfAnExactBallAtEveryIncidenceAndNeverPassesIt) {
  const double R = 1e-3, m = 0.1e-3, aura = 2e-3, level = R + m;
  const SphereField ball(Vec3::Zero(), R);
  const Vec3 s = Vec3::UnitX();
  for (double b = 0.0; b <= 1.0e-3; b += 0.05e-3) {
    const Vec3 root(-2.2e-3, b, 0.0);
    const double cos_hit = std::sqrt(level * level - b * b) / level;
    const double t_star = 2.2e-3 - level * cos_hit;
    const MarchRun run = MarchToEnd(ball, root, s, aura, m);
    SCOPED_TRACE(testing::Message() << "offset " << b * 1e3 << " mm, cos " << cos_hit);
    // φ is convex along a ray into a convex region: neither the plane steps nor the secant steps
    // reach past the crossing (1e-15 m: rounding of root + t·s at millimetres).
    EXPECT_LE(run.furthest_t, t_star + 1e-15);
    // It stops where |φ − m| ≤ kTol; φ falls at rate cos there, so |t − t*| ≤ kTol / cos, and
    // twice that covers the curvature of φ along the ray over so short a distance.
    EXPECT_NEAR(run.t_hit, t_star, 2.0 * kTol / cos_hit);
    // The reading (δ − t)·cos(t): its slope in t is at most cos + (δ − t)·|d cos/dt|, and the
    // ball's normal turns at most 1/R per metre along the ray, so ≤ 1 + δ/R = 3.
    EXPECT_NEAR(run.reading, (aura - t_star) * cos_hit, 3.0 * 2.0 * kTol / cos_hit);
    EXPECT_LE(run.readings, 1 + StalkMarch::kTraceSteps);
  }
}

// A nerve as the scenarios build it: a 1.25 mm-radius cylinder of 0.25 mm voxels, smoothed once.
// Its trilinear normals are not the derivative of its trilinear φ, so plane steps alone creep
// towards an oblique crossing; the march must still meet the tolerance within its steps.
TEST(StalkMarch, MeetsTheToleranceOnAVoxelNerveAtObliqueIncidence) {
  const double h = 0.25e-3, R = 1.25e-3, m = 0.1e-3, aura = 2e-3;
  const LabelVolume volume(Index3(40, 24, 24), Vec3::Zero(), Vec3::Constant(h));
  const Vec3 axis_point(0.0, 12 * h + 0.3 * h, 12 * h - 0.2 * h);  // off the voxel centres
  std::vector<std::uint8_t> mask(volume.voxel_count());
  std::size_t n = 0;
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 40; ++i, ++n) {
        const Vec3 p = volume.IndexToWorld(Vec3(i, j, k));
        mask[n] = std::hypot(p.y() - axis_point.y(), p.z() - axis_point.z()) <= R;
      }
  VoxelFieldConfig options;
  options.padding_m = 3e-3;
  options.smoothing_passes = 1;
  const VoxelDistanceField nerve = VoxelDistanceField::FromMask(volume, mask, options);

  int rays = 0;
  for (int tilt_deg = 0; tilt_deg <= 70; tilt_deg += 10) {
    for (int step = -3; step <= 3; ++step) {
      const double lateral = step * 0.3e-3;
      const double tilt = tilt_deg * M_PI / 180.0;
      // Down onto the nerve's top from 0.6 mm above it, tilted about the nerve's axis.
      const Vec3 s(0.0, std::sin(tilt), -std::cos(tilt));
      const Vec3 root = Vec3(5e-3, axis_point.y() + lateral, axis_point.z() + R + 0.6e-3) - 0.3e-3 * s;
      const double t_star = ScanFirstCrossing(nerve, root, s, aura, m);
      if (std::isnan(t_star)) continue;
      // |φ − m| ≤ kTol where the march stops, and φ changes at rate |dφ/dt| there (central
      // difference over ±0.1 µm), so |t − t*| ≤ kTol / |dφ/dt|; twice that allows for the rate's
      // change over that distance and for the scan's own 1e-13 m. Grazing crossings (rate < 0.1),
      // where a tolerance on φ cannot pin t, are left out.
      const double slope =
          std::abs(nerve.Phi(root + (t_star + 1e-7) * s) - nerve.Phi(root + (t_star - 1e-7) * s)) / 2e-7;
      if (slope < 0.1) continue;
      ++rays;
      SCOPED_TRACE(testing::Message() << "tilt " << tilt_deg << "°, lateral " << lateral * 1e3 << " mm");
      const MarchRun run = MarchToEnd(nerve, root, s, aura, m);
      EXPECT_NEAR(run.t_hit, t_star, 2.0 * kTol / slope);
      EXPECT_GT(run.reading, 0.0);
    }
  }
  EXPECT_GE(rays, 30);  // most of the 56 rays meet the nerve within the aura, not grazing
}

TEST(StalkMarch, ARootInsideTheBandExtrapolatesItsDepth) {
  const SphereField ball(Vec3::Zero(), 1e-3);
  const double m = 0.1e-3, aura = 2e-3;
  const Vec3 root(0.0, 0.0, 1.05e-3);  // φ = 0.05 mm < m
  const Vec3 s = Vec3(1.0, 0.0, 1.0).normalized();
  const MarchRun run = MarchToEnd(ball, root, s, aura, m);
  // m − φ(root) + δ·|n_root·s|, n_root = +z, and n_root reflected (it points along s).
  EXPECT_NEAR(run.reading, m - 0.05e-3 + aura * std::sqrt(0.5), 1e-15);
  EXPECT_NEAR((run.normal - (Vec3::UnitZ() - 2.0 * std::sqrt(0.5) * s)).norm(), 0.0, 1e-15);
  EXPECT_TRUE(std::isnan(run.t_hit));
  EXPECT_EQ(run.readings, 1);
}

TEST(StalkMarch, AStalkHeadingAwayOrFallingShortReadsNothing) {
  const SphereField ball(Vec3::Zero(), 1e-3);
  const double m = 0.1e-3, aura = 2e-3;
  // Heading away from the ball: given up after the root's reading.
  const MarchRun away = MarchToEnd(ball, Vec3(0.0, 0.0, 1.5e-3), Vec3::UnitZ(), aura, m);
  EXPECT_EQ(away.reading, 0.0);
  EXPECT_TRUE(std::isnan(away.t_hit));
  EXPECT_EQ(away.readings, 1);
  // Heading for it, but the crossing (at 3 mm − 1.1 mm = 1.9 mm) lies beyond a 1.5 mm stalk.
  const MarchRun short_stalk = MarchToEnd(ball, Vec3(0.0, 0.0, 3e-3), -Vec3::UnitZ(), 1.5e-3, m);
  EXPECT_EQ(short_stalk.reading, 0.0);
  EXPECT_TRUE(std::isnan(short_stalk.t_hit));
  // Passing beside it, 1.2 mm from its centre: the level sphere (1.1 mm) is never reached.
  const MarchRun beside = MarchToEnd(ball, Vec3(-1.5e-3, 1.2e-3, 0.0), Vec3::UnitX(), aura, m);
  EXPECT_EQ(beside.reading, 0.0);
  EXPECT_TRUE(std::isnan(beside.t_hit));
}

// Near-tangent rays past the exact ball, the case that once reported a hit on a ray missing the
// level sphere by 1.7 µm: a ray that passes the level sphere (however closely) reads nothing, and
// a ray that reaches it reads a true crossing — φ within the hit tolerance of the level there — or
// nothing (a grazing hit's reading (δ − t)·cos is itself near zero: at the crossing of a ray
// that passes the centre at b = R + m − g, cos = √((R + m)² − b²)/(R + m) ≈ √(2g/(R + m))).
TEST(StalkMarch, ANearTangentRayIsAHitOnlyWhereItReachesTheLevel) {
  const double R = 1e-3, m = 0.1e-3, aura = 2e-3, level = R + m;
  const SphereField ball(Vec3::Zero(), R);
  const Vec3 s = Vec3::UnitX();
  for (double gap_um : {-10.0, -3.0, -1.7, -1.0, -0.5, -0.2, -0.05, 0.05, 0.2, 0.5, 1.0, 1.7, 3.0, 10.0}) {
    const double b = level + gap_um * 1e-6;  // > level: the ray misses the level sphere by gap
    for (double start : {-2.2e-3, -1.9e-3, -1.5e-3}) {
      SCOPED_TRACE(testing::Message() << "gap " << gap_um << " um, start " << start * 1e3 << " mm");
      const Vec3 root(start, b, 0.0);
      const MarchRun run = MarchToEnd(ball, root, s, aura, m);
      if (gap_um > 0.0) {
        EXPECT_EQ(run.reading, 0.0);
        EXPECT_TRUE(std::isnan(run.t_hit));
        continue;
      }
      if (run.reading == 0.0) continue;
      ASSERT_FALSE(std::isnan(run.t_hit));
      // A reading at the tolerance, or a bracket's interpolated crossing after the last step: φ
      // is within a few tolerances of the level there (the bracket is that narrow by then).
      EXPECT_LE(std::abs(ball.Phi(root + run.t_hit * s) - m), 10.0 * kTol);
      const double cos_max = std::sqrt(2.0 * -gap_um * 1e-6 / level) * 1.01;
      EXPECT_LE(run.reading, aura * cos_max);
    }
  }
}

// The near touch with a level tolerance ε, on the exact ball (its normals are φ's gradient, so
// the bounds below are exact). Stalks along +x pass the ball at lateral offsets b around R:
//  - b ≥ R + ε: every reading has gap ≥ ε, so there is no near touch: 0, as without ε;
//  - every near reading lies inside the level sphere of radius R + m + ε, after the ray's entry
//    t_ε into it, where (δ − t)·cos(t) is largest: along a ray the incidence on concentric
//    spheres, u/√(b² + u²) with u the distance to the closest approach, falls with t. So every
//    reading is at most max(0, (δ − t_ε)·cos_ε), the raised level's exact crossing reading: a near
//    reading exactly (up to rounding, 1e-15 m), a crossing reading within the first test's
//    (1 + δ/R)·2·kTol/cos of its own exact value, which is no larger;
//  - a crossing found with and without ε reads at least what it read without (the near touch
//    only adds a larger candidate; the steps are the same), and a miss of the exact ball still
//    reads 0 without ε.
// Whether a miss within ε reads more than 0 depends on where the march's steps land (a
// tangent-plane step may pass the whole window), so that is not asserted here; the direction
// suite measures its effect on voxel fields.
TEST(StalkMarch, TheNearTouchReadsARayWithinTheLevelToleranceAndIsBoundedByTheRaisedLevel) {
  const double R = 1e-3, m = 0.0, aura = 2e-3, eps = 50e-6;
  const SphereField ball(Vec3::Zero(), R);
  const Vec3 s = Vec3::UnitX();
  for (double offset_um : {-200.0, -20.0, -5.0, -1.0, 0.5, 5.0, 20.0, 40.0, 50.0, 60.0, 100.0}) {
    const double b = R + offset_um * 1e-6;
    SCOPED_TRACE(testing::Message() << "offset from the level " << offset_um << " um");
    const Vec3 root(-2.2e-3, b, 0.0);
    const MarchRun with_eps = MarchToEnd(ball, root, s, aura, m, eps);
    const MarchRun without = MarchToEnd(ball, root, s, aura, m);
    if (offset_um >= eps * 1e6) {
      EXPECT_EQ(with_eps.reading, 0.0);
      continue;
    }
    const double raised_level = R + m + eps, level = R + m;
    const double chord_raised = std::sqrt(raised_level * raised_level - b * b);
    const double raised_reading = std::max(0.0, (aura - (2.2e-3 - chord_raised)) * chord_raised / raised_level);
    const double slack =
        std::isnan(with_eps.t_hit) ? 1e-15 : (1.0 + aura / R) * 2.0 * kTol / (std::sqrt(level * level - b * b) / level);
    EXPECT_LE(with_eps.reading, raised_reading + slack);
    if (!std::isnan(without.t_hit) && !std::isnan(with_eps.t_hit)) {
      EXPECT_GE(with_eps.reading, without.reading);
    }
    if (offset_um > 0.0) {
      EXPECT_EQ(without.reading, 0.0);  // the exact miss, as before
    }
  }
}

// A terrace: φ = m + g everywhere, with a normal that meets the stalk at incidence c = 0.3 — what
// a ray grazing a voxel staircase's terrace sees (φ flat, the smoothed normal tilted). The march
// never closes in, so it reads its near touch: the largest (δ − t)·c·(1 − g/ε) over its
// readings, at the root (t = 0): δ·c·(1 − g/ε) for g < ε, exactly (one product of doubles), and 0
// from g = ε on, as without ε. As g → 0 it tends to δ·c, the root-in-the-band reading of the
// same terrace at g = 0 (m − φ(root) + δ·|n·s|), so nothing jumps where the terrace reaches the
// level.
class TerraceField final : public DistanceField {
 public:
  TerraceField(double phi_m, const Vec3& normal_W) : phi_m_(phi_m), normal_W_(normal_W) {}
  FieldSample Evaluate(const Vec3& /*p_W*/) const noexcept override { return {phi_m_, normal_W_, true}; }

 private:
  double phi_m_;
  Vec3 normal_W_;
};

TEST(StalkMarch, TheNearTouchOfATerraceFallsLinearlyToZeroAtTheToleranceAndMeetsTheTouchingReading) {
  const double m = 0.1e-3, aura = 2e-3, eps = 20e-6, c = 0.3;
  const Vec3 s = Vec3::UnitX();
  const Vec3 n(-c, std::sqrt(1.0 - c * c), 0.0);  // −n·s = c
  const Vec3 root(0.0, 0.0, 0.0);
  for (double share : {1e-3, 0.1, 0.5, 0.9, 1.01, 1.5}) {  // 1e-3·ε = 20 nm: above kTol, not a hit
    SCOPED_TRACE(testing::Message() << "gap " << share << " of the tolerance");
    const TerraceField terrace(m + share * eps, n);
    const MarchRun with_eps = MarchToEnd(terrace, root, s, aura, m, eps);
    EXPECT_EQ(MarchToEnd(terrace, root, s, aura, m).reading, 0.0);
    if (share >= 1.0) {
      EXPECT_EQ(with_eps.reading, 0.0);
      continue;
    }
    // The gap (m + share·ε) − m is off by an ulp of m (1.4e-20 m), so the reading by less than
    // δ·c·1.4e-20/ε ≈ 4e-19 m.
    EXPECT_NEAR(with_eps.reading, aura * c * (1.0 - share), 1e-18);
    EXPECT_TRUE(with_eps.normal.isApprox(n));
  }
  const TerraceField touching(m, n);
  const MarchRun at_level = MarchToEnd(touching, root, s, aura, m, eps);
  EXPECT_NEAR(at_level.reading, aura * c, 1e-18);
}

}  // namespace
}  // namespace hapnav::haptics
