#include "haptics/connected_objects.h"

#include <climits>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace hapnav::haptics {
namespace {

// During the first pass object_of_voxel[v] holds −(parent + 1) of a union-find forest whose root
// is always the smallest linear index of its tree, i.e. the component's first voxel in scan order.
int Encode(std::size_t parent) { return -static_cast<int>(parent) - 1; }
std::size_t Decode(int code) { return static_cast<std::size_t>(-(code + 1)); }

std::size_t FindRoot(std::vector<int>& forest, std::size_t v) {
  while (true) {
    const std::size_t parent = Decode(forest[v]);
    if (parent == v) return v;
    const std::size_t grandparent = Decode(forest[parent]);
    forest[v] = Encode(grandparent);  // path halving
    v = grandparent;
  }
}

// The components of one layer's labels: appended to `objects` (ids continue from its size),
// `forest` receives the object id per voxel.
void FindLayerObjects(const Index3& dims, const std::vector<Label>& labels, int layer, Connectivity connectivity,
                      std::vector<VolumeObject>& objects, std::vector<int>& forest) {
  const auto contains = [&](const Index3& p) { return (p.array() >= 0).all() && (p.array() < dims.array()).all(); };
  const auto nx = static_cast<std::ptrdiff_t>(dims.x());
  const auto nxy = nx * static_cast<std::ptrdiff_t>(dims.y());

  // The neighbours visited before a voxel in scan order (13 of 26, or 3 of 6).
  Index3 offsets[13];
  std::ptrdiff_t linear_offsets[13];
  int offset_count = 0;
  for (int dz = -1; dz <= 0; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const std::ptrdiff_t step = dx + nx * dy + nxy * dz;
        const int nonzero = (dx != 0) + (dy != 0) + (dz != 0);
        if (step >= 0 || (connectivity == Connectivity::k6 && nonzero != 1)) continue;
        offsets[offset_count] = Index3(dx, dy, dz);
        linear_offsets[offset_count++] = step;
      }
    }
  }

  // Pass 1: union each voxel with its earlier same-label neighbours; the smaller root wins.
  forest.assign(labels.size(), 0);
  std::size_t v = 0;
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i, ++v) {
        const Label label = labels[v];
        if (label == 0) continue;
        forest[v] = Encode(v);
        std::size_t rv = v;  // current root of v's tree
        const bool interior = i > 0 && j > 0 && k > 0 && i + 1 < dims.x() && j + 1 < dims.y();
        for (int o = 0; o < offset_count; ++o) {
          if (!interior && !contains(Index3(i, j, k) + offsets[o])) continue;
          const auto w = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(v) + linear_offsets[o]);
          if (labels[w] != label) continue;
          const std::size_t rw = FindRoot(forest, w);
          if (rv < rw) {
            forest[rw] = Encode(rv);
          } else if (rw < rv) {
            forest[rv] = Encode(rw);
            rv = rw;
          }
        }
      }
    }
  }

  // Pass 2 in scan order: a root starts a new object. Parents always precede their children,
  // so any other voxel's parent already holds its (positive) object id.
  v = 0;
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i, ++v) {
        if (forest[v] == 0) continue;
        const std::size_t parent = Decode(forest[v]);
        const Index3 p(i, j, k);
        int id;
        if (parent == v) {
          if (objects.size() >= static_cast<std::size_t>(INT_MAX)) {
            throw std::invalid_argument("FindObjects: more than INT_MAX objects (object ids are int)");
          }
          id = static_cast<int>(objects.size()) + 1;
          VolumeObject object;
          object.id = id;
          object.label = labels[v];
          object.min_index = p;
          object.max_index = p;
          object.layer = layer;
          objects.push_back(object);
        } else {
          id = forest[parent];
        }
        forest[v] = id;
        VolumeObject& object = objects[static_cast<std::size_t>(id - 1)];
        ++object.voxel_count;
        object.min_index = object.min_index.cwiseMin(p);
        object.max_index = object.max_index.cwiseMax(p);
      }
    }
  }
}

void CheckVoxelCount(std::size_t count) {
  if (count > static_cast<std::size_t>(INT_MAX)) {
    throw std::invalid_argument("FindObjects: " + std::to_string(count) +
                                " voxels, more than INT_MAX (object ids are int)");
  }
}

}  // namespace

ObjectMap FindObjects(const LabelVolume& volume, Connectivity connectivity) {
  return FindObjects(volume, {}, connectivity);
}

ObjectMap FindObjects(const LabelVolume& volume, const std::vector<std::vector<Label>>& upper_layers,
                      Connectivity connectivity) {
  CheckVoxelCount(volume.voxel_count());
  for (std::size_t l = 0; l < upper_layers.size(); ++l) {
    if (upper_layers[l].size() != volume.voxel_count()) {
      throw std::invalid_argument("FindObjects: layer " + std::to_string(l + 1) + " has " +
                                  std::to_string(upper_layers[l].size()) + " voxels, the volume " +
                                  std::to_string(volume.voxel_count()));
    }
  }
  ObjectMap map;
  FindLayerObjects(volume.dims(), volume.labels(), 0, connectivity, map.objects, map.object_of_voxel);
  map.upper_layers.resize(upper_layers.size());
  for (std::size_t l = 0; l < upper_layers.size(); ++l) {
    FindLayerObjects(volume.dims(), upper_layers[l], static_cast<int>(l + 1), connectivity, map.objects,
                     map.upper_layers[l]);
  }
  return map;
}

}  // namespace hapnav::haptics
