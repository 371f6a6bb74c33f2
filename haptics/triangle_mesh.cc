#include "haptics/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

std::string Format(const Vec3& v) {
  std::ostringstream out;
  out << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return out.str();
}

std::string FormatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    // Large odd multipliers (from xxHash) spread neighbouring cells over the table.
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B185EBCA87ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

void AddQuad(TriangleMesh* mesh, int a, int b, int c, int d) {
  // a, b, c, d counter-clockwise seen from outside.
  mesh->triangles.emplace_back(a, b, c);
  mesh->triangles.emplace_back(a, c, d);
}

}  // namespace

void ValidateMesh(const TriangleMesh& mesh, std::string_view function) {
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.triangles[t][c];
      if (v < 0 || v >= n) {
        throw std::invalid_argument(std::string(function) + ": triangle " + std::to_string(t) + " references vertex " +
                                    std::to_string(v) + ", but the mesh has " + std::to_string(n) + " vertices");
      }
    }
  }
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      throw std::invalid_argument(std::string(function) + ": vertex " + std::to_string(v) +
                                  " is not finite: " + Format(mesh.vertices[v]));
    }
  }
}

Box3 MeshBounds(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) throw std::invalid_argument("MeshBounds: the mesh has no vertices");
  ValidateMesh(mesh, "MeshBounds");
  Box3 box{mesh.vertices.front(), mesh.vertices.front()};
  for (const Vec3& v : mesh.vertices) {
    box.lo = box.lo.cwiseMin(v);
    box.hi = box.hi.cwiseMax(v);
  }
  return box;
}

MeshTopology AnalyzeTopology(const TriangleMesh& mesh) {
  ValidateMesh(mesh, "AnalyzeTopology");
  MeshTopology topology;
  // One entry per directed edge use: key (min, max) in the high bits, direction in bit 0.
  std::vector<std::uint64_t> uses;
  uses.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3& b = mesh.vertices[tri[1]];
    const Vec3& c = mesh.vertices[tri[2]];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      ++topology.degenerate_triangles;
      continue;
    }
    const double longest_sq = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    // |(b − a) × (c − a)| is twice the area; relative threshold 1e-12 catches collinear-by-rounding.
    if ((b - a).cross(c - a).norm() <= 2e-12 * longest_sq) ++topology.degenerate_triangles;
    for (int e = 0; e < 3; ++e) {
      const auto from = static_cast<std::uint64_t>(tri[e]);
      const auto to = static_cast<std::uint64_t>(tri[(e + 1) % 3]);
      const std::uint64_t lo = std::min(from, to), hi = std::max(from, to);
      // Indices are < 2³¹, so lo·2³³ + hi·2 + bit fits in 64 bits.
      uses.push_back((lo << 33) | (hi << 1) | (from < to ? 0u : 1u));
    }
  }
  std::sort(uses.begin(), uses.end());
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    std::size_t forward = 0;
    while (j < uses.size() && (uses[j] >> 1) == (uses[i] >> 1)) {
      forward += (uses[j] & 1u) == 0 ? 1 : 0;
      ++j;
    }
    const std::size_t count = j - i;
    if (count == 1) {
      ++topology.boundary_edges;
    } else if (count > 2) {
      ++topology.nonmanifold_edges;
    } else if (forward != 1) {
      ++topology.misoriented_edges;
    }
    i = j;
  }
  return topology;
}

double SignedVolume(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return 0.0;
  const Box3 box = MeshBounds(mesh);
  const Vec3 c = 0.5 * (box.lo + box.hi);
  double six_volume = 0.0;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Vec3 a = mesh.vertices[tri[0]] - c;
    const Vec3 b = mesh.vertices[tri[1]] - c;
    const Vec3 d = mesh.vertices[tri[2]] - c;
    six_volume += a.dot(b.cross(d));
  }
  return six_volume / 6.0;
}

TriangleMesh WeldVertices(const TriangleMesh& mesh, double tolerance_m) {
  ConfigCheck("WeldVertices").Positive("tolerance_m", tolerance_m);
  ValidateMesh(mesh, "WeldVertices");
  constexpr double kMaxCell = 4.6e18;  // < 2⁶², so ±1 neighbours stay inside int64
  const std::size_t n = mesh.vertices.size();
  std::vector<int> representative(n);
  std::vector<int> next_in_cell(n, -1);  // chain of representatives sharing a cell
  std::unordered_map<CellKey, int, CellKeyHash> cell_head;
  cell_head.reserve(n);
  const double tolerance_sq = tolerance_m * tolerance_m;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3& p = mesh.vertices[v];
    const Vec3 scaled = (p / tolerance_m).array().floor();
    if ((scaled.cwiseAbs().array() >= kMaxCell).any()) {
      throw std::invalid_argument("WeldVertices: vertex " + std::to_string(v) + " at " + Format(p) +
                                  " is too far from the origin for tolerance " + FormatNumber(tolerance_m));
    }
    const CellKey key{static_cast<std::int64_t>(scaled.x()), static_cast<std::int64_t>(scaled.y()),
                      static_cast<std::int64_t>(scaled.z())};
    int best = -1;
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const auto it = cell_head.find(CellKey{key.x + dx, key.y + dy, key.z + dz});
          if (it == cell_head.end()) continue;
          for (int r = it->second; r >= 0; r = next_in_cell[static_cast<std::size_t>(r)]) {
            if ((best < 0 || r < best) &&
                (mesh.vertices[static_cast<std::size_t>(r)] - p).squaredNorm() <= tolerance_sq) {
              best = r;
            }
          }
        }
      }
    }
    if (best >= 0) {
      representative[v] = best;
    } else {
      representative[v] = static_cast<int>(v);
      auto [it, inserted] = cell_head.try_emplace(key, static_cast<int>(v));
      if (!inserted) {
        next_in_cell[v] = it->second;
        it->second = static_cast<int>(v);
      }
    }
  }

  TriangleMesh welded;
  std::vector<char> used(n, 0);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3i t(representative[static_cast<std::size_t>(tri[0])],
                            representative[static_cast<std::size_t>(tri[1])],
                            representative[static_cast<std::size_t>(tri[2])]);
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    welded.triangles.push_back(t);
    for (int c = 0; c < 3; ++c) used[static_cast<std::size_t>(t[c])] = 1;
  }
  std::vector<int> new_index(n, -1);
  for (std::size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    new_index[v] = static_cast<int>(welded.vertices.size());
    welded.vertices.push_back(mesh.vertices[v]);
  }
  for (Eigen::Vector3i& t : welded.triangles) {
    for (int c = 0; c < 3; ++c) t[c] = new_index[static_cast<std::size_t>(t[c])];
  }
  return welded;
}

