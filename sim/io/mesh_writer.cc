#include "sim/io/mesh_writer.h"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

namespace hapnav::sim {

void WriteObj(const haptics::TriangleMesh& mesh, const std::string& object_name, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("WriteObj: cannot open " + file.string() + " for writing");
  out << "# hapnav mesh, metres\no " << object_name << '\n';
  for (const haptics::Vec3& v : mesh.vertices) out << fmt::format("v {:.9g} {:.9g} {:.9g}\n", v.x(), v.y(), v.z());
  for (const Eigen::Vector3i& t : mesh.triangles) out << fmt::format("f {} {} {}\n", t.x() + 1, t.y() + 1, t.z() + 1);
  out.flush();
  if (!out) throw std::runtime_error("WriteObj: writing " + file.string() + " failed");
}

}  // namespace hapnav::sim
