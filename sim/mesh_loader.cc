#include "sim/mesh_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

namespace hapnav::sim {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& reason) {
  throw MeshLoadError(fmt::format("LoadMesh: '{}': {}", path.string(), reason));
}

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Appends the triangles of every mesh of the scene (node transforms already applied by
// aiProcess_PreTransformVertices); points and lines are skipped.
void AppendScene(const aiScene& scene, haptics::TriangleMesh* out, std::size_t* file_vertices) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    const int base = static_cast<int>(out->vertices.size());
    *file_vertices += mesh.mNumVertices;
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      out->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      out->triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
}

}  // namespace

LoadedMesh LoadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const haptics::Vec3& s = options.scale;
  if (!s.allFinite() || (s.array() <= 0.0).any()) {
    Fail(path, fmt::format("scale ({}, {}, {}) must be finite and positive", s.x(), s.y(), s.z()));
  }
  if (!std::isfinite(options.weld_tolerance_m) || options.weld_tolerance_m <= 0.0) {
    Fail(path, fmt::format("weld_tolerance_m {} must be finite and positive", options.weld_tolerance_m));
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) Fail(path, "no such file");
  if (!std::filesystem::is_regular_file(status)) Fail(path, "not a regular file");

  LoadedMesh result;
  result.format = LowerExtension(path);
  // A fresh importer per call: Assimp::Importer is not thread safe, separate instances are.
  Assimp::Importer importer;
  if (result.format.empty() || !importer.IsExtensionSupported("." + result.format)) {
    Fail(path, fmt::format("unsupported mesh format '{}'", result.format));
  }
  // Keep coordinates in the file's own axes: no rotation of a Z_UP COLLADA file to Y-up. A
  // COLLADA <unit meter="…"> is applied by assimp (5.2), so such files arrive in metres and
  // options.scale multiplies on top. PreTransformVertices bakes node transforms into the
  // vertices; assimp's JoinIdenticalVertices is not used, WeldVertices welds by position below.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (scene == nullptr) Fail(path, fmt::format("cannot read: {}", importer.GetErrorString()));

  haptics::TriangleMesh soup;
  AppendScene(*scene, &soup, &result.file_vertices);
  if (soup.triangles.empty()) Fail(path, "the file holds no triangles");
  for (std::size_t i = 0; i < soup.vertices.size(); ++i) {
    haptics::Vec3& p = soup.vertices[i];
    if (!p.allFinite()) Fail(path, fmt::format("vertex {} is not finite ({}, {}, {})", i, p.x(), p.y(), p.z()));
    p = p.cwiseProduct(s);
    if (!p.allFinite()) Fail(path, fmt::format("vertex {} is not finite after scaling", i));
  }
  try {
    result.mesh = haptics::WeldVertices(soup, options.weld_tolerance_m);
  } catch (const std::invalid_argument& e) {
    Fail(path, e.what());
  }
  if (result.mesh.triangles.empty()) Fail(path, "every triangle is degenerate after welding");
  result.topology = haptics::AnalyzeTopology(result.mesh);
  return result;
}

}  // namespace hapnav::sim
