#pragma once
// Surface meshes from files (STL, OBJ, PLY, DAE and the other formats assimp reads), for tissue
// colliders, robot link geometry and rendering.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "haptics/triangle_mesh.h"
#include "sim/common/input_error.h"

namespace hapnav::sim {

/// A file that cannot be loaded: what() is "LoadMesh: FILE: reason" (bad input: exit status 2).
class MeshLoadError : public InputError {
 public:
  MeshLoadError(const std::filesystem::path& file, const std::string& reason)
      : InputError(InputPlace{file, 0, 0, ""}, reason, "LoadMesh") {}
};

struct MeshLoadConfig {
  /// Multiplies every coordinate after loading: the file's unit in metres (1 for SI files such
  /// as URDF meshes, 1e-3 for meshes in millimetres). Per axis, as URDF's <mesh scale>.
  haptics::Vec3 scale = haptics::Vec3::Ones();
  /// Vertices closer than this after scaling (m) are welded into one (STL is a triangle soup).
  double weld_tolerance_m = 1e-9;
};

struct LoadedMesh {
  haptics::TriangleMesh mesh;      ///< all of the file's meshes merged, in the file's frame, scaled (m)
  haptics::MeshTopology topology;  ///< after welding; a non-watertight mesh is reported, not hidden
  std::size_t file_vertices = 0;   ///< vertex count as stored in the file, before welding
  std::string format;              ///< the file's extension, lower case
};

/// Loads and welds a mesh. assimp parses the file and validates its data structure
/// (aiProcess_ValidateDataStructure); hapnav then applies the node transforms and splits polygons
/// into fans itself (exact for convex polygons such as the quads of scanned meshes; a concave
/// n-gon would need ear clipping), since assimp 5.2's own steps for that abort on some corrupt
/// files. A PLY header is checked before assimp reads it (an `end_header` line; element counts
/// the file's size can hold), since assimp 5.2 hangs or allocates without bound otherwise.
/// Throws MeshLoadError naming the file for a path that is not a regular file (sim/common/input_file.h:
/// checked before it is opened), an unreadable file, an unsupported format,
/// a corrupt file (a face index past its mesh's vertices, a bad PLY header), a file without
/// triangles, non-finite coordinates, or a scale that is not finite and positive.
/// tests/sim/scenario/loader_fuzz_test.cc mutates valid files to hold it to that.
LoadedMesh LoadMesh(const std::filesystem::path& path, const MeshLoadConfig& options = {});

}  // namespace hapnav::sim
