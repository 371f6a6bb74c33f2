#pragma once
// Voxel set → closed triangle surface (tissue colliders from a label volume when no mesh is given).

#include <cstdint>
#include <vector>

#include "haptics/connected_objects.h"
#include "haptics/label_volume.h"
#include "haptics/triangle_mesh.h"

namespace hapnav::haptics {

/// The boundary of the voxels whose `inside_mask` entry is non-zero (same storage order as
/// LabelVolume::labels()), as a welded, watertight (AnalyzeTopology(...).watertight()), outward
/// oriented triangle mesh in WORLD coordinates (metres, through LabelVolume::IndexToWorld, so the
/// direction matrix, spacing and X_WV are honoured; winding is flipped when the index → world map
/// reflects, so normals always point out of the voxel set).
///
/// Method: marching tetrahedra on the binary mask padded by one outside voxel, each grid cube
/// split into the 6 Kuhn tetrahedra around its (0,0,0)–(1,1,1) diagonal (the same split in every
/// cube, so neighbouring cubes agree on their shared faces). With values 0/1 and iso level ½ every
/// vertex is the midpoint of a tetrahedron edge joining an inside and an outside voxel centre,
/// so the surface lies half-way between inside and outside centres (as hapnav's distance fields)
/// and is a closed 2-manifold by construction; one vertex per such edge, none repeated.
/// Voxels face-, edge- or corner-adjacent may join into one surface depending on the split.
/// A single voxel gives 14 vertices, 24 triangles and half the voxel's volume.
/// An empty mask gives an empty mesh. Cost O(voxels + triangles), memory one byte per padded
/// voxel plus a hash map over the surface vertices.
/// Throws std::invalid_argument when inside_mask.size() != volume.voxel_count().
TriangleMesh ExtractSurface(const LabelVolume& volume, const std::vector<std::uint8_t>& inside_mask);

/// ExtractSurface of the voxels of one object of `objects` (FindObjects(volume), in the object's
/// layer). Throws std::invalid_argument when `object_id` is not in [1, objects.objects.size()] or
/// the object's layer does not match the volume's voxel count.
TriangleMesh ExtractObjectSurface(const LabelVolume& volume, const ObjectMap& objects, int object_id);

}  // namespace hapnav::haptics
