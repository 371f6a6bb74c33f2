#include "haptics/distance_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace hapnav::haptics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t Lin(const Index3& d, int i, int j, int k) {
  return static_cast<std::size_t>(i) +
         static_cast<std::size_t>(d.x()) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(d.y()) * k);
}

// min over voxels with (mask != 0) == value of Σ (s_a Δ_a)², by brute force.
double BruteSquared(const std::vector<std::uint8_t>& mask, const Index3& d, const Vec3& s, int i, int j, int k,
                    bool value) {
  double best = kInf;
  for (int c = 0; c < d.z(); ++c)
    for (int b = 0; b < d.y(); ++b)
      for (int a = 0; a < d.x(); ++a) {
        if ((mask[Lin(d, a, b, c)] != 0) != value) continue;
        const double dx = s.x() * (i - a), dy = s.y() * (j - b), dz = s.z() * (k - c);
        best = std::min(best, dx * dx + dy * dy + dz * dz);
      }
  return best;
}

// The squared distance from centre (i, j, k) to the union of the cubes (centre ± s/2) of the
// voxels with (mask != 0) == value, by brute force: the squared gap to a box, axis by axis.
double BruteCubeSquared(const std::vector<std::uint8_t>& mask, const Index3& d, const Vec3& s, int i, int j, int k,
                        bool value) {
  double best = kInf;
  auto gap = [](double spacing, int n) { return spacing * std::max(0.0, std::abs(n) - 0.5); };
  for (int c = 0; c < d.z(); ++c)
    for (int b = 0; b < d.y(); ++b)
      for (int a = 0; a < d.x(); ++a) {
        if ((mask[Lin(d, a, b, c)] != 0) != value) continue;
        const double gx = gap(s.x(), i - a), gy = gap(s.y(), j - b), gz = gap(s.z(), k - c);
        best = std::min(best, gx * gx + gy * gy + gz * gz);
      }
  return best;
}

std::vector<std::uint8_t> RandomMask(std::mt19937& rng, const Index3& d, double density) {
  std::bernoulli_distribution on(density);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(d.prod()));
  for (auto& m : mask) m = on(rng) ? 1 : 0;
  return mask;
}

TEST(SquaredDistanceToFeatures, UnitSpacingIsExactOnIntegers) {
  // With unit spacing every value is an integer below 2^53 and the envelope's breakpoints are
  // rationals with denominators ≤ 2n, far from their rounding error: the result is exact.
  std::mt19937 rng(1);
  for (int trial = 0; trial < 40; ++trial) {
    std::uniform_int_distribution<int> dim(1, 9);
    const Index3 d(dim(rng), dim(rng), dim(rng));
    const auto mask = RandomMask(rng, d, trial % 2 ? 0.05 : 0.3);
    const auto got = SquaredDistanceToFeatures(mask, d, Vec3::Ones());
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i)
          ASSERT_EQ(got[Lin(d, i, j, k)], BruteSquared(mask, d, Vec3::Ones(), i, j, k, true))
              << "trial " << trial << " at " << i << "," << j << "," << k;
  }
}

TEST(SquaredDistanceToFeatures, AnisotropicSpacingMatchesBruteForce) {
  // Each value is a sum of three rounded products s_a²Δ_a², with relative error ≤ a few ulps
  // (≈ 1e-15); at near-ties the envelope may pick either parabola, whose values then agree to
  // the same rounding. Tolerance 1e-12 relative leaves three orders of magnitude.
  std::mt19937 rng(2);
  const Vec3 spacings[] = {Vec3(0.7e-3, 1.3e-3, 0.45e-3), Vec3(2e-3, 0.5e-3, 0.5e-3), Vec3(1e-3, 1e-3, 3.1e-3)};
  for (int trial = 0; trial < 45; ++trial) {
    const Vec3& s = spacings[trial % 3];
    std::uniform_int_distribution<int> dim(1, 10);
    const Index3 d(dim(rng), dim(rng), dim(rng));
    const auto mask = RandomMask(rng, d, (trial % 5 + 1) * 0.04);
    const auto got = SquaredDistanceToFeatures(mask, d, s);
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const double want = BruteSquared(mask, d, s, i, j, k, true);
          const double value = got[Lin(d, i, j, k)];
          if (std::isinf(want)) {
            ASSERT_TRUE(std::isinf(value) && value > 0);
          } else {
            ASSERT_NEAR(value, want, 1e-12 * want) << "trial " << trial << " at " << i << "," << j << "," << k;
          }
        }
  }
}

