#include "haptics/voxelize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hapnav::haptics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kH = 0.25e-3;  // voxel size used throughout (m)

// The labelled point of a voxel is its centre moved by the documented ray offset, < 2.3e-7 voxel;
// in metres ≤ 2.3e-7 × the largest spacing (orthonormal directions). 1e-6 voxel covers it.
double Slack(const LabelVolume& volume) { return 1e-6 * volume.spacing().maxCoeff(); }

double BallVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

Vec3 Centre(const LabelVolume& volume, int i, int j, int k) { return volume.IndexToWorld(Vec3(i, j, k)); }

std::size_t CountLabel(const LabelVolume& volume, Label label) {
  std::size_t n = 0;
  for (Label l : volume.labels()) n += l == label ? 1 : 0;
  return n;
}

// Exact inside test of a closed convex mesh: +1 inside (behind every face plane by > slack),
// −1 outside (in front of some plane by > slack), 0 too close to call.
struct ConvexPolyhedron {
  explicit ConvexPolyhedron(const TriangleMesh& mesh) {
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Vec3& a = mesh.vertices[t[0]];
      const Vec3 n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
      planes.emplace_back(n, n.dot(a));
    }
  }
  int Side(const Vec3& p, double slack) const {
    double worst = -std::numeric_limits<double>::infinity();
    for (const auto& [n, offset] : planes) worst = std::max(worst, n.dot(p) - offset);
    return worst < -slack ? 1 : (worst > slack ? -1 : 0);
  }
  std::vector<std::pair<Vec3, double>> planes;
};

int ConvexSide(const TriangleMesh& mesh, const Vec3& p, double slack) { return ConvexPolyhedron(mesh).Side(p, slack); }

// Every voxel whose centre is clearly inside / outside the convex mesh is labelled / not.
// Returns the number of voxels checked (all but those within Slack of a face plane) and, if
// asked, how many of them are inside.
std::size_t ExpectMatchesConvexMesh(const LabelVolume& volume, const TriangleMesh& mesh_W, Label label,
                                    std::size_t* inside_count = nullptr) {
  const double slack = Slack(volume);
  const ConvexPolyhedron polyhedron(mesh_W);
  std::size_t checked = 0, inside = 0, wrong = 0;
  const Index3 d = volume.dims();
  for (int k = 0; k < d.z(); ++k) {
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i) {
        const int side = polyhedron.Side(Centre(volume, i, j, k), slack);
        if (side == 0) continue;
        ++checked;
        inside += side > 0 ? 1 : 0;
        const bool labelled = volume.at(Index3(i, j, k)) == label;
        if (labelled != (side > 0)) {
          if (++wrong <= 5) ADD_FAILURE() << "voxel (" << i << ", " << j << ", " << k << ") side " << side;
        }
      }
    }
  }
  EXPECT_EQ(wrong, 0u);
  if (inside_count) *inside_count = inside;
  return checked;
}

double InscribedRadius(const TriangleMesh& mesh) {
  double r = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    r = std::min(r, (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized().dot(a));
  }
  return r;
}

TEST(VoxelizeTest, VolumeCoversThePaddedBoundsAxisAligned) {
  const TriangleMesh mesh =
      TransformMesh(MakeBoxMesh(Vec3(1e-3, 2e-3, 0.7e-3)), Pose(Eigen::Translation3d(0.1, 0, -0.05)));
  const VoxelizeConfig options{kH, 1e-3, 4};
  const VoxelizeResult result = VoxelizeMesh(mesh, options);
  const LabelVolume& v = result.volume;
  EXPECT_EQ(v.spacing(), Vec3::Constant(kH));
  EXPECT_TRUE(v.direction().isIdentity(0.0));
  EXPECT_TRUE(v.X_WV().matrix().isIdentity(0.0));
  const Box3 b = MeshBounds(mesh);
  const Vec3 first = v.IndexToWorld(Vec3::Zero());
  const Vec3 last = v.IndexToWorld((v.dims() - Index3::Ones()).cast<double>());
  // Rounding of the origin is ~ε·0.1 m ≈ 2e-17 m; allow 1e-15 m.
  EXPECT_TRUE((first.array() <= b.lo.array() - 1e-3 + 1e-15).all()) << first.transpose();
  EXPECT_TRUE((last.array() >= b.hi.array() + 1e-3 - 1e-15).all()) << last.transpose();
  // Minimal: one voxel fewer per axis would not cover the padded extent.
  const Vec3 extent = b.hi - b.lo + Vec3::Constant(2e-3);
  EXPECT_TRUE(((v.dims() - Index3::Constant(2)).cast<double>().array() * kH < extent.array()).all());
  EXPECT_TRUE(result.topology.watertight());
}

