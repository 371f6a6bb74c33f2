// The loaders under seeded mutations of valid files (docs/design.md §10): every mutation loads or is
// refused with a std::exception naming the file. tests/support/loader_fuzz.h has the mutations;
// the NIfTI-2 reader's run is in volume_loader_test.cc, beside its file writer.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <unistd.h>

#include "haptics/label_volume.h"
#include "sim/io/label_table_file.h"
#include "sim/io/mesh_loader.h"
#include "sim/io/volume_loader.h"
#include "sim/io/volume_writer.h"
#include "sim/robot/robot_model.h"
#include "sim/scenario/scenario.h"
#include "tests/support/loader_fuzz.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using test::FuzzLoader;
using test::ReadFile;

const fs::path kSource = HAPNAV_SOURCE_DIR;
// Mutations per format: enough that every edit kind hits every part of a small file many times,
// few enough for the asan run (each load is a few milliseconds there).
constexpr int kIterations = 300;

class LoaderFuzz : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hapnav_fuzz_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(LoaderFuzz, Urdf) {
  const std::string valid = ReadFile(kSource / "models/robot/microsurgery_arm.urdf");
  ASSERT_FALSE(valid.empty());
  const int loaded = FuzzLoader(valid, dir_ / "arm.urdf", kIterations, 1, [](const fs::path& p) { LoadRobotModel(p); });
  EXPECT_LT(loaded, kIterations);  // some mutations are refused: the run reached the checks
}

// Meshes in each format assimp reads for hapnav, small enough to mutate often. Found by this test
// and guarded in LoadMesh: assimp 5.2's PLY reader never returns on a header without end_header,
// and its Triangulate step aborts on some corrupt OBJ files (hapnav triangulates itself). Not
// guarded: a PLY body whose list count is huge (e.g. 4e20 corners for a face) keeps assimp
// reading for tens of seconds, so PLY is mutated in its header only.
TEST_F(LoaderFuzz, Meshes) {
  const std::string obj = ReadFile(kSource / "models/anatomy/facial_nerve.obj");
  ASSERT_FALSE(obj.empty());
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 1\nendloop\nendfacet\nendsolid t\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  auto load = [](const fs::path& p) { LoadMesh(p); };
  FuzzLoader(obj, dir_ / "m.obj", kIterations, 10, load);
  FuzzLoader(stl, dir_ / "m.stl", kIterations, 11, load);
  FuzzLoader(ply, dir_ / "m.ply", kIterations, 12, load, ply.find("end_header") + std::string("end_header\n").size());
}

TEST_F(LoaderFuzz, LabelTable) {
  const std::string valid = ReadFile(kSource / "models/anatomy/cpa_labels.yaml");
  ASSERT_FALSE(valid.empty());
  FuzzLoader(valid, dir_ / "labels.yaml", kIterations, 20, [](const fs::path& p) { ReadLabelTable(p); });
}

// The default scenario, its relative paths resolved through a link to the repo's models.
TEST_F(LoaderFuzz, Scenario) {
  const std::string valid = ReadFile(kSource / "scenarios/facial_nerve_head_on.yaml");
  ASSERT_FALSE(valid.empty());
  fs::create_directories(dir_ / "scenarios");
  fs::create_directory_symlink(kSource / "models", dir_ / "models");
  const int loaded =
      FuzzLoader(valid, dir_ / "scenarios/s.yaml", kIterations, 30, [](const fs::path& p) { LoadScenario(p); });
  EXPECT_LT(loaded, kIterations);
}

// A small volume written in every format the ITK reader takes, raw and compressed.
TEST_F(LoaderFuzz, LabelVolumes) {
  haptics::LabelVolume volume(haptics::Index3(6, 5, 4), haptics::Vec3(1e-3, -2e-3, 0),
                              haptics::Vec3(0.5e-3, 0.6e-3, 0.7e-3));
  for (std::size_t v = 0; v < volume.voxel_count(); ++v)
    volume.mutable_labels()[v] = static_cast<haptics::Label>(v % 3);
  unsigned seed = 40;
  for (const char* name : {"v.nrrd", "v.nii", "v.nii.gz", "v.mha"}) {
    for (bool compress : {false, true}) {
      const fs::path valid_path = dir_ / (std::string("valid_") + name);
      WriteLabelVolume(volume, valid_path, compress);
      FuzzLoader(ReadFile(valid_path), dir_ / name, kIterations / 2, seed++,
                 [](const fs::path& p) { LoadLabelVolume(p); });
    }
  }
}

}  // namespace
}  // namespace hapnav::sim
