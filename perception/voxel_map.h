#pragma once
// The 2D–3D voxel map (paper §3-2, docs/design.md §8): each 2D region of a view linked to the 3D objects
// of a label volume whose surface its back-projected pixels meet.
//
// Per labelled pixel (u, v) with a surface (HasSurface(depth)): p_W = BackProjectPixel(camera, u,
// v, depth), c = volume.WorldToIndex(p_W) (continuous index, voxel centres at integers). The pixel
// meets the object of the voxel round(c) when that voxel is labelled. Otherwise — a surface point
// lies on the object's boundary, half in, half out, and the volume labels voxels by their centre —
// it meets the object of the labelled voxel whose centre is nearest to p_W (world metres; ties:
// the lower object id) within search_radius_voxel_diagonals · |spacing| of it. Why 1.5 diagonals:
// a point on a locally flat surface lies in the cell spanned by 8 voxel centres, at least one of
// them on the inside, so an inside centre lies within one diagonal √(sx² + sy² + sz²); the other
// half diagonal covers curvature below the voxel size, mesh-vs-voxel faceting and depth rounding
// (≲ 1 µm, offscreen_renderer.h). Points farther than that from every object are empty space (a
// mis-registration or an unmodelled surface; pnp_registration.h).

#include <vector>

#include <opencv2/core.hpp>

#include "haptics/connected_objects.h"
#include "haptics/label_volume.h"
#include "perception/pinhole_camera.h"
#include "perception/region_map.h"

namespace hapnav::perception {

struct VoxelMapConfig {
  /// Search radius for the nearest labelled voxel, in voxel diagonals |spacing| (finite, ≥ 0;
  /// 0 = only the voxel containing the point). See the file comment for 1.5.
  double search_radius_voxel_diagonals = 1.5;

  /// Throws std::invalid_argument "VoxelMapConfig: search_radius_voxel_diagonals must be finite
  /// and >= 0, got VALUE".
  void Validate() const;
};

/// One object met by a region's pixels.
struct ObjectSupport {
  int object_id = 0;    ///< haptics::ObjectMap id, ≥ 1
  int pixel_count = 0;  ///< pixels of the region whose surface point meets it, ≥ 1
  bool operator==(const ObjectSupport&) const = default;
};

/// What one 2D region meets in 3D.
struct RegionLink {
  int region_id = 0;           ///< RegionMap id, 1..N
  int pixel_count = 0;         ///< all pixels of the region
  int no_depth_pixels = 0;     ///< pixels without a surface in `depth` (not back-projected)
  int empty_space_pixels = 0;  ///< pixels with a surface that meets no object
  int object_pixels = 0;       ///< pixels meeting some object: the sum of `objects`' counts
  /// Objects met, by pixel_count descending, ties by object_id ascending (deterministic).
  std::vector<ObjectSupport> objects;
  bool operator==(const RegionLink&) const = default;
};

/// The 2D map of a view with, per region, the objects behind it.
struct VoxelMap {
  RegionMap regions;              ///< the 2D map (its labels share the caller's buffer)
  std::vector<RegionLink> links;  ///< links[i].region_id == i + 1
  int object_count = 0;           ///< objects in the ObjectMap the map was built against

  /// Throws std::out_of_range for an id outside [1, N].
  const RegionLink& link(int region_id) const;
};

/// Builds the map. `depth_m` CV_32FC1 z_C metres (0, NaN or inf = no surface) of the labels' size;
/// `camera` the view's camera (its intrinsics' size must equal the image size); `volume` placed in
/// the world by its X_WV; `objects` = haptics::FindObjects(volume) (every layer of
/// volume.voxel_count() entries; where segments overlap, a voxel stands for the object of its
/// lowest layer, ObjectMap::FirstObjectAt). Cost: one back-projection per pixel plus, for pixels whose voxel
/// is unlabelled, a scan of the voxels within the search radius.
/// Throws std::invalid_argument (naming "BuildVoxelMap" and the value) for wrong image types or
/// sizes, a camera size that differs, an object map that does not fit the volume, an object id
/// out of range, or an invalid config (VoxelMapConfig::Validate).
VoxelMap BuildVoxelMap(const RegionMap& regions, const cv::Mat& depth_m, const PinholeCamera& camera,
                       const haptics::LabelVolume& volume, const haptics::ObjectMap& objects,
                       const VoxelMapConfig& config = {});

}  // namespace hapnav::perception