TEST(VoxelizeTest, SphereVolumeWithinTheVoxelShellBound) {
  const double r = 3e-3;
  const TriangleMesh sphere = MakeUvSphereMesh(r, 64, 32);
  const VoxelizeResult result = VoxelizeMesh(sphere, {kH, 1e-3, 1});
  ASSERT_TRUE(result.topology.watertight());
  // Each voxel lies within d = √3/2·h (half diagonal) of its centre. The mesh is inscribed: it
  // contains the ball of r_in (nearest face plane, r − r_in = chord error) and lies in the ball of
  // r. So the labelled voxels contain the ball of r_in − d and lie in the ball of r + d:
  //   V(r_in − d) ≤ N·h³ ≤ V(r + d),  to first order 4/3πr³ ∓ (area × d) ∓ area × chord error.
  const double d = std::sqrt(3.0) / 2.0 * kH;
  const double r_in = InscribedRadius(sphere);
  const double slack = Slack(result.volume);
  const double labelled = static_cast<double>(CountLabel(result.volume, 1)) * kH * kH * kH;
  EXPECT_GE(labelled, BallVolume(r_in - d - slack));
  EXPECT_LE(labelled, BallVolume(r + d + slack));
}

TEST(VoxelizeTest, SphereCentresAreInsideUpToTheChordError) {
  const double r = 3e-3;
  const TriangleMesh sphere = MakeUvSphereMesh(r, 64, 32);
  const VoxelizeResult result = VoxelizeMesh(sphere, {kH, 1e-3, 2});
  const LabelVolume& v = result.volume;
  const double r_in = InscribedRadius(sphere);  // chord error r − r_in
  const double slack = Slack(v);
  const Index3 dims = v.dims();
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        const double rho = Centre(v, i, j, k).norm();
        const Label l = v.at(Index3(i, j, k));
        if (l == 2) {
          EXPECT_LE(rho, r + slack) << i << " " << j << " " << k;
        }
        if (rho < r_in - slack) {
          EXPECT_EQ(l, 2) << i << " " << j << " " << k;
        }
        EXPECT_TRUE(l == 0 || l == 2);
      }
    }
  }
  // And exactly the voxels inside the polyhedron itself.
  EXPECT_GT(ExpectMatchesConvexMesh(v, sphere, 2), v.voxel_count() * 9 / 10);
}

TEST(VoxelizeTest, BoxWithFacesBetweenCentresIsExact) {
  const Vec3 a(1.1e-3, 0.6e-3, 0.85e-3);
  const TriangleMesh box = TransformMesh(MakeBoxMesh(a), Pose(Eigen::Translation3d(0.3e-3, -0.2e-3, 0.45e-3)));
  const VoxelizeResult result = VoxelizeMesh(box, {kH, 0.5e-3, 3});
  // The grid is centred on the bounds with n − 1 = ceil((2a + 2·padding)/h) = 13, 9, 11 steps:
  // odd, so centres sit at half-integer multiples of h from the box centre and every face at
  // a = 4.4h, 2.4h, 3.4h lies 0.1h from the nearest centre. Inside per axis: |m·h| < a with m
  // half-integer, i.e. 2·floor(a/h + 1/2) = 8, 4, 6 centres.
  EXPECT_EQ(result.volume.dims(), Index3(14, 10, 12));
  EXPECT_EQ(CountLabel(result.volume, 3), 8u * 4u * 6u);
  std::size_t inside = 0;
  EXPECT_EQ(ExpectMatchesConvexMesh(result.volume, box, 3, &inside), result.volume.voxel_count());
  EXPECT_EQ(inside, 8u * 4u * 6u);
}

TEST(VoxelizeTest, VerticesAndEdgesExactlyOnColumnRays) {
  // Box corners on integer (i, j) index points: every vertical edge and the ±z face diagonals
  // (slope 1) pass exactly through column rays (up to ~1e-16 rounding, far below the 1.4e-7
  // offset). The offset decides: columns with x_lo < i + ε_i < x_hi, i.e. i ∈ [x_lo, x_hi − 1],
  // likewise j. The z faces sit half-way between centres (a centre exactly on a face would be
  // decided by rounding), at k = 0.5 and 5.5: centres k = 1..5.
  LabelVolume volume(Index3(10, 10, 8), Vec3::Zero(), Vec3::Constant(kH));
  const Vec3 lo(2.0, 2.0, 0.5), hi(8.0, 8.0, 5.5);
  const Vec3 centre = 0.5 * kH * (lo + hi);
  const Vec3 half = 0.5 * kH * (hi - lo);
  const MeshTopology topology =
      VoxelizeMeshInto(TransformMesh(MakeBoxMesh(half), Pose(Eigen::Translation3d(centre))), 6, &volume);
  EXPECT_TRUE(topology.watertight());
  for (int k = 0; k < 8; ++k) {
    for (int j = 0; j < 10; ++j) {
      for (int i = 0; i < 10; ++i) {
        const bool inside = i >= 2 && i < 8 && j >= 2 && j < 8 && k >= 1 && k <= 5;
        EXPECT_EQ(volume.at(Index3(i, j, k)), inside ? 6 : 0) << i << " " << j << " " << k;
      }
    }
  }
  EXPECT_EQ(CountLabel(volume, 6), 6u * 6u * 5u);
}

