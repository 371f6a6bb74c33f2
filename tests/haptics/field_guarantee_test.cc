// The field guarantee of docs/force-models.md, on label volumes with the properties real files
// have: coarse, fine and anisotropic spacings, negative and oblique direction matrices, a pose in
// the world, structures one voxel thick (plates and lines), random blobs, at every smoothing
// setting. Stated for every field built from a label volume (VoxelDistanceField):
//  (1) every labelled voxel centre reads φ ≤ −h_min/2 < 0;
//  (2) the zero level is on the voxel faces along the lattice: at the middle of every face
//      normal to a finest axis between a labelled voxel and an unlabelled 6-neighbour φ ≤ 0, so
//      the region never shrinks inside those faces (smoothing may only round it outward); across
//      a coarser axis a, φ there is at most (s_a − h_min)/4;
//  (2') everywhere else too — at convex edges and corners and at the ends of a structure thinner
//      than a coarse spacing — every point of the labelled voxels more than 0.1·h_min from
//      their boundary reads φ ≤ 0;
//  (3) a structure one voxel thick is felt there by max_normal with k·(δ + d) at contact depth d.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/tool_surface_distance.h"
#include "haptics/voxel_distance_field.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

struct Lattice {
  std::string name;
  Vec3 spacing_m;
  Mat3 direction = Mat3::Identity();
  Pose X_WV = Pose::Identity();
};

// An orthonormal direction with negative entries and det −1 (as a NIfTI with qfac −1 or an LPS
// volume stored RAS), rotated obliquely.
Mat3 OddDirection() {
  return Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix() * Vec3(-1, 1, -1).asDiagonal();
}

Pose SomePose() {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(-1.1, Vec3(0.3, 0.4, -0.8).normalized()).toRotationMatrix();
  X.translation() = Vec3(0.12, -0.05, 0.31);
  return X;
}

std::vector<Lattice> Lattices() {
  return {
      {"iso 0.1 mm", Vec3::Constant(0.1 * mm)},
      {"iso 0.25 mm oblique", Vec3::Constant(0.25 * mm), OddDirection(), SomePose()},
      {"iso 1 mm", Vec3::Constant(1 * mm), OddDirection()},
      {"iso 3 mm", Vec3::Constant(3 * mm)},
      {"0.5 x 0.5 x 3 mm", Vec3(0.5 * mm, 0.5 * mm, 3 * mm), Mat3::Identity(), SomePose()},
      {"0.78 x 0.78 x 6.5 mm oblique", Vec3(0.78 * mm, 0.78 * mm, 6.5 * mm), OddDirection()},
  };
}

struct Shape {
  std::string name;
  std::vector<std::uint8_t> mask;
};

// One-voxel plates normal to each axis, one-voxel lines along each axis, and a random blob, in a
// volume of `n`³ voxels.
std::vector<Shape> Shapes(int n, std::uint32_t seed) {
  const Index3 d = Index3::Constant(n);
  auto make = [&](auto inside) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(d.prod()));
    std::size_t v = 0;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i, ++v) mask[v] = inside(Index3(i, j, k)) ? 1 : 0;
    return mask;
  };
  const int c = n / 2;
  std::vector<Shape> shapes;
  for (int a = 0; a < 3; ++a) {
    shapes.push_back({"plate normal to axis " + std::to_string(a), make([&](const Index3& ijk) {
                        return ijk[a] == c && ijk[(a + 1) % 3] > 0 && ijk[(a + 1) % 3] < n - 1 &&
                               ijk[(a + 2) % 3] > 0 && ijk[(a + 2) % 3] < n - 1;
                      })});
    shapes.push_back({"line along axis " + std::to_string(a), make([&](const Index3& ijk) {
                        return ijk[(a + 1) % 3] == c && ijk[(a + 2) % 3] == c && ijk[a] > 0 && ijk[a] < n - 1;
                      })});
  }
  // Convex edges and corners everywhere: one voxel alone, and a staircase (an oblique wall as
  // voxels), its treads one voxel deep.
  shapes.push_back({"single voxel", make([&](const Index3& ijk) { return ijk == Index3::Constant(c); })});
  shapes.push_back({"staircase", make([&](const Index3& ijk) {
                      return ijk.x() > 0 && ijk.x() < n - 1 && ijk.y() > 0 && ijk.z() > 0 && ijk.z() < n - 1 &&
                             ijk.y() <= ijk.x() / 2 + 1;
                    })});
  std::mt19937 rng(seed);
  std::bernoulli_distribution on(0.35);
  shapes.push_back({"random blob", make([&](const Index3& ijk) {
                      return (ijk.array() >= c - 2).all() && (ijk.array() <= c + 2).all() && on(rng);
                    })});
  return shapes;
}

