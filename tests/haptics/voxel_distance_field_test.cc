#include "haptics/voxel_distance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptics/connected_objects.h"
#include "haptics/distance_transform.h"

namespace hapnav::haptics {
namespace {

const double kSqrt3 = std::sqrt(3.0);

// An orthonormal direction with negative entries and det −1 (a reflected, rotated lattice).
Mat3 OddDirection() {
  return Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix() * Vec3(-1, 1, 1).asDiagonal();
}
Pose SomePose() {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(-1.1, Vec3(0.3, 0.4, -0.8).normalized()).toRotationMatrix();
  X.translation() = Vec3(0.12, -0.05, 0.31);
  return X;
}

std::vector<std::uint8_t> SphereMask(const LabelVolume& v, const Vec3& c_W, double R) {
  std::vector<std::uint8_t> mask(v.voxel_count());
  const Index3& d = v.dims();
  std::size_t n = 0;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i, ++n) mask[n] = (v.IndexToWorld(Vec3(i, j, k)) - c_W).norm() <= R;
  return mask;
}

// Voxels with lo ≤ ijk ≤ hi.
std::vector<std::uint8_t> CuboidMask(const LabelVolume& v, const Index3& lo, const Index3& hi) {
  std::vector<std::uint8_t> mask(v.voxel_count());
  const Index3& d = v.dims();
  std::size_t n = 0;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i, ++n)
        mask[n] = (Index3(i, j, k).array() >= lo.array()).all() && (Index3(i, j, k).array() <= hi.array()).all();
  return mask;
}

double Angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

Vec3 FiniteDifferenceGradient(const DistanceField& f, const Vec3& p, double eps) {
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    const Vec3 e = eps * Vec3::Unit(a);
    g[a] = (f.Evaluate(p + e).phi_m - f.Evaluate(p - e).phi_m) / (2 * eps);
  }
  return g;
}

bool InSampleBox(const VoxelDistanceField& f, const LabelVolume& v, const Vec3& p_W) {
  const Vec3 r = v.WorldToIndex(p_W) - f.sample_origin_index().cast<double>();
  return (r.array() >= 0).all() && (r.array() <= (f.sample_dims() - Index3::Ones()).cast<double>().array()).all();
}

// ψ = |p − c0| − R of the analytic sphere the mask voxelises.
struct SphereCase {
  LabelVolume volume;
  Vec3 c0;
  double R;
};

std::vector<SphereCase> SphereCases() {
  std::vector<SphereCase> cases;
  // Axis aligned, isotropic 1 mm.
  cases.push_back({LabelVolume(Index3(32, 32, 32), Vec3(-16e-3, -16e-3, -16e-3), Vec3::Constant(1e-3)),
                   Vec3(0.31e-3, -0.44e-3, 0.12e-3), 9.6e-3});
  // Rotated and reflected lattice, anisotropic, placed by a non-identity X_WV.
  const Pose X_WV = SomePose();
  LabelVolume rotated(Index3(36, 44, 30), Vec3(0.01, 0.02, -0.015), Vec3(1.0e-3, 0.8e-3, 1.2e-3), OddDirection(), X_WV);
  cases.push_back({rotated, rotated.IndexToWorld(Vec3(17.3, 21.6, 14.2)), 9.6e-3});
  return cases;
}

TEST(VoxelDistanceField, VoxelisedSphereMatchesAnalyticWithinStaircaseBound) {
  // Samples (see distance_transform_test, VoxelisedSphereWithinStaircaseBounds, with the
  // lattice's covering radius |s|/2 in place of √3h/2): outside, ψ − h/2 ≤ φ ≤ ψ + |s| − h/2;
  // inside, ψ − (|s| − h/2) ≤ φ ≤ ψ + h/2 (h = min spacing). Between samples φ is the
  // trilinear blend, so |φ − I ψ| ≤ B = |s| − h/2, and trilinear interpolation of ψ errs by
  // ≤ Σ_a s_a²/8 · max|∂²ψ/∂x_a²| ≤ |s|²/(8 r_min), |∇²ψ| ≤ 1/r, r_min ≥ |p − c0| − |s|.
  // Fixed-point storage adds ≤ phi_step/2 (a convex blend of samples each within it), float
  // blending ≤ 2^-24 |φ| < 1e-9 m. The zero-level hold lowers samples by at most
  // zero_level_offset_m(), so φ may read that much lower (never higher).
  std::mt19937 rng(10);
  for (const SphereCase& c : SphereCases()) {
    const auto field = VoxelDistanceField::FromMask(c.volume, SphereMask(c.volume, c.c0, c.R));
    const Vec3 s = c.volume.spacing();
    const double h = s.minCoeff(), B = s.norm() - h / 2;
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> band(-2 * s.maxCoeff(), 2 * s.maxCoeff());
    for (int n = 0; n < 3000; ++n) {
      const Vec3 u = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
      const double psi = band(rng);
      const Vec3 p = c.c0 + (c.R + psi) * u;
      const FieldSample f = field.Evaluate(p);
      ASSERT_TRUE(f.in_bounds);
      const double r_min = c.R + psi - s.norm();
      const double tolerance = B + s.squaredNorm() / (8 * r_min) + field.phi_step_m() / 2 + 1e-9;
      ASSERT_LE(f.phi_m, psi + tolerance);
      ASSERT_GE(f.phi_m, psi - tolerance - field.zero_level_offset_m());
      ASSERT_NEAR(f.normal_W.norm(), 1.0, 1e-12);
    }
    // At the lattice centres φ is the distance to the surface of the labelled cubes, which lies
    // between the spheres R ∓ |s|/2 (a cube's points are within half its diagonal of its centre,
    // labelled centres are within R, unlabelled ones beyond it): |φ − ψ| ≤ |s|/2 (no
    // interpolation; the affine's rounding moves r by ~1e-14 index units, far below the 1e-9 m
    // slack), plus half a fixed-point step. The outermost layer is skipped: rounding may put it
    // just outside the sample box, where φ is the lower bound. Centres outside the band read the
    // band's lower bound: at least the padding, at most the distance to the labelled cubes
    // (≤ ψ + |s|/2). The zero-level hold may lower a centre by up to zero_level_offset_m().
    const Index3 o = field.sample_origin_index(), d = field.sample_dims();
    for (int k = 1; k < d.z() - 1; ++k)
      for (int j = 1; j < d.y() - 1; ++j)
        for (int i = 1; i < d.x() - 1; ++i) {
          const Vec3 p = c.volume.IndexToWorld((o + Index3(i, j, k)).cast<double>());
          const double psi = (p - c.c0).norm() - c.R;
          const FieldSample f = field.Evaluate(p);
          if (!f.in_bounds) {
            ASSERT_GE(f.phi_m, field.padding_m());
            ASSERT_LE(f.phi_m, psi + s.norm() / 2 + 1e-9);
            continue;
          }
          const double tolerance = s.norm() / 2 + field.phi_step_m() / 2 + 1e-9;
          ASSERT_LE(f.phi_m, psi + tolerance);
          ASSERT_GE(f.phi_m, psi - tolerance - field.zero_level_offset_m());
        }
  }
}

