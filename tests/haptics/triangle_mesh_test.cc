#include "haptics/triangle_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace hapnav::haptics {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;

// SignedVolume sums T triple products, each within ~5ε of its value; for a convex mesh around the
// reference point all terms are positive, so the relative error is ≤ (T + 5)·ε (Higham, recursive
// summation). 8·T·ε covers it with margin.
double VolumeTolerance(const TriangleMesh& mesh, double volume) {
  return 8.0 * static_cast<double>(mesh.triangles.size() + 5) * kEps * std::abs(volume);
}

Vec3 Normal(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  const Vec3& a = mesh.vertices[t[0]];
  return (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
}

// Every face of a convex mesh faces away from an interior point.
void ExpectOutward(const TriangleMesh& mesh, const Vec3& interior) {
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3 centroid = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    EXPECT_GT(Normal(mesh, t).dot(centroid - interior), 0.0) << t.transpose();
  }
}

void ExpectWatertight(const MeshTopology& topology) {
  EXPECT_EQ(topology.boundary_edges, 0u);
  EXPECT_EQ(topology.nonmanifold_edges, 0u);
  EXPECT_EQ(topology.misoriented_edges, 0u);
  EXPECT_EQ(topology.degenerate_triangles, 0u);
  EXPECT_TRUE(topology.watertight());
}

// Exact volume of the UV-sphere polyhedron: each band between two rings of regular n-gons with
// aligned vertices is a prismatoid, V = h/6 (A₁ + A₂ + 4 A_mid), the mid section being the n-gon
// of the mean circumradius; A(ρ) = n/2 ρ² sin(2π/n).
double UvSpherePolyhedronVolume(double r, int slices, int stacks) {
  const double area_factor = 0.5 * slices * std::sin(2.0 * kPi / slices);
  double volume = 0.0;
  for (int s = 0; s < stacks; ++s) {
    const double t0 = kPi * s / stacks, t1 = kPi * (s + 1) / stacks;
    const double r0 = r * std::sin(t0), r1 = r * std::sin(t1);
    const double h = r * (std::cos(t0) - std::cos(t1));
    volume += h / 6.0 * area_factor * (r0 * r0 + r1 * r1 + (r0 + r1) * (r0 + r1));
  }
  return volume;
}

// Radius of the largest origin-centred ball inside a convex mesh: the nearest face plane.
double InscribedRadius(const TriangleMesh& mesh) {
  double r = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    r = std::min(r, Normal(mesh, t).normalized().dot(mesh.vertices[t[0]]));
  }
  return r;
}

TriangleMesh Soup(const TriangleMesh& mesh) {
  TriangleMesh soup;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int c = 0; c < 3; ++c) soup.vertices.push_back(mesh.vertices[t[c]]);
    soup.triangles.emplace_back(base, base + 1, base + 2);
  }
  return soup;
}

TEST(TriangleMeshTest, BoxIsClosedOutwardWithExactVolume) {
  const Vec3 h(1e-3, 2e-3, 0.5e-3);
  const TriangleMesh box = MakeBoxMesh(h);
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  ExpectWatertight(AnalyzeTopology(box));
  ExpectOutward(box, Vec3::Zero());
  const double exact = 8.0 * h.prod();
  EXPECT_NEAR(SignedVolume(box), exact, VolumeTolerance(box, exact));
  const Box3 bounds = MeshBounds(box);
  EXPECT_EQ(bounds.lo, -h);
  EXPECT_EQ(bounds.hi, h);
}

TEST(TriangleMeshTest, UvSphereVolumeIsTheExactPolyhedronVolume) {
  const double r = 3e-3;
  for (const auto& [slices, stacks] : {std::pair{3, 2}, std::pair{12, 6}, std::pair{64, 32}}) {
    const TriangleMesh sphere = MakeUvSphereMesh(r, slices, stacks);
    EXPECT_EQ(sphere.vertices.size(), static_cast<std::size_t>(2 + slices * (stacks - 1)));
    EXPECT_EQ(sphere.triangles.size(), static_cast<std::size_t>(2 * slices * (stacks - 1)));
    ExpectWatertight(AnalyzeTopology(sphere));
    ExpectOutward(sphere, Vec3::Zero());
    const double exact = UvSpherePolyhedronVolume(r, slices, stacks);
    // The formula itself is a sum of `stacks` positive terms, a few ε each.
    EXPECT_NEAR(SignedVolume(sphere), exact, VolumeTolerance(sphere, exact) + 8.0 * stacks * kEps * exact);
    // Inscribed polyhedron: it lies between the ball of its nearest face plane and the sphere.
    const double r_in = InscribedRadius(sphere);
    EXPECT_GT(r_in, 0.0);
    EXPECT_LE(SignedVolume(sphere), 4.0 / 3.0 * kPi * r * r * r);
    EXPECT_GE(SignedVolume(sphere), 4.0 / 3.0 * kPi * r_in * r_in * r_in);
  }
  // Refining converges toward the sphere.
  const double sphere_volume = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_LT(sphere_volume - SignedVolume(MakeUvSphereMesh(r, 64, 32)),
            sphere_volume - SignedVolume(MakeUvSphereMesh(r, 12, 6)));
}

TEST(TriangleMeshTest, CylinderIsAClosedPrismAlongZ) {
  const double r = 0.5e-3, length = 4e-3;
  const int n = 24;
  const TriangleMesh cylinder = MakeCylinderMesh(r, length, n);
  EXPECT_EQ(cylinder.vertices.size(), static_cast<std::size_t>(2 * n + 2));
  EXPECT_EQ(cylinder.triangles.size(), static_cast<std::size_t>(4 * n));
  ExpectWatertight(AnalyzeTopology(cylinder));
  ExpectOutward(cylinder, Vec3(0.0, 0.0, 0.5 * length));
  // A prism over the regular n-gon of circumradius r.
  const double exact = 0.5 * n * r * r * std::sin(2.0 * kPi / n) * length;
  EXPECT_NEAR(SignedVolume(cylinder), exact, VolumeTolerance(cylinder, exact));
  const Box3 bounds = MeshBounds(cylinder);
  EXPECT_EQ(bounds.lo.z(), 0.0);
  EXPECT_EQ(bounds.hi.z(), length);
}

TEST(TriangleMeshTest, RemovedTriangleLeavesThreeBoundaryEdges) {
  TriangleMesh box = MakeBoxMesh(Vec3::Constant(1e-3));
  box.triangles.erase(box.triangles.begin() + 5);
  const MeshTopology topology = AnalyzeTopology(box);
  EXPECT_EQ(topology.boundary_edges, 3u);
  EXPECT_EQ(topology.nonmanifold_edges, 0u);
  EXPECT_EQ(topology.misoriented_edges, 0u);
  EXPECT_FALSE(topology.watertight());
}

TEST(TriangleMeshTest, FlippedTriangleMisorientsItsThreeEdges) {
  TriangleMesh box = MakeBoxMesh(Vec3::Constant(1e-3));
  std::swap(box.triangles[3][1], box.triangles[3][2]);
  const MeshTopology topology = AnalyzeTopology(box);
  EXPECT_EQ(topology.misoriented_edges, 3u);
  EXPECT_EQ(topology.boundary_edges, 0u);
  EXPECT_FALSE(topology.watertight());
}

TEST(TriangleMeshTest, FinMakesANonManifoldEdge) {
  TriangleMesh box = MakeBoxMesh(Vec3::Constant(1e-3));
  box.vertices.emplace_back(5e-3, 0.0, 0.0);
  const Eigen::Vector3i& t = box.triangles[0];
  box.triangles.emplace_back(t[0], t[1], 8);  // a third triangle on edge (t0, t1)
  const MeshTopology topology = AnalyzeTopology(box);
  EXPECT_EQ(topology.nonmanifold_edges, 1u);
  EXPECT_EQ(topology.boundary_edges, 2u);  // the fin's two free edges
  EXPECT_FALSE(topology.watertight());
}

TEST(TriangleMeshTest, CountsDegenerateTriangles) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1e-3, 0, 0), Vec3(2e-3, 0, 0), Vec3(0, 1e-3, 0)};
  mesh.triangles = {Eigen::Vector3i(0, 1, 2),   // collinear
                    Eigen::Vector3i(0, 0, 3),   // repeated index
                    Eigen::Vector3i(0, 1, 3)};  // fine
  EXPECT_EQ(AnalyzeTopology(mesh).degenerate_triangles, 2u);
}

TEST(TriangleMeshTest, WeldingABoxSoupGivesTheBox) {
  const TriangleMesh box = MakeBoxMesh(Vec3(1e-3, 1.5e-3, 2e-3));
  TriangleMesh soup = Soup(box);
  ASSERT_EQ(soup.vertices.size(), 36u);
  // Jitter each copy by ≤ √3·1e-10 m (deterministic pattern); copies of one corner then differ by
  // ≤ 3.5e-10 m < the 1e-9 m tolerance, and distinct corners are ≥ 2 mm apart.
  for (std::size_t v = 0; v < soup.vertices.size(); ++v) {
    soup.vertices[v] += 1e-10 * Vec3(std::sin(1.0 + v), std::cos(2.0 * v), std::sin(3.0 * v + 0.5));
  }
  EXPECT_EQ(AnalyzeTopology(soup).boundary_edges, 36u);
  const TriangleMesh welded = WeldVertices(soup, 1e-9);
  EXPECT_EQ(welded.vertices.size(), 8u);
  EXPECT_EQ(welded.triangles.size(), 12u);
  ExpectWatertight(AnalyzeTopology(welded));
  // Kept corners sit ≤ 1.8e-10 m off the exact box: the volume moves by ≤ area × displacement,
  // 52 mm² × 2e-10 m.
  EXPECT_NEAR(SignedVolume(welded), SignedVolume(box), 52e-6 * 2e-10);
}

TEST(TriangleMeshTest, WeldFindsNeighboursAcrossGridCells) {
  const double tol = 1e-6;
  TriangleMesh mesh;
  // The first two straddle the cell border x = 5·tol.
  mesh.vertices = {Vec3(5 * tol - 1e-12, 0, 0), Vec3(5 * tol + 1e-12, 0, 0), Vec3(0, 1e-3, 0), Vec3(0, 0, 1e-3)};
  mesh.triangles = {Eigen::Vector3i(0, 2, 3), Eigen::Vector3i(1, 3, 2)};
  const TriangleMesh welded = WeldVertices(mesh, tol);
  ASSERT_EQ(welded.vertices.size(), 3u);
  EXPECT_EQ(welded.vertices[0], mesh.vertices[0]);  // the representative keeps its position
  EXPECT_EQ(welded.triangles[1], Eigen::Vector3i(0, 2, 1));
}

TEST(TriangleMeshTest, WeldIsGreedyInIndexOrderAndDropsCollapsedTriangles) {
  const double tol = 1e-6;
  TriangleMesh mesh;
  // b is within tol of a; c is within tol of b but not of a, so it stays (b is no representative).
  mesh.vertices = {Vec3(0, 0, 0), Vec3(0.6 * tol, 0, 0), Vec3(1.2 * tol, 0, 0), Vec3(0, 1e-3, 0), Vec3(0, 0, 1e-3)};
  mesh.triangles = {Eigen::Vector3i(0, 1, 3),   // collapses: a, a, d
                    Eigen::Vector3i(1, 3, 4),   // → a, d, e
                    Eigen::Vector3i(2, 4, 3)};  // unchanged
  const TriangleMesh welded = WeldVertices(mesh, tol);
  ASSERT_EQ(welded.vertices.size(), 4u);
  EXPECT_EQ(welded.vertices[0], mesh.vertices[0]);
  EXPECT_EQ(welded.vertices[1], mesh.vertices[2]);
  ASSERT_EQ(welded.triangles.size(), 2u);
  EXPECT_EQ(welded.triangles[0], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(welded.triangles[1], Eigen::Vector3i(1, 3, 2));
  EXPECT_THROW(WeldVertices(mesh, 0.0), std::invalid_argument);
  EXPECT_THROW(WeldVertices(mesh, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(TriangleMeshTest, TransformKeepsVolumeAndMapsVertices) {
  const TriangleMesh sphere = MakeUvSphereMesh(2e-3, 16, 8);
  Pose X_AB = Pose::Identity();
  X_AB.linear() = Eigen::AngleAxisd(0.7, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  X_AB.translation() = Vec3(0.1, 0.2, -0.3);
  const TriangleMesh moved = TransformMesh(sphere, X_AB);
  ASSERT_EQ(moved.vertices.size(), sphere.vertices.size());
  EXPECT_EQ(moved.triangles, sphere.triangles);
  for (std::size_t v = 0; v < sphere.vertices.size(); ++v) EXPECT_EQ(moved.vertices[v], X_AB * sphere.vertices[v]);
  // Vertices ~0.37 m from the origin carry rounding ~ε·0.37 m ≈ 1e-16 m; per triangle the volume
  // term then errs by ≲ r²·1e-16 m ≈ 4e-22 m³, times 224 triangles ≈ 1e-19 m³.
  EXPECT_NEAR(SignedVolume(moved), SignedVolume(sphere), 1e-18);
}

TEST(TriangleMeshTest, InvalidMeshesThrow) {
  TriangleMesh mesh = MakeBoxMesh(Vec3::Constant(1e-3));
  mesh.triangles[2][1] = 8;
  EXPECT_THROW(AnalyzeTopology(mesh), std::invalid_argument);
  mesh = MakeBoxMesh(Vec3::Constant(1e-3));
  mesh.vertices[4].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(MeshBounds(mesh), std::invalid_argument);
  EXPECT_THROW(MeshBounds(TriangleMesh{}), std::invalid_argument);
  EXPECT_EQ(SignedVolume(TriangleMesh{}), 0.0);
}

TEST(TriangleMeshTest, GeneratorsRejectBadSizes) {
  EXPECT_THROW(MakeBoxMesh(Vec3(1e-3, 0.0, 1e-3)), std::invalid_argument);
  EXPECT_THROW(MakeBoxMesh(Vec3(1e-3, std::numeric_limits<double>::infinity(), 1e-3)), std::invalid_argument);
  EXPECT_THROW(MakeUvSphereMesh(-1e-3, 8, 4), std::invalid_argument);
  EXPECT_THROW(MakeUvSphereMesh(1e-3, 2, 4), std::invalid_argument);
  EXPECT_THROW(MakeUvSphereMesh(1e-3, 8, 1), std::invalid_argument);
  EXPECT_THROW(MakeCylinderMesh(1e-3, 0.0, 8), std::invalid_argument);
  EXPECT_THROW(MakeCylinderMesh(1e-3, 1e-3, 2), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::haptics