std::size_t Linear(const Index3& d, const Index3& ijk) {
  return static_cast<std::size_t>(ijk.x()) +
         static_cast<std::size_t>(d.x()) *
             (static_cast<std::size_t>(ijk.y()) + static_cast<std::size_t>(d.y()) * ijk.z());
}

// Every lattice × shape × smoothing setting of the guarantee: check(lattice, volume, shape, field)
// on the field of each (n³ voxels, padding 2.5 mm).
template <typename Check>
void ForEachGuaranteeField(int n, Check check) {
  for (const Lattice& lattice : Lattices()) {
    const LabelVolume volume(Index3::Constant(n), Vec3(0.01, -0.02, 0.005), lattice.spacing_m, lattice.direction,
                             lattice.X_WV);
    for (const Shape& shape : Shapes(n, 11)) {
      for (int passes : {0, 1, 3}) {
        SCOPED_TRACE(lattice.name + ", " + shape.name + ", smoothing " + std::to_string(passes));
        VoxelFieldConfig options;
        options.padding_m = 2.5 * mm;
        options.smoothing_passes = passes;
        check(lattice, volume, shape, VoxelDistanceField::FromMask(volume, shape.mask, options));
      }
    }
  }
}

TEST(FieldGuarantee, LabelledCentresAreInsideAndTheZeroLevelIsNeverInsideTheirFaces) {
  constexpr int n = 9;
  int faces_checked = 0;
  ForEachGuaranteeField(
      n, [&](const Lattice& lattice, const LabelVolume& volume, const Shape& shape, const VoxelDistanceField& field) {
        const double h_min = lattice.spacing_m.minCoeff();
        // Float storage of φ (|φ| ≤ a few spacings) and the world ↔ index round trip (1e-15 m at
        // metres): 1e-6 of the largest spacing covers both.
        const double tol = 1e-6 * lattice.spacing_m.maxCoeff();
        const Index3 d = volume.dims();
        for (int k = 0; k < n; ++k)
          for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
              const Index3 ijk(i, j, k);
              if (shape.mask[Linear(d, ijk)] == 0) continue;
              const Vec3 centre = ijk.cast<double>();
              // (1): the exact depth of a centre is at least half the finest spacing; smoothing
              // keeps the lower value, so it holds at every setting.
              ASSERT_LE(field.Phi(volume.IndexToWorld(centre)), -0.5 * h_min + tol) << ijk.transpose();
              for (int a = 0; a < 3; ++a)
                for (int side : {-1, 1}) {
                  Index3 next = ijk;
                  next[a] += side;
                  const bool outside =
                      (next.array() < 0).any() || (next.array() >= n).any() || shape.mask[Linear(d, next)] == 0;
                  if (!outside) continue;
                  Vec3 face = centre;
                  face[a] += 0.5 * side;
                  // (2): the outside centre reads at most s_a/2 (its neighbour's cube is that
                  // far) and the inside one at most −h_min/2, so the face between them reads at
                  // most (s_a − h_min)/4: 0 on the finest axes — the zero level on the face — and
                  // on a coarse axis at the end of a structure thinner than s_a the zero level is
                  // at most (s_a − h_min)/2 inside the face (it is on the face wherever the
                  // labelled voxel is s_a/2 deep in every other direction).
                  const double bound = 0.25 * (lattice.spacing_m[a] - h_min);
                  ASSERT_LE(field.Phi(volume.IndexToWorld(face)), bound + tol) << ijk.transpose() << " axis " << a;
                  ++faces_checked;
                }
            }
      });
  EXPECT_GT(faces_checked, 10000);  // the sweep reached the faces of every shape
}