TEST(VoxelDistanceField, RotatedVolumeGivesTheSameWorldFieldAsTheAxisAlignedOne) {
  // The same index mask placed by two lattices that differ by an isometry T (here with a
  // reflection): both store the same samples (identical EDT input; the metric spacings agree
  // to 1 ulp, so floats differ by ≤ 1 ulp of |φ| ≤ 0.05 m, 6e-9 m), and the world → index
  // maps agree to ~1e-14 index units. Hence φ₂(T p) = φ₁(p) within 1e-8 m plus one fixed-point
  // step (a float ulp apart may round to neighbouring steps), and n₂ = L n₁ within 1e-5
  // (normalised float gradients, ulp-level differences) plus the gradients' rounding: each
  // field's world gradient is within √3·step/2 of the exact one, and a normalised vector moves by
  // ≤ 2|Δg|/|g|; |g| ≥ 1/2 here (a smoothed sphere distance, |∇| ≈ 1 off its centre).
  const Index3 dims(28, 30, 26);
  const Vec3 s(1.0e-3, 0.8e-3, 1.2e-3);
  const LabelVolume axis(dims, Vec3(-14e-3, -12e-3, -15e-3), s);
  const LabelVolume rotated(dims, Vec3(0.02, -0.01, 0.03), s, OddDirection(), SomePose());
  const auto mask = SphereMask(axis, Vec3(0.4e-3, 0.3e-3, -0.2e-3), 8.3e-3);
  const auto f1 = VoxelDistanceField::FromMask(axis, mask);
  const auto f2 = VoxelDistanceField::FromMask(rotated, mask);
  const Mat3 lin = SomePose().linear() * OddDirection();  // T's linear part (axis: D = I, X_WV = I)
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-0.03, 0.03);  // inside and outside the sample box
  int outside = 0;
  for (int n = 0; n < 4000; ++n) {
    const Vec3 p1(coord(rng), coord(rng), coord(rng));
    const Vec3 p2 = rotated.IndexToWorld(axis.WorldToIndex(p1));
    const FieldSample a = f1.Evaluate(p1), b = f2.Evaluate(p2);
    ASSERT_NEAR(a.phi_m, b.phi_m, 1e-8 + f1.phi_step_m());
    ASSERT_EQ(a.in_bounds, b.in_bounds);
    ASSERT_LT((b.normal_W - lin * a.normal_W).norm(),
              1e-5 + 4 * kSqrt3 * (f1.gradient_step() + f2.gradient_step()) / 2);
    outside += !a.in_bounds;
  }
  EXPECT_GT(outside, 100);
}

