#include "sim/io/mesh_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::Vec3;

// Cube of half extents (0.5, 1, 1.5) centred at (1, 2, 3): every coordinate is a short binary
// fraction, exact in float and in text, so loading reproduces it bit for bit.
const Vec3 kHalf(0.5, 1.0, 1.5);
const Vec3 kCentre(1.0, 2.0, 3.0);

haptics::TriangleMesh Cube() {
  haptics::TriangleMesh mesh = haptics::MakeBoxMesh(kHalf);
  for (Vec3& v : mesh.vertices) v += kCentre;
  return mesh;
}

double CubeVolume() { return 8.0 * kHalf.prod(); }

class MeshLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("hapnav_mesh_loader_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& bytes) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  // ASCII STL of the triangles of `mesh` (a soup: each facet lists its own three vertices).
  fs::path WriteAsciiStl(const std::string& name, const haptics::TriangleMesh& mesh,
                         std::size_t skip = SIZE_MAX) const {
    std::string s = "solid cube\n";
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (t == skip) continue;
      s += "facet normal 0 0 0\nouter loop\n";
      for (int c = 0; c < 3; ++c) {
        const Vec3& v = mesh.vertices[mesh.triangles[t][c]];
        s += "vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
      }
      s += "endloop\nendfacet\n";
    }
    return Write(name, s + "endsolid cube\n");
  }

  fs::path dir_;
};

// Closed cube checks shared by every format: 8 welded vertices, watertight, exact volume.
void ExpectCube(const LoadedMesh& loaded, const Vec3& scale = Vec3::Ones()) {
  EXPECT_EQ(loaded.mesh.vertices.size(), 8u);
  EXPECT_EQ(loaded.mesh.triangles.size(), 12u);
  EXPECT_TRUE(loaded.topology.watertight());
  // Exact polyhedron with exactly representable corners: only the scaling and the volume sum
  // round, each ~1e-16 relative over a dozen terms, so 1e-12 relative is generous.
  const double expected = CubeVolume() * scale.prod();
  EXPECT_NEAR(haptics::SignedVolume(loaded.mesh), expected, 1e-12 * expected);
  const haptics::Box3 box = haptics::MeshBounds(loaded.mesh);
  const Vec3 lo = (kCentre - kHalf).cwiseProduct(scale), hi = (kCentre + kHalf).cwiseProduct(scale);
  EXPECT_LT((box.lo - lo).norm(), 1e-12 * hi.norm());
  EXPECT_LT((box.hi - hi).norm(), 1e-12 * hi.norm());
}

TEST_F(MeshLoaderTest, AsciiStlSoupIsWelded) {
  const LoadedMesh loaded = LoadMesh(WriteAsciiStl("cube.stl", Cube()));
  EXPECT_EQ(loaded.file_vertices, 36u);  // 12 facets × 3, unwelded in the file
  EXPECT_EQ(loaded.format, "stl");
  ExpectCube(loaded);
}

TEST_F(MeshLoaderTest, ScaleIsPerAxis) {
  const Vec3 scale(1e-3, 2e-3, 0.5);
  MeshLoadConfig options;
  options.scale = scale;
  ExpectCube(LoadMesh(WriteAsciiStl("cube.STL", Cube()), options), scale);
}

TEST_F(MeshLoaderTest, BinaryStl) {
  const haptics::TriangleMesh cube = Cube();
  std::string bytes(80, ' ');
  bytes.replace(0, 6, "binary");  // must not start with "solid"
  const auto count = static_cast<std::uint32_t>(cube.triangles.size());
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const Eigen::Vector3i& t : cube.triangles) {
    float f[12] = {};
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) f[3 + 3 * c + a] = static_cast<float>(cube.vertices[t[c]][a]);
    bytes.append(reinterpret_cast<const char*>(f), sizeof f);
    bytes.append(2, '\0');
  }
  ExpectCube(LoadMesh(Write("cube.stl", bytes)));
}