TEST(SquaredDistanceToFeatures, NoFeatureGivesInfinityAndLongLinesWork) {
  const Index3 d(3, 4, 5);
  const auto none = SquaredDistanceToFeatures(std::vector<std::uint8_t>(60, 0), d, Vec3::Ones());
  for (double v : none) EXPECT_EQ(v, kInf);
  // One feature in a long line: D = (s·Δ)², exact for these representable squares.
  const Index3 line(1, 1, 300);
  std::vector<std::uint8_t> mask(300, 0);
  mask[123] = 1;
  const auto got = SquaredDistanceToFeatures(mask, line, Vec3(1, 1, 0.5));
  for (int k = 0; k < 300; ++k) EXPECT_EQ(got[k], 0.25 * (k - 123) * (k - 123));
}

TEST(SignedDistanceFromMask, ZeroLevelIsHalfWayAcrossASlab) {
  // A single inside slab i = 4: its face neighbours are h from the nearest inside centre, so
  // φ = h − h/2 = +h/2; the slab voxels are h from the nearest outside centre: φ = −h/2.
  // Values are exact in double; stored as float: relative error ≤ 2^-24 of |φ| ≤ 5h → 1e-6 h.
  const double h = 0.8e-3;
  const Index3 d(9, 4, 3);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(d.prod()), 0);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j) mask[Lin(d, 4, j, k)] = 1;
  const auto phi = SignedDistanceFromMask(mask, d, Vec3::Constant(h));
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const double want = i == 4 ? -h / 2 : std::abs(i - 4) * h - h / 2;
        EXPECT_NEAR(phi[Lin(d, i, j, k)], want, 1e-6 * h) << i;
      }
}

TEST(SignedDistanceFromMask, AnisotropicZeroLevelIsOnTheCubeFacesAlongEveryAxis) {
  // Spacing (2h, h, h). Across a face normal to y the neighbours read ∓h/2; across a face normal
  // to x (2h) they read ∓h: half of that axis's spacing, so the zero level of the interpolant is
  // on the face along the coarse axis too. Further out: the distance to the slab's face,
  // (|Δ| − ½)·s along the axis.
  const double h = 0.5e-3;
  const Vec3 s(2 * h, h, h);
  const Index3 d(7, 7, 2);
  std::vector<std::uint8_t> slab_y(static_cast<std::size_t>(d.prod()), 0), slab_x(slab_y);
  for (int k = 0; k < d.z(); ++k)
    for (int t = 0; t < 7; ++t) {
      slab_y[Lin(d, t, 3, k)] = 1;
      slab_x[Lin(d, 3, t, k)] = 1;
    }
  const auto phi_y = SignedDistanceFromMask(slab_y, d, s);
  const auto phi_x = SignedDistanceFromMask(slab_x, d, s);
  const double tol = 1e-6 * h;  // float storage of values ≤ 7h
  EXPECT_NEAR(phi_y[Lin(d, 2, 3, 0)], -h / 2, tol);
  EXPECT_NEAR(phi_y[Lin(d, 2, 4, 0)], h / 2, tol);
  EXPECT_NEAR(phi_y[Lin(d, 2, 6, 1)], 2.5 * h, tol);
  EXPECT_NEAR(phi_x[Lin(d, 3, 2, 0)], -h, tol);
  EXPECT_NEAR(phi_x[Lin(d, 4, 2, 0)], h, tol);
  EXPECT_NEAR(phi_x[Lin(d, 6, 2, 1)], 5 * h, tol);
}

