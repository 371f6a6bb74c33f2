#include "haptics/surface_extraction.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace hapnav::haptics {
namespace {

using Int3 = std::array<std::int64_t, 3>;

// The 6 Kuhn tetrahedra of a unit cube: paths 0 → e_a → e_a + e_b → (1,1,1) over permutations.
constexpr std::array<std::array<int, 3>, 6> kAxisOrders = {
    {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

class Extractor {
 public:
  Extractor(const LabelVolume& volume, const std::vector<std::uint8_t>& inside)
      : volume_(volume), n_{volume.dims().x() + 2LL, volume.dims().y() + 2LL, volume.dims().z() + 2LL} {
    mask_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), 0);
    const Index3& d = volume.dims();
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i)
          if (inside[volume.LinearIndex(Index3(i, j, k))] != 0) mask_[Linear({i + 1, j + 1, k + 1})] = 1;
    const Mat3 index_to_world = volume.X_WV().linear() * volume.direction() * volume.spacing().asDiagonal();
    flip_ = index_to_world.determinant() < 0.0;
  }

  TriangleMesh Run() {
    for (std::int64_t k = 0; k + 1 < n_[2]; ++k)
      for (std::int64_t j = 0; j + 1 < n_[1]; ++j)
        for (std::int64_t i = 0; i + 1 < n_[0]; ++i) Cube({i, j, k});
    return std::move(mesh_);
  }

 private:
  std::size_t Linear(const Int3& p) const { return static_cast<std::size_t>(p[0] + n_[0] * (p[1] + n_[1] * p[2])); }
  bool In(const Int3& p) const { return mask_[Linear(p)] != 0; }

  void Cube(const Int3& c) {
    bool any_in = false, any_out = false;
    for (int b = 0; b < 8; ++b) {
      (In({c[0] + (b & 1), c[1] + ((b >> 1) & 1), c[2] + ((b >> 2) & 1)}) ? any_in : any_out) = true;
    }
    if (!any_in || !any_out) return;
    for (const auto& order : kAxisOrders) {
      std::array<Int3, 4> v{c, c, c, c};
      for (int s = 0; s < 3; ++s) {
        v[s + 1] = v[s];
        ++v[s + 1][order[s]];
      }
      Tetrahedron(v);
    }
  }

  void Tetrahedron(const std::array<Int3, 4>& v) {
    std::array<int, 4> in{}, out{};
    int n_in = 0, n_out = 0;
    for (int t = 0; t < 4; ++t) (In(v[t]) ? in[n_in++] : out[n_out++]) = t;
    if (n_in == 0 || n_out == 0) return;
    // Twice the direction from the inside centroid to the outside one, scaled to stay integer.
    Int3 dir{};
    for (int a = 0; a < 3; ++a) {
      std::int64_t sum_in = 0, sum_out = 0;
      for (int t = 0; t < n_in; ++t) sum_in += v[in[t]][a];
      for (int t = 0; t < n_out; ++t) sum_out += v[out[t]][a];
      dir[a] = n_in * sum_out - n_out * sum_in;
    }
    if (n_in == 1 || n_out == 1) {
      const bool single_in = n_in == 1;
      const int apex = single_in ? in[0] : out[0];
      const std::array<int, 4>& rest = single_in ? out : in;
      Triangle({v[apex], v[rest[0]]}, {v[apex], v[rest[1]]}, {v[apex], v[rest[2]]}, dir);
    } else {
      // Quad through the edges a–c, a–d, b–d, b–c (a, b inside; c, d outside), split in two.
      const Int3 &a = v[in[0]], &b = v[in[1]], &c = v[out[0]], &d = v[out[1]];
      Triangle({a, c}, {a, d}, {b, d}, dir);
      Triangle({a, c}, {b, d}, {b, c}, dir);
    }
  }

  using Edge = std::pair<Int3, Int3>;

  // Emits the triangle through the midpoints of three edges, wound so its normal follows `dir`
  // (inside → outside) and then flipped if the index → world map reflects. Exact integer test:
  // the doubled midpoints are integers.
  void Triangle(const Edge& e0, const Edge& e1, const Edge& e2, const Int3& dir) {
    const Int3 m0 = Doubled(e0), m1 = Doubled(e1), m2 = Doubled(e2);
    Int3 u{}, w{};
    for (int a = 0; a < 3; ++a) {
      u[a] = m1[a] - m0[a];
      w[a] = m2[a] - m0[a];
    }
    const Int3 normal{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const bool along = normal[0] * dir[0] + normal[1] * dir[1] + normal[2] * dir[2] > 0;
    const int i0 = Vertex(e0), i1 = Vertex(e1), i2 = Vertex(e2);
    if (along != flip_) {
      mesh_.triangles.emplace_back(i0, i1, i2);
    } else {
      mesh_.triangles.emplace_back(i0, i2, i1);
    }
  }

  static Int3 Doubled(const Edge& e) {
    return {e.first[0] + e.second[0], e.first[1] + e.second[1], e.first[2] + e.second[2]};
  }

  // One vertex per lattice edge: Kuhn edges are monotone, so (componentwise min, |difference|
  // bits) names the edge uniquely.
  int Vertex(const Edge& e) {
    Int3 lo{};
    std::uint64_t bits = 0;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(e.first[a], e.second[a]);
      if (e.first[a] != e.second[a]) bits |= 1u << a;
    }
    const std::uint64_t key = static_cast<std::uint64_t>(Linear(lo)) * 8 + bits;
    const auto [it, inserted] = vertex_of_edge_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      const Int3 m = Doubled(e);
      // Padded index → volume index: shift by one voxel.
      const Vec3 ijk(0.5 * static_cast<double>(m[0]) - 1.0, 0.5 * static_cast<double>(m[1]) - 1.0,
                     0.5 * static_cast<double>(m[2]) - 1.0);
      mesh_.vertices.push_back(volume_.IndexToWorld(ijk));
    }
    return it->second;
  }

  const LabelVolume& volume_;
  Int3 n_;
  std::vector<std::uint8_t> mask_;
  bool flip_ = false;
  std::unordered_map<std::uint64_t, int> vertex_of_edge_;
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh ExtractSurface(const LabelVolume& volume, const std::vector<std::uint8_t>& inside_mask) {
  if (inside_mask.size() != volume.voxel_count()) {
    throw std::invalid_argument("ExtractSurface: inside_mask has " + std::to_string(inside_mask.size()) +
                                " entries, the volume " + std::to_string(volume.voxel_count()) + " voxels");
  }
  return Extractor(volume, inside_mask).Run();
}

TriangleMesh ExtractObjectSurface(const LabelVolume& volume, const ObjectMap& objects, int object_id) {
  if (object_id < 1 || static_cast<std::size_t>(object_id) > objects.objects.size()) {
    throw std::invalid_argument("ExtractObjectSurface: object id " + std::to_string(object_id) + " not in [1, " +
                                std::to_string(objects.objects.size()) + "]");
  }
  const int layer = objects.object(object_id).layer;
  if (layer < 0 || layer >= objects.layer_count() || objects.layer_objects(layer).size() != volume.voxel_count()) {
    throw std::invalid_argument("ExtractObjectSurface: object map's layer " + std::to_string(layer) +
                                " does not cover the volume's " + std::to_string(volume.voxel_count()) + " voxels");
  }
  const std::vector<int>& ids = objects.layer_objects(layer);
  std::vector<std::uint8_t> mask(volume.voxel_count());
  for (std::size_t v = 0; v < mask.size(); ++v) mask[v] = ids[v] == object_id ? 1 : 0;
  return ExtractSurface(volume, mask);
}

}  // namespace hapnav::haptics