TEST_F(MeshLoaderTest, ObjWithQuadsIsTriangulated) {
  // Corners numbered by bits (x, y, z) of the low/high choice; quads counter-clockwise from outside.
  std::string s;
  for (int b = 0; b < 8; ++b) {
    const Vec3 v = kCentre + Vec3(b & 1 ? 1 : -1, b & 2 ? 1 : -1, b & 4 ? 1 : -1).cwiseProduct(kHalf);
    s += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  }
  s += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  const LoadedMesh loaded = LoadMesh(Write("cube.obj", s));
  EXPECT_EQ(loaded.format, "obj");
  ExpectCube(loaded);

  // Same faces as PLY (0-based indices).
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (int b = 0; b < 8; ++b) {
    const Vec3 v = kCentre + Vec3(b & 1 ? 1 : -1, b & 2 ? 1 : -1, b & 4 ? 1 : -1).cwiseProduct(kHalf);
    ply += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  }
  ply += "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
  const LoadedMesh from_ply = LoadMesh(Write("cube.ply", ply));
  EXPECT_EQ(from_ply.format, "ply");
  ExpectCube(from_ply);
}

// A cube centred at the origin in the geometry, moved to kCentre by its node's matrix, in a
// COLLADA file of unit `meter` metres with Z_UP.
std::string CubeDae(const std::string& meter) {
  const haptics::TriangleMesh box = haptics::MakeBoxMesh(kHalf);
  std::string positions, indices;
  for (const Vec3& v : box.vertices)
    positions += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + " ";
  for (const Eigen::Vector3i& t : box.triangles)
    indices += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  const std::string dae =
      R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="unit" meter=")" +
      meter + R"("/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="cube" name="cube"><mesh>
    <source id="cube-pos"><float_array id="cube-pos-array" count="24">)" +
      positions + R"(</float_array>
      <technique_common><accessor source="#cube-pos-array" count="8" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#cube-vtx" offset="0"/><p>)" +
      indices + R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="n"><matrix>1 0 0 1 0 1 0 2 0 0 1 3 0 0 0 1</matrix><instance_geometry url="#cube"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  return dae;
}

TEST_F(MeshLoaderTest, ColladaNodeTransformIsApplied) {
  // The node matrix is baked in; Z_UP stays the file's axes (no Y-up rotation, which would swap
  // the y and z extents and fail the bounds check).
  const LoadedMesh loaded = LoadMesh(Write("cube.dae", CubeDae("1")));
  EXPECT_EQ(loaded.format, "dae");
  ExpectCube(loaded);
}

TEST_F(MeshLoaderTest, ColladaUnitIsApplied) {
  // <unit meter="0.5"> scales the whole scene (translation included) about the origin, then
  // options.scale multiplies on top. 0.5 and 0.25 are exact, so ExpectCube's tolerance holds.
  MeshLoadConfig options;
  options.scale = Vec3(1.0, 0.5, 1.0);
  ExpectCube(LoadMesh(Write("half.dae", CubeDae("0.5")), options), Vec3(0.5, 0.25, 0.5));
}

TEST_F(MeshLoaderTest, HoleIsReportedNotHidden) {
  const LoadedMesh loaded = LoadMesh(WriteAsciiStl("open.stl", Cube(), /*skip=*/0));
  EXPECT_FALSE(loaded.topology.watertight());
  EXPECT_EQ(loaded.topology.boundary_edges, 3u);  // the missing triangle's three edges
}

// Every failure is a MeshLoadError whose message names the file.
void ExpectLoadError(const fs::path& path, const MeshLoadConfig& options = {}) {
  try {
    LoadMesh(path, options);
    ADD_FAILURE() << "no MeshLoadError for " << path;
  } catch (const MeshLoadError& e) {
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos) << e.what();
  }
}

