#include "sim/io/mesh_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>

#include "sim/common/input_file.h"

namespace hapnav::sim {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& reason) {
  throw MeshLoadError(path, reason);
}

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Appends the triangles of every mesh under `node`, in the world of the file: each node's
// transform applied to its meshes and passed to its children (what aiProcess_PreTransformVertices
// does), polygons split into fans from their first corner (aiProcess_Triangulate; assimp's own
// steps abort on some corrupt files, so hapnav does both here), points and lines skipped. Throws
// MeshLoadError for an index past a mesh's vertices or a node tree deeper than kMaxNodeDepth.
constexpr int kMaxNodeDepth = 256;

void AppendNode(const std::filesystem::path& path, const aiScene& scene, const aiNode& node,
                const aiMatrix4x4& parent_to_file, int depth, haptics::TriangleMesh* out, std::size_t* file_vertices) {
  if (depth > kMaxNodeDepth) Fail(path, fmt::format("the scene's node tree is deeper than {}", kMaxNodeDepth));
  const aiMatrix4x4 node_to_file = parent_to_file * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    if (node.mMeshes[k] >= scene.mNumMeshes)
      Fail(path, fmt::format("node '{}' names mesh {} of {}", node.mName.C_Str(), node.mMeshes[k], scene.mNumMeshes));
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const int base = static_cast<int>(out->vertices.size());
    *file_vertices += mesh.mNumVertices;
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = node_to_file * mesh.mVertices[v];
      out->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      for (unsigned c = 0; c < face.mNumIndices; ++c) {
        if (face.mIndices[c] >= mesh.mNumVertices) {
          Fail(path, fmt::format("face {} of mesh {} uses vertex {} of {}", f, node.mMeshes[k], face.mIndices[c],
                                 mesh.mNumVertices));
        }
      }
      for (unsigned c = 2; c < face.mNumIndices; ++c) {
        out->triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                    base + static_cast<int>(face.mIndices[c - 1]),
                                    base + static_cast<int>(face.mIndices[c]));
      }
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNode(path, scene, *node.mChildren[c], node_to_file, depth + 1, out, file_vertices);
  }
}

// assimp 5.2's PLY reader never returns on a header without an `end_header` line (it keeps
// seeking for more header), and allocates whatever an `element` line declares: check both before
// it reads. Every element takes at least one byte of the file, so a count above the file's size
// is corrupt.
void CheckPlyHeader(const std::filesystem::path& path) {
  constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t read = 0;
  while (read < kMaxHeaderBytes && std::getline(in, line)) {
    read += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") return;
    std::istringstream words(line);
    std::string keyword, name, count_text, rest;
    if (!(words >> keyword) || keyword != "element") continue;
    words >> name >> count_text;
    std::uintmax_t count = 0;
    const bool digits = !count_text.empty() && count_text.find_first_not_of("0123456789") == std::string::npos &&
                        count_text.size() <= 19;
    if (digits) count = std::stoull(count_text);
    if (!digits || (words >> rest) || count > file_bytes) {
      Fail(path, fmt::format("the PLY header line '{}' declares more elements than the file's {} bytes can hold", line,
                             file_bytes));
    }
  }
  Fail(path, "the PLY header has no end_header line (within its first 64 KiB)");
}

}  // namespace

LoadedMesh LoadMesh(const std::filesystem::path& path, const MeshLoadConfig& options) {
  const haptics::Vec3& s = options.scale;
  if (!s.allFinite() || (s.array() <= 0.0).any()) {
    Fail(path, fmt::format("scale ({}, {}, {}) must be finite and positive", s.x(), s.y(), s.z()));
  }
  if (!std::isfinite(options.weld_tolerance_m) || options.weld_tolerance_m <= 0.0) {
    Fail(path, fmt::format("weld_tolerance_m {} must be finite and positive", options.weld_tolerance_m));
  }
  if (const auto problem = InputFileProblem(path)) Fail(path, *problem);

  LoadedMesh result;
  result.format = LowerExtension(path);
  // A fresh importer per call: Assimp::Importer is not thread safe, separate instances are.
  Assimp::Importer importer;
  if (result.format.empty() || !importer.IsExtensionSupported("." + result.format)) {
    Fail(path, fmt::format("unsupported mesh format '{}'", result.format));
  }
  // Keep coordinates in the file's own axes: no rotation of a Z_UP COLLADA file to Y-up. A
  // COLLADA <unit meter="…"> is applied by assimp (5.2), so such files arrive in metres and
  // options.scale multiplies on top. AppendNode bakes node transforms into the vertices;
  // assimp's JoinIdenticalVertices is not used, WeldVertices welds by position below.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  if (result.format == "ply") CheckPlyHeader(path);
  // ValidateDataStructure: a corrupt file (e.g. a face index past the vertices) fails the import
  // there; no other assimp step runs (they abort on some corrupt files).
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (scene == nullptr) Fail(path, fmt::format("cannot read: {}", importer.GetErrorString()));
  if (scene->mRootNode == nullptr) Fail(path, "the scene has no root node");

  haptics::TriangleMesh soup;
  AppendNode(path, *scene, *scene->mRootNode, aiMatrix4x4(), 0, &soup, &result.file_vertices);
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
