#pragma once
// Objects of a label volume: connected components of equally labelled voxels (docs/design.md §4), in
// every layer of a layered segmentation (a voxel may belong to one object per layer).

#include <cstddef>
#include <vector>

#include "haptics/label_volume.h"

namespace hapnav::haptics {

enum class Connectivity { k6 = 6, k26 = 26 };

/// One connected component of voxels sharing a non-zero label.
struct VolumeObject {
  int id = 0;       ///< 1-based, stable: objects are numbered in scan order of their first voxel
  Label label = 0;  ///< the label value all its voxels carry
  std::size_t voxel_count = 0;
  Index3 min_index = Index3::Zero();  ///< inclusive index bounds of its voxels
  Index3 max_index = Index3::Zero();
  int layer = 0;  ///< the layer whose voxels it is (0 for a volume of one layer)
};

/// All objects of a volume and, per layer and voxel, the id of the object it belongs to in that
/// layer (0 = background). Objects of layer 0 come first, then those of layer 1, …
struct ObjectMap {
  std::vector<VolumeObject> objects;           ///< objects[id - 1] has that id
  std::vector<int> object_of_voxel;            ///< layer 0; same storage order as LabelVolume::labels()
  std::vector<std::vector<int>> upper_layers;  ///< layers 1, 2, …: same meaning and order as object_of_voxel
  const VolumeObject& object(int id) const { return objects.at(static_cast<std::size_t>(id - 1)); }
  int layer_count() const { return 1 + static_cast<int>(upper_layers.size()); }
  /// Per voxel, the object of `layer` (0 ≤ layer < layer_count()).
  const std::vector<int>& layer_objects(int layer) const {
    return layer == 0 ? object_of_voxel : upper_layers.at(static_cast<std::size_t>(layer - 1));
  }
  /// The object at voxel v of the lowest layer that has one there, 0 when none has.
  int FirstObjectAt(std::size_t v) const {
    if (object_of_voxel[v] != 0) return object_of_voxel[v];
    for (const std::vector<int>& layer : upper_layers) {
      if (layer[v] != 0) return layer[v];
    }
    return 0;
  }
};

/// Connected components of every non-zero label. Linear time in the voxel count.
ObjectMap FindObjects(const LabelVolume& volume, Connectivity connectivity = Connectivity::k6);

/// The same over a layered segmentation: `volume` is layer 0, `upper_layers[l - 1]` holds the
/// labels of layer l in the volume's storage order. Components never cross layers; ids run on
/// from layer to layer. Throws std::invalid_argument when a layer's size differs from the volume's.
ObjectMap FindObjects(const LabelVolume& volume, const std::vector<std::vector<Label>>& upper_layers,
                      Connectivity connectivity = Connectivity::k6);

}  // namespace hapnav::haptics
