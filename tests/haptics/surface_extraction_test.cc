#include "haptics/surface_extraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace hapnav::haptics {
namespace {

double BallVolume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Voxels whose centre satisfies `inside(p_index)`, as a mask in storage order.
template <typename F>
std::vector<std::uint8_t> MaskOf(const LabelVolume& volume, F inside) {
  std::vector<std::uint8_t> mask(volume.voxel_count(), 0);
  const Index3& d = volume.dims();
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i)
        if (inside(Vec3(i, j, k))) mask[volume.LinearIndex(Index3(i, j, k))] = 1;
  return mask;
}

std::size_t Count(const std::vector<std::uint8_t>& mask) {
  std::size_t n = 0;
  for (std::uint8_t m : mask) n += m != 0 ? 1 : 0;
  return n;
}

TEST(SurfaceExtraction, VoxelisedSphereIsClosedOutwardAndHalfWay) {
  const double h = 1e-3;
  const double r = 12.3 * h;
  const Vec3 c_W(15.37 * h, 15.11 * h, 14.83 * h);
  const LabelVolume volume(Index3(31, 31, 30), Vec3::Zero(), Vec3::Constant(h));
  const auto mask = MaskOf(volume, [&](const Vec3& ijk) { return (volume.IndexToWorld(ijk) - c_W).norm() < r; });
  const TriangleMesh mesh = ExtractSurface(volume, mask);

  const MeshTopology topology = AnalyzeTopology(mesh);
  EXPECT_TRUE(topology.watertight());
  EXPECT_EQ(topology.degenerate_triangles, 0u);
  EXPECT_EQ(WeldVertices(mesh, 1e-3 * h).vertices.size(), mesh.vertices.size());  // already welded

  // Every vertex is the midpoint of an edge (length ≤ √3 h, the cube diagonal) joining a centre
  // inside the sphere to one outside, so it lies within δ = √3 h / 2 of the sphere.
  const double delta = std::sqrt(3.0) / 2.0 * h;
  for (const Vec3& v : mesh.vertices) EXPECT_NEAR((v - c_W).norm(), r, delta + 1e-12);

  // Triangle points are convex combinations of vertices with edges ≤ √3 h, so
  // |p|² ≥ (r − δ)² − (√3 h)²/3: the surface, and so the enclosed region, lies between the balls
  // of radius r_min = √((r − δ)² − h²) and r + δ. The voxel cubes (half-diagonal δ) lie between
  // r − δ ≥ r_min and r + δ too, so both volumes lie in [V(r_min), V(r + δ)].
  const double r_min = std::sqrt((r - delta) * (r - delta) - h * h);
  const double voxel_volume = static_cast<double>(Count(mask)) * h * h * h;
  const double enclosed = SignedVolume(mesh);
  EXPECT_GT(enclosed, 0.0);
  EXPECT_NEAR(enclosed, voxel_volume, BallVolume(r + delta) - BallVolume(r_min));
  EXPECT_GE(enclosed, BallVolume(r_min));
  EXPECT_LE(enclosed, BallVolume(r + delta));
}

// The surface is built in index space and mapped by IndexToWorld, so any volume layout gives
// the identity layout's surface mapped by the affine map; winding follows a reflection.
void ExpectSameSurfaceUnderLayout(const Mat3& direction) {
  const Index3 dims(7, 6, 5);
  const LabelVolume plain(dims, Vec3::Zero(), Vec3::Ones());
  Pose X_WV = Pose::Identity();
  X_WV.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  X_WV.translation() = Vec3(0.1, -0.2, 0.3);
  const LabelVolume placed(dims, Vec3(0.01, 0.02, -0.03), Vec3(1e-3, 2e-3, 0.5e-3), direction, X_WV);
  // An L-shaped block plus a corner-touching voxel: no symmetry to hide a wrong map.
  const auto mask = MaskOf(plain, [](const Vec3& p) {
    return (p.x() >= 1 && p.x() <= 4 && p.y() >= 1 && p.y() <= 2 && p.z() >= 1 && p.z() <= 3) ||
           (p.x() == 1 && p.y() >= 3 && p.y() <= 4 && p.z() >= 1 && p.z() <= 2) || (p == Vec3(5, 3, 4));
  });
  const TriangleMesh a = ExtractSurface(plain, mask);
  const TriangleMesh b = ExtractSurface(placed, mask);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_TRUE(AnalyzeTopology(a).watertight());
  EXPECT_TRUE(AnalyzeTopology(b).watertight());
  // Coordinates ≲ 0.4 m through a few products: rounding ~1e-16 × 0.4 × small count ≪ 1e-12 m.
  for (std::size_t v = 0; v < a.vertices.size(); ++v) {
    EXPECT_LT((b.vertices[v] - placed.IndexToWorld(a.vertices[v])).norm(), 1e-12) << v;
  }
  const double det = std::abs(direction.determinant()) * 1e-3 * 2e-3 * 0.5e-3;
  EXPECT_GT(SignedVolume(a), 0.0);
  EXPECT_GT(SignedVolume(b), 0.0);
  // Volumes scale by |det| of the index → world map; relative rounding of a sum of ~10² terms.
  EXPECT_NEAR(SignedVolume(b), SignedVolume(a) * det, 1e-12 * SignedVolume(a) * det);
}

TEST(SurfaceExtraction, ReflectedDirectionKeepsNormalsOutward) {
  const Mat3 rotation = Eigen::AngleAxisd(0.4, Vec3(0.3, -1, 0.2).normalized()).toRotationMatrix();
  ExpectSameSurfaceUnderLayout(rotation * Vec3(-1, 1, 1).asDiagonal());  // det −1 (LPS-like flip)
}

TEST(SurfaceExtraction, NegativeEntriesWithoutReflection) {
  ExpectSameSurfaceUnderLayout(Vec3(-1, -1, 1).asDiagonal());  // a half turn about k: det +1
}

TEST(SurfaceExtraction, SingleVoxelGivesClosedHalfVolumeSurface) {
  const Vec3 spacing(1e-3, 2e-3, 3e-3);
  const LabelVolume volume(Index3(1, 1, 1), Vec3(0.5, -0.5, 0.1), spacing);
  const TriangleMesh mesh = ExtractSurface(volume, {1});
  // One triangle per tetrahedron around the voxel centre (24 Kuhn tetrahedra share a lattice
  // point), through the midpoints of its 14 lattice edges.
  EXPECT_EQ(mesh.vertices.size(), 14u);
  EXPECT_EQ(mesh.triangles.size(), 24u);
  const MeshTopology topology = AnalyzeTopology(mesh);
  EXPECT_TRUE(topology.watertight());
  EXPECT_EQ(topology.degenerate_triangles, 0u);
  // The region {hat > ½} is the hat's support (24 tetrahedra of 1/6 cell each = 4 cells) scaled
  // by ½ about the centre: 4/8 = ½ cell. Exact up to rounding of a 24-term sum.
  const double cell = spacing.prod();
  EXPECT_NEAR(SignedVolume(mesh), 0.5 * cell, 1e-12 * cell);
  for (const Vec3& v : mesh.vertices) {
    EXPECT_LE(((v - volume.IndexToWorld(Vec3::Zero())).cwiseQuotient(spacing)).cwiseAbs().maxCoeff(), 0.5 + 1e-12);
  }
}

TEST(SurfaceExtraction, TwoObjectsGiveTwoSeparateSurfaces) {
  LabelVolume volume(Index3(12, 6, 6), Vec3::Zero(), Vec3::Constant(1e-3));
  for (int k = 1; k <= 3; ++k)
    for (int j = 1; j <= 4; ++j) {
      for (int i = 1; i <= 3; ++i) volume.set(Index3(i, j, k), 1);
      for (int i = 7; i <= 10; ++i) volume.set(Index3(i, j, k), 1);
    }
  const ObjectMap objects = FindObjects(volume);
  ASSERT_EQ(objects.objects.size(), 2u);
  const TriangleMesh first = ExtractObjectSurface(volume, objects, 1);
  const TriangleMesh second = ExtractObjectSurface(volume, objects, 2);
  EXPECT_TRUE(AnalyzeTopology(first).watertight());
  EXPECT_TRUE(AnalyzeTopology(second).watertight());
  EXPECT_GT(SignedVolume(first), 0.0);
  EXPECT_GT(SignedVolume(second), 0.0);
  // Vertices lie at most half a voxel outside their object's voxel centres: first x ≤ 3.5 mm,
  // second x ≥ 6.5 mm, so the surfaces are apart.
  EXPECT_LE(MeshBounds(first).hi.x(), 3.5e-3 + 1e-15);
  EXPECT_GE(MeshBounds(second).lo.x(), 6.5e-3 - 1e-15);
  // The union mask gives both surfaces together (the objects are not near enough to merge).
  std::vector<std::uint8_t> both(volume.voxel_count());
  for (std::size_t v = 0; v < both.size(); ++v) both[v] = volume.labels()[v] != 0 ? 1 : 0;
  EXPECT_EQ(ExtractSurface(volume, both).triangles.size(), first.triangles.size() + second.triangles.size());
  EXPECT_THROW(ExtractObjectSurface(volume, objects, 3), std::invalid_argument);
  EXPECT_THROW(ExtractObjectSurface(volume, objects, 0), std::invalid_argument);
}

TEST(SurfaceExtraction, EmptyMaskAndBadSize) {
  const LabelVolume volume(Index3(3, 3, 3), Vec3::Zero(), Vec3::Constant(1e-3));
  EXPECT_TRUE(ExtractSurface(volume, std::vector<std::uint8_t>(27, 0)).triangles.empty());
  EXPECT_THROW(ExtractSurface(volume, std::vector<std::uint8_t>(26, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::haptics