TEST(VoxelDistanceField, NormalIsContinuousAcrossCellBorders) {
  // Inside a cell the blended index gradient g = Σ w_c G_c is trilinear, so |∂g/∂r_a| ≤ L =
  // max edge |G_{c+e_a} − G_c|. The samples are 1-Lipschitz along the axes (also across the
  // surface: neighbours read ±h/2), so each central difference has |G_a| ≤ h and L ≤ 2√3 h.
  // A step δ (world, isotropic h) moves r by δ/h, so |Δg| ≤ √3 L δ/h = 6δ and, in the world,
  // |Δg_W| = |Δg|/h. With |n₁ − n₂| ≤ 2|Δg_W|/|g_W| and angle ≤ (π/2)|n₁ − n₂|:
  //   angle per step ≤ 6π δ / g_lo,   g_lo = a lower bound of |g| on the cell.
  // g_lo: g is a convex combination of the corner G_c, so |g| ≥ min_c û·G_c for the unit mean
  // û of the corners; computed here from the samples (recomputed from the mask as documented).
  // 1e-6 rad covers float rounding of the stored gradients.
  const double h = 1e-3;
  const LabelVolume volume(Index3(32, 32, 32), Vec3(-16e-3, -16e-3, -16e-3), Vec3::Constant(h), OddDirection(),
                           SomePose());
  const Vec3 c0 = volume.IndexToWorld(Vec3(15.7, 16.2, 15.9));
  const double R = 9.3e-3;
  const auto mask = SphereMask(volume, c0, R);
  const auto field = VoxelDistanceField::FromMask(volume, mask);

  const Index3 o = field.sample_origin_index(), d = field.sample_dims();
  std::vector<std::uint8_t> box_mask(static_cast<std::size_t>(d.prod()), 0);
  auto lin = [&](const Index3& ijk) {
    return static_cast<std::size_t>(ijk.x()) +
           static_cast<std::size_t>(d.x()) * (ijk.y() + static_cast<std::size_t>(d.y()) * ijk.z());
  };
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const Index3 v = o + Index3(i, j, k);
        if (volume.Contains(v)) box_mask[lin(Index3(i, j, k))] = mask[volume.LinearIndex(v)];
      }
  const auto phi = SignedDistanceFromMask(box_mask, d, volume.spacing());
  auto G = [&](const Index3& c) {
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      const Index3 e = Index3::Unit(a);
      if (c[a] == 0)
        g[a] = phi[lin(c + e)] - phi[lin(c)];
      else if (c[a] == d[a] - 1)
        g[a] = phi[lin(c)] - phi[lin(c - e)];
      else
        g[a] = 0.5 * (double(phi[lin(c + e)]) - phi[lin(c - e)]);
    }
    return g;
  };
  auto g_lo = [&](const Vec3& r) {
    const Index3 c = r.array().floor().cast<int>().matrix().cwiseMin(d - 2 * Index3::Ones());
    Vec3 mean = Vec3::Zero();
    for (int q = 0; q < 8; ++q) mean += G(c + Index3(q & 1, (q >> 1) & 1, (q >> 2) & 1));
    const Vec3 u = mean.normalized();
    double lo = 1e9;
    for (int q = 0; q < 8; ++q) lo = std::min(lo, u.dot(G(c + Index3(q & 1, (q >> 1) & 1, (q >> 2) & 1))));
    return lo;
  };

  // Lines near the surface, oblique to the lattice: one tangential at ψ ≈ 1.3h, one crossing
  // the surface obliquely, 12h each.
  const Vec3 radial = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 tangent = radial.cross(Vec3(0.2, 0.9, -0.1)).normalized();
  const struct {
    Vec3 start, dir;
  } lines[] = {
      {c0 + (R + 1.3 * h) * radial - 6 * h * tangent, tangent},
      {c0 + (R - 3 * h) * radial - 5 * h * tangent, (0.4 * radial + tangent).normalized()},
  };
  const double delta = h / 4000;
  for (const auto& line : lines) {
    FieldSample prev = field.Evaluate(line.start);
    Index3 prev_cell = volume.WorldToIndex(line.start).array().floor().cast<int>().matrix();
    int borders = 0;
    for (int step = 1; step <= 48000; ++step) {  // 12 h
      const Vec3 p = line.start + step * delta * line.dir;
      const FieldSample cur = field.Evaluate(p);
      ASSERT_TRUE(cur.in_bounds);
      const double lo = g_lo(volume.WorldToIndex(p - delta * line.dir) - o.cast<double>());
      ASSERT_GT(lo, 0.2 * h) << "the bound needs a gradient bounded away from 0 at step " << step;
      ASSERT_LE(Angle(prev.normal_W, cur.normal_W), 6 * M_PI * delta / lo + 1e-6) << "step " << step;
      const Index3 cell = volume.WorldToIndex(p).array().floor().cast<int>().matrix();
      borders += (cell != prev_cell);
      prev_cell = cell;
      prev = cur;
    }
    EXPECT_GE(borders, 10);
  }
}

