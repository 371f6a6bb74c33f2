#pragma once
// Closed triangle mesh → labelled voxels (tissue meshes become label volumes, docs/design.md §4–§5).

#include "haptics/label_volume.h"
#include "haptics/triangle_mesh.h"

namespace hapnav::haptics {

/// How VoxelizeMesh lays out its volume.
struct VoxelizeConfig {
  double voxel_size_m = 0.25e-3;  ///< isotropic spacing (m), finite and > 0
  double padding_m = 1e-3;        ///< voxel centres cover the mesh bounds grown by this (m), finite and ≥ 0
  Label label = 1;                ///< value written inside the mesh, non-zero

  /// Throws std::invalid_argument "VoxelizeConfig: FIELD must be RULE, got VALUE" for a value
  /// outside the ranges above.
  void Validate() const;
};

/// A new volume and the topology report of the mesh it came from. A mesh that is not watertight
/// still voxelises (by parity) — check `topology.watertight()` before trusting the result.
struct VoxelizeResult {
  LabelVolume volume;
  MeshTopology topology;
};

/// The most voxels VoxelizeMesh lays out: 512³.
inline constexpr double kMaxVoxelizeVoxels = 512.0 * 512.0 * 512.0;

/// The voxel counts per axis VoxelizeMesh lays out for a mesh with these bounds (m): the voxel
/// centres at spacing `voxel_size_m` cover the bounds grown by `padding_m`, n = ⌈extent / h⌉ + 1.
/// As doubles, so a mistake in units (10⁶ per axis) is counted without overflow. Lets a caller
/// see the size before building anything (`hapnav check`).
Vec3 VoxelizeLatticeDims(const Box3& bounds, double voxel_size_m, double padding_m);

/// Voxelises a closed mesh given in world coordinates into a new axis-aligned volume: identity
/// direction, X_WV identity, spacing `voxel_size_m`, dims and origin chosen so the voxel centres
/// cover MeshBounds(mesh_W) grown by `padding_m` (centred on the bounds). Voxels whose centre is
/// inside get `options.label`, the rest 0 (see VoxelizeMeshInto for the inside test).
/// Throws std::invalid_argument for an invalid config (VoxelizeConfig::Validate), a mesh without
/// triangles or an invalid one (ValidateMesh), or a volume that would exceed 512³ voxels (the
/// message gives the computed dims).
VoxelizeResult VoxelizeMesh(const TriangleMesh& mesh_W, const VoxelizeConfig& options = {});

/// Writes `label` into every voxel of `*volume` (any direction, spacing and X_WV) whose centre is
/// inside the mesh; other voxels are left as they are. Returns AnalyzeTopology(mesh_W).
///
/// Inside test: scanline parity along the volume's k axis, in continuous index space. For each
/// (i, j) column a ray parallel to k through (i + 1e-7·√2, j + 1e-7·√3) — a fixed irrational offset
/// so rays miss vertices and edges of meshes built on round coordinates — meets the triangles
/// binned by their (i, j) footprint; the crossings are sorted and voxel centres strictly between
/// crossings 2m and 2m + 1 are inside. Edge tests use a canonical endpoint order (lexicographic
/// in the projected plane, so unwelded soups work too) and break exact-zero ties by simulation of
/// simplicity, so a ray through a shared edge counts exactly one of its two triangles. Triangles
/// seen edge-on (zero projected area) are never crossed. An unpaired last crossing (open mesh)
/// is ignored.
/// The labelled point is therefore offset from the voxel centre by < 2.3e-7 voxel; a centre
/// within rounding (~1e-15 voxel) of a face crossed along k may fall either side.
/// Cost O(T + footprint cells + voxels written + crossings·log).
/// Throws std::invalid_argument when `volume` is null, `label` is 0, the mesh is invalid, or it
/// has 2³² triangles or more.
MeshTopology VoxelizeMeshInto(const TriangleMesh& mesh_W, Label label, LabelVolume* volume);

}  // namespace hapnav::haptics