TEST(SignedDistanceFromMask, RandomMasksMatchTheDefinition) {
  // The definition by brute force (distance from the centre to the union of the other phase's
  // cubes); float storage: |error| ≤ 2^-24 |φ| plus the transform's 1e-15.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    std::uniform_int_distribution<int> dim(2, 9);
    const Index3 d(dim(rng), dim(rng), dim(rng));
    const Vec3 s = trial % 3 == 1   ? Vec3(1e-3, 0.6e-3, 1.7e-3)
                   : trial % 3 == 2 ? Vec3(0.5e-3, 0.5e-3, 3e-3)
                                    : Vec3::Constant(1e-3);
    auto mask = RandomMask(rng, d, trial % 4 == 0 ? 0.1 : 0.4);
    mask[0] = 1;
    mask[1] = 0;  // both phases present
    const auto phi = SignedDistanceFromMask(mask, d, s);
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const bool in = mask[Lin(d, i, j, k)] != 0;
          const double dist = std::sqrt(BruteCubeSquared(mask, d, s, i, j, k, !in));
          const double want = in ? -dist : dist;
          ASSERT_NEAR(phi[Lin(d, i, j, k)], want, 1e-7 * std::abs(want) + 1e-15) << trial;
        }
  }
}

TEST(SignedDistanceFromMask, VoxelisedSphereWithinStaircaseBounds) {
  // Mask S = voxel centres c with |c − c0| ≤ R, ψ = |p − c0| − R. S's cubes lie within
  // R + √3h/2 of c0 (a cube's points are within half a diagonal of its centre), and they cover
  // the ball of radius R − √3h/2 (a point's cube centre is within √3h/2 of it, so inside R).
  // The other phase's cubes cover |x − c0| ≥ R + √3h/2 and lie in |x − c0| ≥ R − √3h/2. Either
  // way the surface of S's cubes lies between the spheres R ∓ √3h/2, so |φ − ψ| ≤ √3h/2 at
  // every centre. Float storage adds ≤ 1e-6 h.
  const double h = 1e-3;
  const Index3 d(30, 30, 30);
  const Vec3 c0(14.3e-3, 15.1e-3, 13.77e-3);
  const double R = 9.6e-3;
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(d.prod()));
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) mask[Lin(d, i, j, k)] = (h * Vec3(i, j, k) - c0).norm() <= R;
  const auto phi = SignedDistanceFromMask(mask, d, Vec3::Constant(h));
  const double bound = 0.5 * std::sqrt(3.0) * h + 1e-6 * h;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const double psi = (h * Vec3(i, j, k) - c0).norm() - R;
        ASSERT_LE(std::abs(phi[Lin(d, i, j, k)] - psi), bound) << i << " " << j << " " << k;
      }
}

TEST(SignedDistanceFromMask, RejectsMasksWithoutSurfaceAndBadInput) {
  const Index3 d(2, 3, 4);
  const std::vector<std::uint8_t> empty(24, 0), full(24, 1);
  EXPECT_THROW(SignedDistanceFromMask(empty, d, Vec3::Ones()), std::invalid_argument);
  EXPECT_THROW(SignedDistanceFromMask(full, d, Vec3::Ones()), std::invalid_argument);
  try {
    SignedDistanceFromMask(empty, d, Vec3::Ones());
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mask has no inside voxel"), std::string::npos) << e.what();
  }
  std::vector<std::uint8_t> ok(24, 0);
  ok[5] = 1;
  EXPECT_THROW(SignedDistanceFromMask(ok, Index3(2, 3, 5), Vec3::Ones()), std::invalid_argument);
  EXPECT_THROW(SignedDistanceFromMask(ok, d, Vec3(1, 0, 1)), std::invalid_argument);
  EXPECT_THROW(SquaredDistanceToFeatures(ok, d, Vec3(1, std::nan(""), 1)), std::invalid_argument);
  EXPECT_THROW(SquaredDistanceToFeatures(ok, Index3(0, 3, 4), Vec3::Ones()), std::invalid_argument);
  EXPECT_NO_THROW(SignedDistanceFromMask(ok, d, Vec3::Ones()));
}

}  // namespace
}  // namespace hapnav::haptics