TEST(VoxelDistanceField, NormalMatchesTheGradientOfPhi) {
  const Vec3 s(1.0e-3, 0.8e-3, 1.2e-3);
  const LabelVolume volume(Index3(20, 20, 20), Vec3(0.01, 0.0, -0.02), s, OddDirection(), SomePose());
  const Index3 lo(6, 9, 6), hi(13, 11, 13);
  VoxelFieldConfig options;
  options.padding_m = 0.055;
  options.normal_smoothing_passes = 0;  // the normal of φ's own central differences
  const auto field = VoxelDistanceField::FromMask(volume, CuboidMask(volume, lo, hi), options);
  const Vec3 origin_W = volume.IndexToWorld(Vec3::Zero());
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> off(30.0, 40.0), mid(1.0, 6.0);

  // (a) In front of the +y face the samples are exactly linear, (j − j_max − ½) s_y (for
  // i, k ∈ [lo, hi]; cells with r_x, r_z ∈ [lo + 1, hi − 1] keep their stencil there): φ and
  // its trilinear interpolant are that linear function, and the normal is the world +y index
  // axis. Float samples (|φ| ≤ 0.05 m, ulp 4e-9 m) give gradient noise ≤ 2·4e-9/s_min = 1e-5;
  // the stored gradient's rounding (≤ √3·gradient_step/2, |g| = 1) moves the normal by ≤ 2× that;
  // φ's rounding (≤ phi_step/2 per sample) tilts the trilinear gradient by ≤ √3·phi_step/s_min.
  const Vec3 y_axis = (volume.IndexToWorld(Vec3::UnitY()) - origin_W).normalized();
  for (int n = 0; n < 200; ++n) {
    const Vec3 p = volume.IndexToWorld(Vec3(lo.x() + mid(rng), hi.y() + off(rng), lo.z() + mid(rng)));
    const FieldSample f = field.Evaluate(p);
    ASSERT_LT((f.normal_W - y_axis).norm(), 1e-5 + kSqrt3 * field.gradient_step());
    ASSERT_LT((FiniteDifferenceGradient(field, p, 1e-5) - y_axis).norm(),
              1e-4 + kSqrt3 * field.phi_step_m() / s.minCoeff());
  }

  // (b) Beyond the corner the nearest point of the labelled cubes is the corner q of the corner
  // voxel's cube for the whole stencil, so the samples are f(x) = |x − q|, with |∇²f| ≤ 1/r. Each blended component
  // is Σ w_c ∂_a f(ξ_c), ξ_c on [c − e_a, c + e_a], |ξ_c − p| ≤ 2|s|: its error ≤ √6 |s|/r_min
  // (vector); the trilinear gradient is Σ w ∂_a f(ξ) on cell edges, |ξ − p| ≤ |s|: error
  // ≤ √3 |s|/r_min; r_min = |p − q| − 2|s|. Each is an angle ≤ asin(error) from ∇f = unit
  // (p − q); float noise and the fixed-point rounding as in (a) add 1e-4 + the two steps' terms.
  // Offsets of 20–30 voxels keep p within 30|s| = 53 mm of q, inside the band (padding 55 mm).
  const Vec3 q = volume.IndexToWorld(hi.cast<double>() + Vec3::Constant(0.5));
  std::uniform_real_distribution<double> beyond(20.0, 30.0);
  for (int n = 0; n < 300; ++n) {
    const Vec3 p = volume.IndexToWorld(hi.cast<double>() + Vec3(beyond(rng), beyond(rng), beyond(rng)));
    const double r_min = (p - q).norm() - 2 * s.norm();
    const double e_blend = std::sqrt(6.0) * s.norm() / r_min, e_tri = kSqrt3 * s.norm() / r_min;
    const FieldSample f = field.Evaluate(p);
    ASSERT_TRUE(f.in_bounds);
    const Vec3 fd = FiniteDifferenceGradient(field, p, 1e-5);
    const double e_q = kSqrt3 * field.gradient_step(), e_fd = kSqrt3 * field.phi_step_m() / s.minCoeff();
    ASSERT_LE(Angle(f.normal_W, p - q), std::asin(e_blend) + 1e-4 + e_q);
    ASSERT_LE(Angle(f.normal_W, fd), std::asin(e_blend) + std::asin(e_tri) + 1e-4 + e_q + 2 * e_fd);
    ASSERT_NEAR(fd.norm(), 1.0, e_tri + 1e-4 + e_fd);
  }
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(VoxelDistanceField, PhiAndTheBatchedReadingsAreEvaluateBitForBit) {
  // Points in the band, outside it in the sample box, outside the box, and not finite; the batch
  // runs in chunks (kChunk), so its length is not a multiple of one.
  const Vec3 s(1.0e-3, 0.8e-3, 1.2e-3);
  const LabelVolume volume(Index3(30, 36, 26), Vec3(-0.01, 0.02, 0.0), s, OddDirection(), SomePose());
  const Vec3 c0 = volume.IndexToWorld(Vec3(14.6, 17.2, 12.9));
  VoxelFieldConfig options;
  options.padding_m = 2e-3;
  const auto field = VoxelDistanceField::FromMask(volume, SphereMask(volume, c0, 7.5e-3), options);
  std::mt19937 rng(31);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> dist(0.0, 0.03);
  std::vector<Vec3> points;
  for (int n = 0; n < 1001; ++n) {
    points.push_back(c0 + dist(rng) * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized());
  }
  points[17] = Vec3(std::nan(""), 0, 0);
  points[500] = Vec3::Constant(std::numeric_limits<double>::infinity());
  std::vector<FieldSample> many(points.size());
  std::vector<double> phis(points.size());
  field.EvaluateMany(points.data(), static_cast<int>(points.size()), many.data());
  field.PhiMany(points.data(), static_cast<int>(points.size()), phis.data());
  int band = 0, outside = 0;
  for (std::size_t m = 0; m < points.size(); ++m) {
    const FieldSample one = field.Evaluate(points[m]);
    ASSERT_TRUE(SameBits(one.phi_m, field.Phi(points[m]))) << m;
    ASSERT_TRUE(SameBits(one.phi_m, many[m].phi_m)) << m;
    ASSERT_TRUE(SameBits(one.phi_m, phis[m])) << m;
    ASSERT_EQ(one.in_bounds, many[m].in_bounds);
    for (int a = 0; a < 3; ++a) ASSERT_TRUE(SameBits(one.normal_W[a], many[m].normal_W[a])) << m;
    band += one.in_bounds;
    outside += !one.in_bounds && std::isfinite(one.phi_m);
  }
  EXPECT_GT(band, 100);
  EXPECT_GT(outside, 100);
  EXPECT_TRUE(std::isnan(many[17].phi_m) && std::isnan(phis[500]));
}

TEST(VoxelDistanceField, OutsideTheBandPhiBoundsTheBandFromBelow) {
  // Culling reads φ at a reference point that may lie outside the band and rules out a point p
  // in it when φ(ref) − L·|p − ref| ≥ the cull level. That is exact when φ(p) ≥ φ(ref) −
  // L·|p − ref| for p in the band and any ref: outside the band φ is at most the interpolant of
  // all the box's samples (its corners' least value less a cell diagonal), whose Lipschitz bound
  // L is. Also there φ ≥ the padding and ≤ the distance to the labelled cubes (≤ ψ + |s|/2 for
  // the ball ψ they voxelise). 1e-8 m: float blending.
  const Vec3 s(1.0e-3, 0.8e-3, 1.2e-3);
  const LabelVolume volume(Index3(40, 44, 36), Vec3(0.01, -0.02, 0.0), s, OddDirection(), SomePose());
  const Vec3 c0 = volume.IndexToWorld(Vec3(19.6, 21.2, 17.9));
  const double R = 7.5e-3;
  VoxelFieldConfig options;
  options.padding_m = 2e-3;
  const auto field = VoxelDistanceField::FromMask(volume, SphereMask(volume, c0, R), options);
  const double L = field.lipschitz_bound();
  std::mt19937 rng(32);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> near(R - 3e-3, R + 2e-3), far(R + 4e-3, R + 20e-3);
  int pairs = 0;
  for (int n = 0; n < 4000; ++n) {
    const Vec3 p = c0 + near(rng) * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Vec3 ref = c0 + far(rng) * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const FieldSample a = field.Evaluate(p), b = field.Evaluate(ref);
    if (!a.in_bounds || b.in_bounds || !std::isfinite(b.phi_m)) continue;
    ++pairs;
    ASSERT_GE(a.phi_m, b.phi_m - L * (p - ref).norm() - 1e-8);
    ASSERT_GE(b.phi_m, options.padding_m);
    ASSERT_LE(b.phi_m, (ref - c0).norm() - R + s.norm() / 2 + 1e-9);
  }
  EXPECT_GT(pairs, 1000);
}

TEST(VoxelDistanceField, OutsideTheSampleBoxPhiIsTheDistanceToTheObjectBox) {
  const Vec3 s(1.0e-3, 0.8e-3, 1.2e-3);
  const LabelVolume volume(Index3(30, 36, 26), Vec3(-0.01, 0.02, 0.0), s, OddDirection(), SomePose());
  const Vec3 c0 = volume.IndexToWorld(Vec3(14.6, 17.2, 12.9));
  const auto mask = SphereMask(volume, c0, 7.5e-3);
  VoxelFieldConfig options;
  options.padding_m = 2e-3;
  const auto field = VoxelDistanceField::FromMask(volume, mask, options);
  const Vec3 box_lo = field.object_min_index().cast<double>() - Vec3::Constant(0.5);
  const Vec3 box_hi = field.object_max_index().cast<double>() + Vec3::Constant(0.5);
  std::vector<Vec3> centres;
  for (int k = 0; k < volume.dims().z(); ++k)
    for (int j = 0; j < volume.dims().y(); ++j)
      for (int i = 0; i < volume.dims().x(); ++i)
        if (mask[volume.LinearIndex(Index3(i, j, k))]) centres.push_back(Vec3(i, j, k));

  std::mt19937 rng(13);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> dist(0.0, 0.03);
  int tested = 0;
  for (int n = 0; n < 3000 && tested < 400; ++n) {
    const Vec3 p = c0 + (10e-3 + dist(rng)) * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    if (InSampleBox(field, volume, p)) continue;
    ++tested;
    const FieldSample f = field.Evaluate(p);
    EXPECT_FALSE(f.in_bounds);
    // The same distance computed through the public geometry: clamp in index space (the lattice
    // is orthogonal, so that is the world closest point); rounding ~1e-16 of 0.05 m.
    const Vec3 closest = volume.IndexToWorld(volume.WorldToIndex(p).cwiseMax(box_lo).cwiseMin(box_hi));
    ASSERT_NEAR(f.phi_m, (p - closest).norm(), 1e-12);
    ASSERT_LT((f.normal_W - (p - closest).normalized()).norm(), 1e-9);
    // A lower bound: every inside centre c lies ≥ s_a/2 ≥ h/2 inside the box along each axis,
    // so d(p, box) ≤ d(p, c) − h/2 (the field's own definition), and the box holds every
    // voxel cube, so d(p, box) ≤ the distance to the voxelised object.
    double to_centres = 1e9, to_cubes = 1e9;
    const Vec3 r = volume.WorldToIndex(p);
    for (const Vec3& c : centres) {
      to_centres = std::min(to_centres, (p - volume.IndexToWorld(c)).norm());
      const Vec3 in_cube = r.cwiseMax(c - Vec3::Constant(0.5)).cwiseMin(c + Vec3::Constant(0.5));
      to_cubes = std::min(to_cubes, (p - volume.IndexToWorld(in_cube)).norm());
    }
    ASSERT_LE(f.phi_m, to_centres - s.minCoeff() / 2 + 1e-12);
    ASSERT_LE(f.phi_m, to_cubes + 1e-12);
    // Outside the sample box the distance to the object box exceeds the padding by ≥ half a
    // voxel (the box is grown by ceil(padding/s_a) + 1 voxels).
    ASSERT_GE(f.phi_m, options.padding_m + s.minCoeff() / 2 - 1e-12);
  }
  EXPECT_EQ(tested, 400);
}

TEST(VoxelDistanceField, PhiIsContinuousAcrossTheSampleBoxBorderInFrontOfAFace) {
  // In front of a flat face of a cuboid the samples are exactly (i − i_max) h − h/2, which is
  // also the distance to the object box; trilinear interpolation reproduces it, so the two
  // sides of the border differ only by float rounding (≤ 1e-9 m at |φ| ≤ 0.01 m) and the step
  // across the border (2e-6 index units, ≤ 2.4e-9 m), plus half a fixed-point step of φ. The
  // normals of φ's own central differences are both the face's axis (float gradients
  // normalised: 1e-5; rounded to gradient_step: ≤ √3·step of the unit gradient).
  const double h = 0.6e-3;
  const LabelVolume volume(Index3(16, 16, 16), Vec3(0.01, 0.02, 0.03), Vec3::Constant(h), OddDirection(), SomePose());
  const Index3 lo(5, 4, 6), hi(10, 11, 9);
  VoxelFieldConfig options;
  options.normal_smoothing_passes = 0;
  const auto field = VoxelDistanceField::FromMask(volume, CuboidMask(volume, lo, hi), options);
  const double border = field.sample_origin_index().x() + field.sample_dims().x() - 1;
  for (double j : {5.0, 7.3, 9.9}) {  // cells whose y stencil stays in front of the face
    const Vec3 in = volume.IndexToWorld(Vec3(border - 1e-6, j, 7.5));
    const Vec3 out = volume.IndexToWorld(Vec3(border + 1e-6, j, 7.5));
    const FieldSample a = field.Evaluate(in), b = field.Evaluate(out);
    EXPECT_TRUE(a.in_bounds);
    EXPECT_FALSE(b.in_bounds);
    EXPECT_NEAR(a.phi_m, b.phi_m, 4e-9 + field.phi_step_m() / 2);
    EXPECT_NEAR(b.phi_m, (border - hi.x() - 0.5) * h, 4e-9);
    EXPECT_LT((a.normal_W - b.normal_W).norm(), 1e-5 + kSqrt3 * field.gradient_step());
  }
}

TEST(VoxelDistanceField, PhiStaysAbovePaddingOnBothSidesOfTheBorder) {
  // Isotropic h. A border sample is ≥ n h from every inside centre (n = ceil(padding/h) + 1
  // voxels of padding), so φ ≥ n h − h/2 ≥ padding + h/2 there; the next layer has
  // φ ≥ padding − h/2. The last in-bounds point of a ray marched in steps of 0.1h lies within
  // 0.1 index units of the exit face, so its trilinear φ ≥ 0.9(padding + h/2) +
  // 0.1(padding − h/2) = padding + 0.4h. Outside, φ = the box distance ≥ padding + h/2. So,
  // whatever the jump in between, no force (margin + aura ≤ padding) arises on either side.
  const double h = 1e-3;
  const LabelVolume volume(Index3(30, 30, 30), Vec3::Zero(), Vec3::Constant(h));
  const Vec3 c0(15.2e-3, 14.9e-3, 15.1e-3);
  const auto mask = SphereMask(volume, c0, 8e-3);
  VoxelFieldConfig options;
  options.padding_m = 2.5e-3;
  const auto field = VoxelDistanceField::FromMask(volume, mask, options);
  std::mt19937 rng(14);
  std::normal_distribution<double> gauss;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 u = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    double last_in = -1.0;
    bool left = false;
    for (double t = 8e-3; t < 30e-3 && !left; t += 0.1 * h) {
      const FieldSample f = field.Evaluate(c0 + t * u);
      if (f.in_bounds) {
        last_in = f.phi_m;
        continue;
      }
      ASSERT_GE(last_in, options.padding_m + 0.4 * h - 1e-9);
      ASSERT_GE(f.phi_m, options.padding_m + 0.5 * h - 1e-12);
      left = true;
    }
    ASSERT_TRUE(left);
  }
}

