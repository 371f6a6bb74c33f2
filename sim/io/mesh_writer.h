#pragma once
// Writes triangle meshes as Wavefront OBJ (text, metres, one object per file).

#include <filesystem>
#include <string>

#include "haptics/triangle_mesh.h"

namespace hapnav::sim {

/// Writes `mesh` with a fixed number format (%.9g), so equal meshes give equal bytes. Throws
/// std::runtime_error naming the file when it cannot be written.
void WriteObj(const haptics::TriangleMesh& mesh, const std::string& object_name, const std::filesystem::path& file);

}  // namespace hapnav::sim
