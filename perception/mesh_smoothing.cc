#include "perception/mesh_smoothing.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hapnav::perception {

haptics::TriangleMesh TaubinSmooth(haptics::TriangleMesh mesh, int passes) {
  if (passes < 0) throw std::invalid_argument("TaubinSmooth: passes must be >= 0, got " + std::to_string(passes));
  const int n = static_cast<int>(mesh.vertices.size());
  // 1-ring neighbours, each once (CSR).
  std::vector<std::pair<int, int>> edges;
  edges.reserve(6 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a < 0 || b < 0 || a >= n || b >= n) {
        throw std::invalid_argument("TaubinSmooth: a triangle indexes vertex " + std::to_string(std::max(a, b)) +
                                    " of " + std::to_string(n));
      }
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& e : edges) ++start[static_cast<std::size_t>(e.first) + 1];
  for (int i = 0; i < n; ++i) start[static_cast<std::size_t>(i) + 1] += start[static_cast<std::size_t>(i)];

  std::vector<haptics::Vec3> next(mesh.vertices.size());
  auto step = [&](double factor) {
    for (int i = 0; i < n; ++i) {
      const int b = start[static_cast<std::size_t>(i)], e = start[static_cast<std::size_t>(i) + 1];
      const haptics::Vec3& p = mesh.vertices[static_cast<std::size_t>(i)];
      if (b == e) {
        next[static_cast<std::size_t>(i)] = p;
        continue;
      }
      haptics::Vec3 mean = haptics::Vec3::Zero();
      for (int k = b; k < e; ++k)
        mean += mesh.vertices[static_cast<std::size_t>(edges[static_cast<std::size_t>(k)].second)];
      mean /= static_cast<double>(e - b);
      next[static_cast<std::size_t>(i)] = p + factor * (mean - p);
    }
    std::swap(mesh.vertices, next);
  };
  for (int pass = 0; pass < passes; ++pass) {
    step(0.5);
    step(-0.53);
  }
  return mesh;
}

}  // namespace hapnav::perception