TEST(VoxelDistanceField, SmoothingPreservesALinearFieldExactly) {
  // Mask i ≤ 9 over the whole volume, x the finest axis (h = s_x): samples with i ≥ 5 and
  // j, k ∈ [6, 23] are exactly (i − 9.5) h (their nearest outside/inside centre is across the
  // x face: ≤ 4 mm versus ≥ 7 mm to the y and z sides). n passes of the 3-tap filter reach n
  // samples; the trilinear cell and its central differences reach one more on each side, so
  // r_x ≥ 6 + n, r_y,z ∈ [7 + n, 22 − n] is exact (the held sample-box faces extrapolate
  // linearly); the normals come from normal_smoothing_passes passes, so their exact range is
  // narrowed by those. Float rounding: ≤ 2^-24·0.012 m per stored value, ≤ 10 roundings → 1e-8 m;
  // the fixed point adds phi_step/2 to φ and √3·gradient_step to the unit normal (1e-6 before).
  const Vec3 s(0.8e-3, 1.0e-3, 1.2e-3);
  const LabelVolume volume(Index3(30, 30, 30), Vec3(-0.01, 0.0, 0.01), s, OddDirection(), SomePose());
  const auto mask = CuboidMask(volume, Index3(0, 0, 0), Index3(9, 29, 29));
  const Vec3 x_axis = (volume.IndexToWorld(Vec3::UnitX()) - volume.IndexToWorld(Vec3::Zero())).normalized();
  for (int passes : {0, 1, 3}) {
    VoxelFieldConfig options;
    options.smoothing_passes = passes;
    const auto field = VoxelDistanceField::FromMask(volume, mask, options);
    const double x_end = field.sample_origin_index().x() + field.sample_dims().x() - 1;
    std::mt19937 rng(15);
    const int reach = std::max(passes, options.normal_smoothing_passes);
    std::uniform_real_distribution<double> rx(6.0 + reach, x_end), ryz(7.0 + reach, 22.0 - reach);
    for (int n = 0; n < 500; ++n) {
      const Vec3 r(rx(rng), ryz(rng), ryz(rng));
      const FieldSample f = field.Evaluate(volume.IndexToWorld(r));
      ASSERT_NEAR(f.phi_m, (r.x() - 9.5) * s.x(), 1e-8 + field.phi_step_m() / 2) << passes;
      ASSERT_LT((f.normal_W - x_axis).norm(), 1e-6 + kSqrt3 * field.gradient_step());
    }
  }
  // On a curved surface smoothing does act: the values change.
  const LabelVolume iso(Index3(24, 24, 24), Vec3::Zero(), Vec3::Constant(1e-3));
  const auto sphere = SphereMask(iso, Vec3(12.2e-3, 11.7e-3, 12.4e-3), 6.3e-3);
  VoxelFieldConfig smooth;
  smooth.smoothing_passes = 2;
  const auto raw = VoxelDistanceField::FromMask(iso, sphere),
             smoothed = VoxelDistanceField::FromMask(iso, sphere, smooth);
  double change = 0;
  for (int i = 0; i < 24; ++i)
    change +=
        std::abs(raw.Evaluate(Vec3(i, 12.5, 12) * 1e-3).phi_m - smoothed.Evaluate(Vec3(i, 12.5, 12) * 1e-3).phi_m);
  EXPECT_GT(change, 0.0);
}