TriangleMesh TransformMesh(const TriangleMesh& mesh_B, const Pose& X_AB) {
  TriangleMesh mesh_A;
  mesh_A.triangles = mesh_B.triangles;
  mesh_A.vertices.reserve(mesh_B.vertices.size());
  for (const Vec3& p_B : mesh_B.vertices) mesh_A.vertices.push_back(X_AB * p_B);
  return mesh_A;
}

TriangleMesh MakeBoxMesh(const Vec3& half_extents) {
  for (int a = 0; a < 3; ++a) ConfigCheck("MakeBoxMesh").Positive("each half extent", half_extents[a]);
  TriangleMesh mesh;
  // Vertex v has coordinate +h on axis a when bit a of v is set, −h otherwise.
  for (int v = 0; v < 8; ++v) {
    mesh.vertices.emplace_back((v & 1) ? half_extents.x() : -half_extents.x(),
                               (v & 2) ? half_extents.y() : -half_extents.y(),
                               (v & 4) ? half_extents.z() : -half_extents.z());
  }
  AddQuad(&mesh, 0, 4, 6, 2);  // −x
  AddQuad(&mesh, 1, 3, 7, 5);  // +x
  AddQuad(&mesh, 0, 1, 5, 4);  // −y
  AddQuad(&mesh, 2, 6, 7, 3);  // +y
  AddQuad(&mesh, 0, 2, 3, 1);  // −z
  AddQuad(&mesh, 4, 5, 7, 6);  // +z
  return mesh;
}

TriangleMesh MakeUvSphereMesh(double radius, int slices, int stacks) {
  ConfigCheck("MakeUvSphereMesh").Positive("radius", radius);
  if (slices < 3 || stacks < 2) {
    throw std::invalid_argument("MakeUvSphereMesh: need slices >= 3 and stacks >= 2, got slices " +
                                std::to_string(slices) + ", stacks " + std::to_string(stacks));
  }
  TriangleMesh mesh;
  const double pi = std::numbers::pi;
  mesh.vertices.emplace_back(0.0, 0.0, radius);  // north pole
  for (int s = 1; s < stacks; ++s) {
    const double theta = pi * s / stacks;
    for (int t = 0; t < slices; ++t) {
      const double phi = 2.0 * pi * t / slices;
      mesh.vertices.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                                 radius * std::cos(theta));
    }
  }
  mesh.vertices.emplace_back(0.0, 0.0, -radius);  // south pole
  const int south = static_cast<int>(mesh.vertices.size()) - 1;
  const auto ring = [slices](int s, int t) { return 1 + (s - 1) * slices + (t % slices); };
  for (int t = 0; t < slices; ++t) mesh.triangles.emplace_back(0, ring(1, t), ring(1, t + 1));
  for (int s = 1; s + 1 < stacks; ++s) {
    for (int t = 0; t < slices; ++t) AddQuad(&mesh, ring(s, t), ring(s + 1, t), ring(s + 1, t + 1), ring(s, t + 1));
  }
  for (int t = 0; t < slices; ++t) mesh.triangles.emplace_back(ring(stacks - 1, t), south, ring(stacks - 1, t + 1));
  return mesh;
}

TriangleMesh MakeCylinderMesh(double radius, double length, int slices) {
  ConfigCheck("MakeCylinderMesh").Positive("radius", radius);
  ConfigCheck("MakeCylinderMesh").Positive("length", length);
  if (slices < 3) {
    throw std::invalid_argument("MakeCylinderMesh: need slices >= 3, got " + std::to_string(slices));
  }
  TriangleMesh mesh;
  mesh.vertices.emplace_back(0.0, 0.0, 0.0);     // bottom cap centre
  mesh.vertices.emplace_back(0.0, 0.0, length);  // top cap centre
  for (int cap = 0; cap < 2; ++cap) {
    for (int t = 0; t < slices; ++t) {
      const double phi = 2.0 * std::numbers::pi * t / slices;
      mesh.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), cap ? length : 0.0);
    }
  }
  const auto bottom = [slices](int t) { return 2 + (t % slices); };
  const auto top = [slices](int t) { return 2 + slices + (t % slices); };
  for (int t = 0; t < slices; ++t) {
    mesh.triangles.emplace_back(0, bottom(t + 1), bottom(t));
    mesh.triangles.emplace_back(1, top(t), top(t + 1));
    AddQuad(&mesh, bottom(t), bottom(t + 1), top(t + 1), top(t));
  }
  return mesh;
}

}  // namespace hapnav::haptics