// Whether the labelled voxel `ijk` is within `depth_m` of the labelled voxels' boundary at index
// point x (inside its cube): a cube that is not labelled (or the outside of the volume) closer
// than depth_m < h_min/2 can only be one of the 26 neighbours.
bool NearTheBoundary(const std::vector<std::uint8_t>& mask, const Index3& d, const Vec3& spacing_m, const Index3& ijk,
                     const Vec3& x, double depth_m) {
  for (int c = 0; c < 27; ++c) {
    const Index3 q = ijk + Index3(c % 3 - 1, (c / 3) % 3 - 1, c / 9 - 1);
    const bool outside = (q.array() < 0).any() || (q.array() >= d.array()).any() || mask[Linear(d, q)] == 0;
    if (!outside) continue;
    double gap2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double gap = spacing_m[a] * std::max(0.0, std::abs(x[a] - q[a]) - 0.5);
      gap2 += gap * gap;
    }
    if (gap2 < depth_m * depth_m) return true;
  }
  return false;
}

// (2'). The points tried in each labelled voxel: the 27 with per-axis offsets {0, ±(½ − 0.1·h_min/s_a)}
// (the voxel's centre, and its face centres, edges and corners pulled 0.1·h_min inward along
// each axis — where the trilinear interpolant of one sample per voxel rounds a convex edge or
// corner inward, or lags at a coarse axis' end) and 8 random ones; each is checked where its
// Euclidean depth is at least 0.1·h_min.
TEST(FieldGuarantee, EveryPointDeeperThanATenthOfTheFinestSpacingReadsInside) {
  constexpr int n = 9;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  int points_checked = 0, at_edges_checked = 0;
  ForEachGuaranteeField(
      n, [&](const Lattice& lattice, const LabelVolume& volume, const Shape& shape, const VoxelDistanceField& field) {
        const double depth = 0.1 * lattice.spacing_m.minCoeff();
        // The world ↔ index round trip moves a point by ~1e-15 m, which changes φ by at most
        // the Lipschitz bound times that: 1e-12 of the largest spacing covers it. The field keeps
        // a margin of its fixed-point step, so no rounding needs to be allowed for.
        const double tol = 1e-12 * lattice.spacing_m.maxCoeff();
        const Index3 d = volume.dims();
        for (int v = 0; v < n * n * n; ++v) {
          const Index3 ijk(v % n, (v / n) % n, v / (n * n));
          if (shape.mask[Linear(d, ijk)] == 0) continue;
          for (int p = 0; p < 27 + 8; ++p) {
            Vec3 x = ijk.cast<double>();
            int pulled = 0;
            for (int a = 0; a < 3; ++a) {
              if (p < 27) {
                const int side = (a == 0 ? p % 3 : a == 1 ? (p / 3) % 3 : p / 9) - 1;
                x[a] += side * (0.5 - (1 + 1e-9) * depth / lattice.spacing_m[a]);
                pulled += side != 0;
              } else {
                x[a] += unit(rng);
              }
            }
            if (NearTheBoundary(shape.mask, d, lattice.spacing_m, ijk, x, depth)) continue;
            ASSERT_LE(field.Phi(volume.IndexToWorld(x)), tol) << "voxel " << ijk.transpose() << " at " << x.transpose();
            ++points_checked;
            at_edges_checked += pulled >= 2;
          }
        }
      });
  EXPECT_GT(points_checked, 100000);   // every shape's voxels were tried
  EXPECT_GT(at_edges_checked, 20000);  // and their edges and corners
}

