#pragma once
// Objects of a label volume: connected components of equally labelled voxels (DESIGN §4).

#include <cstddef>
#include <vector>

#include "haptics/label_volume.h"

namespace hapnav::haptics {

enum class Connectivity { k6 = 6, k26 = 26 };

/// One connected component of voxels sharing a non-zero label.
struct VolumeObject {
  int id = 0;             ///< 1-based, stable: objects are numbered in scan order of their first voxel
  Label label = 0;        ///< the label value all its voxels carry
  std::size_t voxel_count = 0;
  Index3 min_index = Index3::Zero();  ///< inclusive index bounds of its voxels
  Index3 max_index = Index3::Zero();
};

/// All objects of a volume and, per voxel, the id of the object it belongs to (0 = background).
struct ObjectMap {
  std::vector<VolumeObject> objects;      ///< objects[id - 1] has that id
  std::vector<int> object_of_voxel;       ///< same storage order as LabelVolume::labels()
  const VolumeObject& object(int id) const { return objects.at(static_cast<std::size_t>(id - 1)); }
};

/// Connected components of every non-zero label. Linear time in the voxel count.
ObjectMap FindObjects(const LabelVolume& volume, Connectivity connectivity = Connectivity::k6);

}  // namespace hapnav::haptics