TEST(VoxelDistanceField, NormalIsUnitAndFiniteEverywhereIncludingMedialPoints) {
  // A sphere centred on a lattice point: at the centre every central difference cancels, the
  // blend is exactly 0 and the normal falls back to the box's nearest face.
  const LabelVolume volume(Index3(21, 21, 21), Vec3::Zero(), Vec3::Constant(1e-3));
  const Vec3 c = Vec3::Constant(10e-3);
  const auto field = VoxelDistanceField::FromMask(volume, SphereMask(volume, c, 6e-3));
  const FieldSample at_centre = field.Evaluate(c);
  EXPECT_TRUE(at_centre.normal_W.allFinite());
  EXPECT_NEAR(at_centre.normal_W.norm(), 1.0, 1e-12);
  EXPECT_LT(at_centre.phi_m, 0);
  // A non-finite query says so: φ = NaN, never a made-up distance.
  const FieldSample nan_query = field.Evaluate(Vec3(std::nan(""), 0.0, 0.0));
  EXPECT_TRUE(std::isnan(nan_query.phi_m));
  EXPECT_FALSE(nan_query.in_bounds);
  EXPECT_TRUE(std::isnan(field.Evaluate(Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0)).phi_m));
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> coord(-0.02, 0.04);
  for (int n = 0; n < 5000; ++n) {
    const FieldSample f = field.Evaluate(Vec3(coord(rng), coord(rng), coord(rng)));
    ASSERT_TRUE(std::isfinite(f.phi_m));
    ASSERT_NEAR(f.normal_W.norm(), 1.0, 1e-12);
  }
}