// A plate one voxel thick, normal to the lattice's third index axis, 14 voxels across: the tool
// comes head-on along the plate's world normal with its tip d into the plate. The satellite
// below the tip has its root in the plate at depth d: its reading is d + δ (ForceModel's
// thin-structure rule, root inside), and max_normal's magnitude is the largest satellite force,
// so |F| = k·(δ + d) up to the field's error at the root: on one plate face the field is linear
// between the face (0) and the plate's centre (−s/2), so it is exact there. The plate is at least
// 14 voxels across: its middle is 7 voxels from the rim, beyond the reach of the zero-level hold's
// offset at the rim's convex edges (kHoldOffsetPasses dilations and as many smoothing passes, 4
// voxels), so its samples there are the exact ones; 10 % is the guarantee's stated tolerance and
// holds with room.
TEST(FieldGuarantee, APlateOneVoxelThickIsFeltWithTheAuraPlusTheContactDepth) {
  HapticsConfig config;  // the paper's: cube26 on a 2 mm aura, k = 350 N/m, margin 0
  const double k = 350.0, aura = config.layout.aura_m;
  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
  const ToolSurfaceDistance tool_distance(config.tool);
  for (const Lattice& lattice :
       {Lattice{"0.25 mm", Vec3::Constant(0.25 * mm)}, Lattice{"1 mm", Vec3::Constant(1 * mm), OddDirection()},
        Lattice{"2 mm", Vec3::Constant(2 * mm), Mat3::Identity(), SomePose()},
        Lattice{"0.5 x 0.5 x 3 mm", Vec3(0.5 * mm, 0.5 * mm, 3 * mm), OddDirection(), SomePose()}}) {
    const int across = std::max(14, static_cast<int>(std::ceil(14 * mm / lattice.spacing_m.x())));
    const Index3 dims(across, across, 3);
    const LabelVolume volume(dims, Vec3::Zero(), lattice.spacing_m, lattice.direction, lattice.X_WV);
    std::vector<std::uint8_t> mask(volume.voxel_count(), 0);
    for (int j = 0; j < across; ++j)
      for (int i = 0; i < across; ++i) mask[Linear(dims, Index3(i, j, 1))] = 1;
    for (int passes : {0, 1}) {
      VoxelFieldConfig options;
      options.padding_m = 3 * mm;
      options.smoothing_passes = passes;
      const VoxelDistanceField plate = VoxelDistanceField::FromMask(volume, mask, options);
      // The plate's top face, its outward normal in the world, and the world point above its middle.
      const Vec3 centre_W = volume.IndexToWorld(Vec3(0.5 * (across - 1), 0.5 * (across - 1), 1.0));
      const Vec3 up_W = (volume.IndexToWorld(Vec3(0, 0, 2)) - volume.IndexToWorld(Vec3(0, 0, 1))).normalized();
      const double half = 0.5 * lattice.spacing_m.z();
      for (double d : {0.1 * mm, 0.5 * mm}) {
        if (d > 0.8 * half) continue;  // stay in the plate's top half (the contact is at its face)
        SCOPED_TRACE(lattice.name + ", smoothing " + std::to_string(passes) + ", d " + std::to_string(d / mm));
        // Tool axis +z of T along the plate normal: the body above the tip.
        Pose X_WT = Pose::Identity();
        X_WT.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), up_W).toRotationMatrix();
        X_WT.translation() = centre_W + (half - d) * up_W;
        const double depth = -tool_distance(X_WT, plate);
        EXPECT_NEAR(depth, d, 1e-6 * mm);  // the tip disc lies flat at depth d
        const ForceResult r = model.Evaluate(X_WT, plate);
        ASSERT_FALSE(r.fault);
        const double want = k * (aura + depth);
        EXPECT_NEAR(r.force_W.norm(), want, 0.1 * want);
        EXPECT_GT(r.force_W.normalized().dot(up_W), std::cos(5.0 * M_PI / 180.0));  // pushes the tool out
      }
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics
