#include "perception/mesh_smoothing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "haptics/triangle_mesh.h"

namespace hapnav::perception {
namespace {

// RMS of |p| − r over the vertices: how far the mesh is from the sphere of radius r.
double RadialRms(const haptics::TriangleMesh& mesh, double r) {
  double sum = 0.0;
  for (const haptics::Vec3& p : mesh.vertices) sum += (p.norm() - r) * (p.norm() - r);
  return std::sqrt(sum / static_cast<double>(mesh.vertices.size()));
}

TEST(MeshSmoothing, TaubinDampsBumpsWithoutShrinkingTheShape) {
  // A 10 mm UV sphere with every other latitude ring pushed out by 0.4 mm: the highest-frequency
  // bump the mesh holds (2 edges long, like voxel terraces). Taubin's λ|μ pair damps such bumps
  // by a large factor per pass while passing the sphere itself: after 20 passes the bumps are
  // below a fifth of their amplitude and the mean radius has moved by < 3 %.
  const double r = 0.01;
  haptics::TriangleMesh mesh = haptics::MakeUvSphereMesh(r, 48, 24);
  for (haptics::Vec3& p : mesh.vertices) {
    const double polar = std::acos(std::clamp(p.z() / p.norm(), -1.0, 1.0));
    const int ring = static_cast<int>(std::lround(polar / (M_PI / 24)));
    if (ring % 2 == 1) p *= (r + 0.4e-3) / r;
  }
  const double before = RadialRms(mesh, r + 0.2e-3);
  const haptics::TriangleMesh smooth = TaubinSmooth(mesh, 20);
  ASSERT_EQ(smooth.vertices.size(), mesh.vertices.size());
  ASSERT_EQ(smooth.triangles, mesh.triangles);
  double mean = 0.0;
  for (const haptics::Vec3& p : smooth.vertices) mean += p.norm();
  mean /= static_cast<double>(smooth.vertices.size());
  EXPECT_LT(RadialRms(smooth, mean), before / 5) << "bumps " << before << " -> " << RadialRms(smooth, mean);
  EXPECT_NEAR(mean, r + 0.2e-3, 0.03 * r);
}

TEST(MeshSmoothing, ZeroPassesIsTheIdentityAndBadInputThrows) {
  const haptics::TriangleMesh box = haptics::MakeBoxMesh(haptics::Vec3(1, 2, 3));
  const haptics::TriangleMesh same = TaubinSmooth(box, 0);
  ASSERT_EQ(same.vertices.size(), box.vertices.size());
  for (std::size_t i = 0; i < box.vertices.size(); ++i) EXPECT_EQ(same.vertices[i], box.vertices[i]);
  EXPECT_THROW(TaubinSmooth(box, -1), std::invalid_argument);
  haptics::TriangleMesh broken = box;
  broken.triangles.push_back(Eigen::Vector3i(0, 1, 999));
  EXPECT_THROW(TaubinSmooth(broken, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::perception
