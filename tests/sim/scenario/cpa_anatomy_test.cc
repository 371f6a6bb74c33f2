#include "sim/scenario/cpa_anatomy.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <map>

#include "haptics/connected_objects.h"
#include "sim/io/volume_loader.h"
#include "sim/io/volume_writer.h"

namespace hapnav::sim {
namespace {

constexpr double mm = 1e-3;

double DistanceToMesh(const haptics::TriangleMesh& m, const haptics::Vec3& p) {
  double best = 1e9;
  for (const haptics::Vec3& v : m.vertices) best = std::min(best, (v - p).norm());
  return best;
}

TEST(CpaAnatomy, PartsAreClosedOutwardAndNamed) {
  const auto parts = MakeCpaAnatomy();
  ASSERT_EQ(parts.size(), 6u);
  const char* names[] = {"brainstem",        "facial_nerve", "vestibulocochlear_nerve",
                         "trigeminal_nerve", "vessel",       "tumour"};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(parts[i].label.id, static_cast<haptics::Label>(i + 1));
    EXPECT_EQ(parts[i].label.name, names[i]);
    EXPECT_TRUE(haptics::AnalyzeTopology(parts[i].mesh).watertight()) << names[i];
    EXPECT_GT(haptics::SignedVolume(parts[i].mesh), 0.0) << names[i];
  }
}

// The nerves' diameters lie in the 1–3 mm of the issue; each nerve tube's cross-section is its
// radius, so the mesh's volume over its centre-line length is πr² up to the end caps.
TEST(CpaAnatomy, VoxelisedNervesAreSingleObjectsOfTheRightThickness) {
  const auto parts = MakeCpaAnatomy();
  const haptics::LabelVolume v = VoxelizeAnatomy(parts, 0.25 * mm);
  const haptics::ObjectMap objects = haptics::FindObjects(v, haptics::Connectivity::k6);
  std::map<haptics::Label, int> per_label;
  for (const auto& o : objects.objects) ++per_label[o.label];
  for (haptics::Label l = 1; l <= 6; ++l) EXPECT_EQ(per_label[l], 1) << "label " << l;
  // Voxel volume of each nerve against its mesh volume: the staircase changes a volume by at most
  // the surface area × half a voxel diagonal; a tube of radius r and length L has area ≈ 2πrL =
  // 2V/r, so the relative bound is √3·h/r (plus the part hidden inside the brainstem, which the
  // nerve keeps since thin parts win).
  std::map<haptics::Label, double> voxels;
  for (haptics::Label l : v.labels()) voxels[l] += 1.0;
  const double voxel_volume = std::pow(0.25 * mm, 3);
  const double radius_mm[] = {0, 0, 0.75, 1.25, 1.5, 0.6};
  for (haptics::Label l = 2; l <= 5; ++l) {
    const double mesh_volume = haptics::SignedVolume(parts[static_cast<std::size_t>(l - 1)].mesh);
    const double bound = std::sqrt(3.0) * 0.25 / radius_mm[l];
    EXPECT_NEAR(voxels[l] * voxel_volume / mesh_volume, 1.0, bound)
        << parts[static_cast<std::size_t>(l - 1)].label.name;
  }
}

TEST(CpaAnatomy, TumourIsPressedAgainstTheVestibulocochlearNerve) {
  const auto parts = MakeCpaAnatomy();
  double closest = 1e9;
  for (const haptics::Vec3& p : parts[5].mesh.vertices) closest = std::min(closest, DistanceToMesh(parts[2].mesh, p));
  // "Pressed against": within one 0.25 mm voxel of the nerve (vertex spacing adds ≤ 0.5 mm).
  EXPECT_LT(closest, 0.75 * mm);
}

TEST(CpaAnatomy, LabelVolumeRoundTripsThroughNrrd) {
  const auto parts = MakeCpaAnatomy();
  const haptics::LabelVolume v = VoxelizeAnatomy(parts, 0.5 * mm);
  const auto file = std::filesystem::temp_directory_path() / ("hapnav_cpa_" + std::to_string(::getpid()) + ".nrrd");
  WriteLabelVolume(v, file);
  const LoadedVolume back = LoadLabelVolume(file);
  std::filesystem::remove(file);
  EXPECT_EQ(back.volume.dims(), v.dims());
  EXPECT_EQ(back.volume.labels(), v.labels());
  // Spacing and origin go through the file in mm as text: exact to rounding.
  EXPECT_TRUE(back.volume.spacing().isApprox(v.spacing(), 1e-12));
  EXPECT_LT((back.volume.origin() - v.origin()).norm(), 1e-12);
}

}  // namespace
}  // namespace hapnav::sim