TEST(VoxelizeTest, RaysExactlyThroughVerticesAndEdgesAreDecidedConsistently) {
  // Cancel the documented ray offset exactly so that column rays pass *exactly* through box
  // vertices, edges and face diagonals: with h = 2⁻¹² m the world → index map is an exact
  // scaling, and fl(fl(n + ε) − ε) = n for n ∈ {2, 8} (checked below). Every such hit has an
  // edge function of exactly 0, so the simulation-of-simplicity rule alone decides: the ray acts
  // as if moved by (+δ, +δ²), giving columns i, j ∈ [2, 7].
  const double h = std::ldexp(1.0, -12);
  const double eps_i = 1e-7 * std::sqrt(2.0), eps_j = 1e-7 * std::sqrt(3.0);
  for (const double n : {2.0, 8.0}) {
    ASSERT_EQ((n + eps_i) - eps_i, n);
    ASSERT_EQ((n + eps_j) - eps_j, n);
  }
  TriangleMesh box = MakeBoxMesh(Vec3::Ones());
  for (Vec3& p : box.vertices) {
    p = h * Vec3(p.x() < 0 ? 2.0 + eps_i : 8.0 + eps_i, p.y() < 0 ? 2.0 + eps_j : 8.0 + eps_j, p.z() < 0 ? 0.5 : 5.5);
  }
  LabelVolume volume(Index3(10, 10, 8), Vec3::Zero(), Vec3::Constant(h));
  EXPECT_TRUE(VoxelizeMeshInto(box, 4, &volume).watertight());
  for (int k = 0; k < 8; ++k) {
    for (int j = 0; j < 10; ++j) {
      for (int i = 0; i < 10; ++i) {
        const bool inside = i >= 2 && i < 8 && j >= 2 && j < 8 && k >= 1 && k <= 5;
        EXPECT_EQ(volume.at(Index3(i, j, k)), inside ? 4 : 0) << i << " " << j << " " << k;
      }
    }
  }
}

TEST(VoxelizeTest, IntoARotatedReflectedVolumeMatchesTheAnalyticInsideTest) {
  // Direction: a rotation times a reflection (det −1, negative entries), anisotropic spacing, a
  // volume pose off the origin, and a grid that clips the shapes.
  const Mat3 direction =
      Eigen::AngleAxisd(0.6, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix() * Vec3(1.0, -1.0, 1.0).asDiagonal();
  ASSERT_LT(direction.minCoeff(), 0.0);
  Pose X_WV = Pose::Identity();
  X_WV.linear() = Eigen::AngleAxisd(-0.9, Vec3(0.2, 1.0, 0.3).normalized()).toRotationMatrix();
  X_WV.translation() = Vec3(0.02, -0.01, 0.03);
  const Vec3 spacing(0.2e-3, 0.25e-3, 0.3e-3);
  const Index3 dims(24, 20, 14);
  const Vec3 p_W_mid(0.0105, 0.002, -0.004);
  const Vec3 origin = X_WV.inverse() * p_W_mid - direction * spacing.asDiagonal() * (0.5 * dims.cast<double>());
  LabelVolume volume(dims, origin, spacing, direction, X_WV);

  Pose X_WS = Pose::Identity();
  X_WS.translation() = p_W_mid + Vec3(0.5e-3, 0.0, 0.0);
  const TriangleMesh sphere_W = TransformMesh(MakeUvSphereMesh(2.5e-3, 40, 20), X_WS);
  ASSERT_EQ(ConvexSide(sphere_W, Centre(volume, 0, 0, 0), 0.0), -1);
  volume.set(Index3(0, 0, 0), 7);  // outside: must survive
  const Index3 inner = (0.5 * dims.cast<double>()).cast<int>();
  ASSERT_EQ(ConvexSide(sphere_W, Centre(volume, inner.x(), inner.y(), inner.z()), 0.0), 1);
  volume.set(inner, 9);  // inside: overwritten
  EXPECT_TRUE(VoxelizeMeshInto(sphere_W, 1, &volume).watertight());
  EXPECT_EQ(volume.at(Index3(0, 0, 0)), 7);
  EXPECT_EQ(volume.at(inner), 1);
  volume.set(Index3(0, 0, 0), 0);
  std::size_t inside = 0;
  EXPECT_GT(ExpectMatchesConvexMesh(volume, sphere_W, 1, &inside), volume.voxel_count() * 9 / 10);
  EXPECT_GT(inside, 1000u);
  EXPECT_LT(inside, volume.voxel_count());

  // A rotated box in the same volume.
  LabelVolume box_volume(dims, origin, spacing, direction, X_WV);
  Pose X_WB = Pose::Identity();
  X_WB.linear() = Eigen::AngleAxisd(1.2, Vec3(-0.4, 0.7, 1.0).normalized()).toRotationMatrix();
  X_WB.translation() = p_W_mid;
  const TriangleMesh box_W = TransformMesh(MakeBoxMesh(Vec3(2.2e-3, 1.3e-3, 0.9e-3)), X_WB);
  VoxelizeMeshInto(box_W, 5, &box_volume);
  EXPECT_GT(ExpectMatchesConvexMesh(box_volume, box_W, 5, &inside), volume.voxel_count() * 9 / 10);
  EXPECT_GT(inside, 500u);
}

TEST(VoxelizeTest, UnweldedSoupGivesTheSameLabelsAndIsReported) {
  const TriangleMesh sphere = MakeUvSphereMesh(2e-3, 24, 12);
  TriangleMesh soup;
  for (const Eigen::Vector3i& t : sphere.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int c = 0; c < 3; ++c) soup.vertices.push_back(sphere.vertices[t[c]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  const VoxelizeResult welded = VoxelizeMesh(sphere, {kH, 0.5e-3, 1});
  const VoxelizeResult unwelded = VoxelizeMesh(soup, {kH, 0.5e-3, 1});
  EXPECT_EQ(unwelded.topology.boundary_edges, 3 * soup.triangles.size());
  EXPECT_FALSE(unwelded.topology.watertight());
  ASSERT_EQ(unwelded.volume.dims(), welded.volume.dims());
  EXPECT_EQ(unwelded.volume.labels(), welded.volume.labels());
}

TEST(VoxelizeTest, OpenMeshIsReportedAndStillVoxelised) {
  TriangleMesh box = MakeBoxMesh(Vec3::Constant(1e-3));
  box.triangles.pop_back();
  // n − 1 = ceil((2 + 1.1) mm / h) = 13 (odd): centres at half-integer steps, 8 inside per axis.
  const VoxelizeResult result = VoxelizeMesh(box, {kH, 0.55e-3, 1});
  EXPECT_EQ(result.topology.boundary_edges, 3u);
  EXPECT_FALSE(result.topology.watertight());
  // Columns through the missing triangle see one crossing and stay empty; the others are full.
  EXPECT_GT(CountLabel(result.volume, 1), 0u);
  EXPECT_LT(CountLabel(result.volume, 1), 8u * 8u * 8u);
}

TEST(VoxelizeTest, BadOptionsThrow) {
  const TriangleMesh box = MakeBoxMesh(Vec3::Constant(5e-3));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(VoxelizeMesh(box, {0.0, 1e-3, 1}), std::invalid_argument);
  EXPECT_THROW(VoxelizeMesh(box, {-1e-3, 1e-3, 1}), std::invalid_argument);
  EXPECT_THROW(VoxelizeMesh(box, {nan, 1e-3, 1}), std::invalid_argument);
  EXPECT_THROW(VoxelizeMesh(box, {inf, 1e-3, 1}), std::invalid_argument);
  EXPECT_THROW(VoxelizeMesh(box, {kH, -1e-3, 1}), std::invalid_argument);
  EXPECT_THROW(VoxelizeMesh(box, {kH, nan, 1}), std::invalid_argument);
  EXPECT_THROW(VoxelizeMesh(box, {kH, 1e-3, 0}), std::invalid_argument);
  EXPECT_THROW(VoxelizeMesh(TriangleMesh{}, {}), std::invalid_argument);
  TriangleMesh bad_index = box;
  bad_index.triangles[0][2] = 99;
  EXPECT_THROW(VoxelizeMesh(bad_index, {}), std::invalid_argument);
  // 10 mm + 2 mm padding at 19 µm: ceil(631.6) + 1 = 633 centres per axis, 633³ > 512³.
  try {
    VoxelizeMesh(box, {19e-6, 1e-3, 1});
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("VoxelizeMesh"), std::string::npos) << what;
    EXPECT_NE(what.find("633 x 633 x 633"), std::string::npos) << what;
  }
  LabelVolume volume(Index3(4, 4, 4), Vec3::Zero(), Vec3::Constant(kH));
  EXPECT_THROW(VoxelizeMeshInto(box, 1, nullptr), std::invalid_argument);
  EXPECT_THROW(VoxelizeMeshInto(box, 0, &volume), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::haptics