TEST_F(MeshLoaderTest, BadFilesThrowNamingTheFile) {
  ExpectLoadError(dir_ / "missing.stl");
  ExpectLoadError(Write("empty.stl", ""));
  ExpectLoadError(Write("garbage.stl", std::string("\x01\x02garbage\xff\xfe not a mesh at all")));
  ExpectLoadError(Write("cube.notamesh", "solid x\nendsolid x\n"));
  ExpectLoadError(Write("noextension", "solid x\nendsolid x\n"));
  ExpectLoadError(Write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"));               // no triangles
  ExpectLoadError(Write("huge.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n"));  // float overflow: inf
  fs::create_directories(dir_ / "folder.stl");
  ExpectLoadError(dir_ / "folder.stl");
}

TEST_F(MeshLoaderTest, BadScaleThrowsNamingTheFile) {
  const fs::path path = WriteAsciiStl("cube.stl", Cube());
  for (const Vec3& scale : {Vec3(0, 1, 1), Vec3(1, -1, 1), Vec3(1, 1, std::numeric_limits<double>::quiet_NaN()),
                            Vec3(std::numeric_limits<double>::infinity(), 1, 1)}) {
    MeshLoadConfig options;
    options.scale = scale;
    ExpectLoadError(path, options);
  }
  MeshLoadConfig options;
  options.weld_tolerance_m = 0.0;
  ExpectLoadError(path, options);
}

// ---- real files (written elsewhere) ----

fs::path RealDir() { return fs::path(HAPNAV_REAL_DATA_DIR); }

void ExpectConsistentReport(const LoadedMesh& loaded) {
  const haptics::MeshTopology& t = loaded.topology;
  EXPECT_EQ(t.watertight(), t.boundary_edges == 0 && t.nonmanifold_edges == 0 && t.misoriented_edges == 0);
  const haptics::MeshTopology again = haptics::AnalyzeTopology(loaded.mesh);
  EXPECT_EQ(again.boundary_edges, t.boundary_edges);
  EXPECT_EQ(again.nonmanifold_edges, t.nonmanifold_edges);
  EXPECT_EQ(again.misoriented_edges, t.misoriented_edges);
}

TEST(MeshLoaderReal, KukaLinksStlMatchObj) {
  const fs::path meshes = RealDir() / "kuka_iiwa" / "meshes";
  if (!fs::is_directory(meshes)) GTEST_SKIP() << "real data not present: " << meshes;
  for (int n = 0; n <= 7; ++n) {
    SCOPED_TRACE("link_" + std::to_string(n));
    const LoadedMesh stl = LoadMesh(meshes / ("link_" + std::to_string(n) + ".stl"));
    const LoadedMesh obj = LoadMesh(meshes / ("link_" + std::to_string(n) + ".obj"));
    EXPECT_LT(stl.mesh.vertices.size(), stl.file_vertices);  // the STL soup was welded
    ExpectConsistentReport(stl);
    ExpectConsistentReport(obj);
    const haptics::Box3 a = haptics::MeshBounds(stl.mesh), b = haptics::MeshBounds(obj.mesh);
    // The OBJ prints the same float coordinates with 6 decimals (±5e-7 m); each side is then
    // read as float (≤ |c|·2⁻²⁴ each, a few ulps for assimp's fast parser): 5e-7 + 8·|c|·2⁻²⁴.
    const double c = std::max(a.lo.cwiseAbs().maxCoeff(), a.hi.cwiseAbs().maxCoeff());
    const double tol = 5e-7 + 8.0 * c * std::ldexp(1.0, -24);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(a.lo[axis], b.lo[axis], tol) << axis;
      EXPECT_NEAR(a.hi[axis], b.hi[axis], tol) << axis;
    }
  }
}

TEST(MeshLoaderReal, KidneyStlSoupIsWelded) {
  const fs::path path = RealDir() / "openhelp" / "Kidney_left.stl";
  if (!fs::is_regular_file(path)) GTEST_SKIP() << "real data not present: " << path;
  const LoadedMesh loaded = LoadMesh(path);
  // docs/design.md §12: the STL arrives as a soup, three vertices per triangle. The triangle count is
  // the binary STL header's (bytes 80–83, little endian; 6 570 per SOURCES.md).
  std::uint32_t file_triangles = 0;
  std::ifstream file(path, std::ios::binary);
  file.seekg(80);
  file.read(reinterpret_cast<char*>(&file_triangles), 4);
  ASSERT_TRUE(file.good());
  EXPECT_EQ(loaded.mesh.triangles.size(), file_triangles);  // none degenerate after welding
  EXPECT_EQ(loaded.file_vertices, 3u * file_triangles);
  EXPECT_LT(loaded.mesh.vertices.size(), loaded.file_vertices);
  // Welded: a second weld at the same tolerance merges nothing more.
  EXPECT_EQ(haptics::WeldVertices(loaded.mesh, MeshLoadConfig{}.weld_tolerance_m).vertices.size(),
            loaded.mesh.vertices.size());
  ExpectConsistentReport(loaded);
}

}  // namespace
}  // namespace hapnav::sim