TEST(VoxelDistanceField, FromObjectMatchesFromMaskAndReportsItsGeometry) {
  const Vec3 s(1e-3, 0.5e-3, 2e-3);
  LabelVolume volume(Index3(20, 24, 12), Vec3(0.1, 0.2, 0.3), s);
  for (int k = 2; k <= 5; ++k)
    for (int j = 3; j <= 9; ++j)
      for (int i = 1; i <= 4; ++i) volume.set(Index3(i, j, k), 7);
  for (int k = 6; k <= 8; ++k)
    for (int j = 14; j <= 20; ++j)
      for (int i = 10; i <= 17; ++i) volume.set(Index3(i, j, k), 7);
  const ObjectMap objects = FindObjects(volume);
  ASSERT_EQ(objects.objects.size(), 2u);
  const int second = objects.object_of_voxel[volume.LinearIndex(Index3(12, 15, 7))];
  VoxelFieldConfig options;
  options.padding_m = 2.2e-3;
  const auto from_object = VoxelDistanceField::FromObject(volume, objects, second, options);
  std::vector<std::uint8_t> mask(volume.voxel_count());
  for (std::size_t v = 0; v < mask.size(); ++v) mask[v] = objects.object_of_voxel[v] == second;
  const auto from_mask = VoxelDistanceField::FromMask(volume, mask, options);

  // Geometry: the voxel box grown by ceil(padding/s_a) + 1 voxels per side.
  EXPECT_EQ(from_object.object_min_index(), Index3(10, 14, 6));
  EXPECT_EQ(from_object.object_max_index(), Index3(17, 20, 8));
  const Index3 pad(4, 6, 3);  // ceil(2.2/1) + 1, ceil(2.2/0.5) + 1, ceil(2.2/2) + 1
  EXPECT_EQ(from_object.sample_dims(), Index3(8, 7, 3) + 2 * pad);
  EXPECT_EQ(from_object.sample_origin_index(), Index3(10, 14, 6) - pad);
  // Memory: the band's samples, per 8³ brick of the box an int32 (its place) and a float (an
  // absent brick's least φ), the object.
  const Index3 bricks = (from_object.sample_dims() + Index3::Constant(7)) / 8;
  EXPECT_EQ(from_object.memory_bytes(),
            VoxelDistanceField::kBytesPerSample * from_object.band_sample_count() +
                (sizeof(std::int32_t) + sizeof(float)) * static_cast<std::size_t>(bricks.prod()) +
                sizeof(VoxelDistanceField));
  EXPECT_EQ(from_object.band_sample_count() % 512, 0u);
  EXPECT_EQ(from_object.spacing(), s);
  EXPECT_DOUBLE_EQ(from_object.padding_m(), 2.2e-3);
  const Vec3 lo_W = Vec3(0.1, 0.2, 0.3) + (Vec3(10, 14, 6) - Vec3::Constant(0.5)).cwiseProduct(s);
  const Vec3 hi_W = Vec3(0.1, 0.2, 0.3) + (Vec3(17, 20, 8) + Vec3::Constant(0.5)).cwiseProduct(s);
  EXPECT_LT((from_object.object_bounds_W().lo - lo_W).norm(), 1e-12);
  EXPECT_LT((from_object.object_bounds_W().hi - hi_W).norm(), 1e-12);

  std::mt19937 rng(17);
  std::uniform_real_distribution<double> coord(0.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    const Vec3 p = volume.IndexToWorld(Vec3(coord(rng) * 30 - 5, coord(rng) * 34 - 5, coord(rng) * 22 - 5));
    const FieldSample a = from_object.Evaluate(p), b = from_mask.Evaluate(p);
    ASSERT_EQ(a.phi_m, b.phi_m);
    ASSERT_EQ(a.normal_W, b.normal_W);
  }
}

std::string ThrowMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no throw>";
}

TEST(VoxelDistanceField, BuildRejectsBadInputWithAClearMessage) {
  LabelVolume volume(Index3(6, 6, 6), Vec3::Zero(), Vec3::Constant(1e-3));
  volume.set(Index3(2, 2, 2), 1);
  const ObjectMap objects = FindObjects(volume);
  std::vector<std::uint8_t> mask(volume.voxel_count(), 0);
  mask[volume.LinearIndex(Index3(2, 2, 2))] = 1;
  auto contains = [](const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; };
  EXPECT_TRUE(contains(ThrowMessage([&] { VoxelDistanceField::FromObject(volume, objects, 2); }), "object id 2"));
  EXPECT_TRUE(contains(ThrowMessage([&] { VoxelDistanceField::FromObject(volume, objects, 0); }), "object id 0"));
  EXPECT_TRUE(contains(ThrowMessage([&] { VoxelDistanceField::FromMask(volume, std::vector<std::uint8_t>(5, 1)); }),
                       "mask has 5 entries"));
  EXPECT_TRUE(contains(
      ThrowMessage([&] { VoxelDistanceField::FromMask(volume, std::vector<std::uint8_t>(volume.voxel_count(), 0)); }),
      "empty"));
  for (double bad : {-1e-3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    VoxelFieldConfig options;
    options.padding_m = bad;
    EXPECT_TRUE(contains(ThrowMessage([&] { VoxelDistanceField::FromMask(volume, mask, options); }), "padding_m"));
  }
  VoxelFieldConfig negative_passes;
  negative_passes.smoothing_passes = -1;
  EXPECT_TRUE(
      contains(ThrowMessage([&] { VoxelDistanceField::FromMask(volume, mask, negative_passes); }), "smoothing_passes"));
  Mat3 shear = Mat3::Identity();
  shear.col(2) = Vec3(0.0, 0.2, 1.0).normalized();  // gantry tilt: axes 1 and 2 not orthogonal
  const LabelVolume tilted(Index3(6, 6, 6), Vec3::Zero(), Vec3::Constant(1e-3), shear);
  EXPECT_TRUE(contains(ThrowMessage([&] { VoxelDistanceField::FromMask(tilted, mask); }), "not orthogonal"));
  EXPECT_TRUE(contains(ThrowMessage([&] { VoxelDistanceField::FromMask(volume, mask); }), "<no throw>"));
}

}  // namespace
}  // namespace hapnav::haptics

namespace hapnav::haptics {
namespace {

// A closed box mesh of half extents 2 mm: at its centre φ = −2 mm, and 1 mm outside a face
// φ = +1 mm, each within the voxel staircase's bound (half a voxel diagonal, √3/2 · h).
TEST(VoxelDistanceFieldFromClosedMesh, ReadsTheMeshsDistance) {
  const double h = 0.25e-3;
  const VoxelDistanceField f = VoxelDistanceField::FromClosedMesh(MakeBoxMesh(Vec3::Constant(2e-3)), h);
  const double tol = std::sqrt(3.0) / 2.0 * h;
  EXPECT_NEAR(f.Evaluate(Vec3::Zero()).phi_m, -2e-3, tol);
  EXPECT_NEAR(f.Evaluate(Vec3(3e-3, 0, 0)).phi_m, 1e-3, tol);
}

TEST(VoxelDistanceFieldFromClosedMesh, RefusesAnOpenMesh) {
  TriangleMesh open = MakeBoxMesh(Vec3::Constant(2e-3));
  open.triangles.pop_back();
  try {
    VoxelDistanceField::FromClosedMesh(open, 0.25e-3);
    FAIL() << "an open mesh was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapnav::haptics

namespace hapnav::haptics {
namespace {

// A ball of radius 4 mm voxelised on `spacing`, centred in a 24 mm box.
VoxelDistanceField BallField(const Vec3& spacing) {
  const Index3 dims = (Vec3::Constant(24e-3).cwiseQuotient(spacing)).cast<int>();
  LabelVolume v(dims, Vec3::Constant(-12e-3), spacing);
  std::vector<std::uint8_t> inside(v.voxel_count());
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i)
        inside[v.LinearIndex(Index3(i, j, k))] = v.IndexToWorld(Vec3(i, j, k)).norm() < 4e-3 ? 1 : 0;
  VoxelFieldConfig o;
  o.padding_m = 2e-3;
  return VoxelDistanceField::FromMask(v, inside, o);
}

// The bound is a true Lipschitz constant of the interpolated field: for random pairs of points
// inside the sample box, |φ(a) − φ(b)| ≤ L·|a − b|, up to float storage of φ (relative 6e-8 of
// |φ| ≤ 20 mm: 1e-9 m, allowed as 1e-8 m). Outside the box φ is a lower bound ≥ the padding,
// which needs no Lipschitz link to the inside: no force arises there.
TEST(VoxelDistanceFieldLipschitz, BoundsEveryDifferenceQuotient) {
  for (const Vec3& spacing : {Vec3(0.5e-3, 0.5e-3, 0.5e-3), Vec3(0.4e-3, 0.4e-3, 2e-3)}) {
    const VoxelDistanceField f = BallField(spacing);
    const double L = f.lipschitz_bound();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-8e-3, 8e-3), step(-1e-3, 1e-3);
    double steepest = 0.0;
    for (int n = 0; n < 20000; ++n) {
      const Vec3 a(u(rng), u(rng), u(rng));
      const Vec3 b = a + Vec3(step(rng), step(rng), step(rng));
      const FieldSample fa = f.Evaluate(a), fb = f.Evaluate(b);
      if (!fa.in_bounds || !fb.in_bounds) continue;
      const double q = std::abs(fa.phi_m - fb.phi_m);
      ASSERT_LE(q, L * (a - b).norm() + 1e-8) << "spacing " << spacing.transpose();
      steepest = std::max(steepest, q / (a - b).norm());
    }
    // Not vacuous: the field is nowhere flatter than a distance far from the ball, so pairs reach
    // at least 0.9 of slope 1 somewhere.
    EXPECT_GT(steepest, 0.9);
  }
}

// The samples are exact distances to one surface (the labelled cubes'), and a distance is
// 1-Lipschitz, so neighbouring samples differ by at most their spacing along every axis, coarse or
// fine; the min(exact, smoothed) of smoothing keeps that. The cell bound is then at most √3 on
// every lattice; it exceeds √2 where a cell has two steep axes (a staircase's corner cells).
TEST(VoxelDistanceFieldLipschitz, IsAtMostRootThreeOnAnAnisotropicLattice) {
  const double L = BallField(Vec3(0.4e-3, 0.4e-3, 2e-3)).lipschitz_bound();
  EXPECT_GT(L, std::sqrt(2.0) * 0.99);
  EXPECT_LE(L, std::sqrt(3.0) + 1e-6);
  // Isotropic: the steepest cell is a voxel corner, slope 1 along each axis: at most √3.
  EXPECT_LE(BallField(Vec3::Constant(0.5e-3)).lipschitz_bound(), std::sqrt(3.0) + 1e-6);
}

}  // namespace
}  // namespace hapnav::haptics
