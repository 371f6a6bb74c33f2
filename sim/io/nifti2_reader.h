#pragma once
// Reads NIfTI-2 volumes through Debian's nifticlib (ITK 5.2 reads only NIfTI-1) (docs/design.md §3, §10).

#include <filesystem>
#include <vector>

#include "haptics/geometry_types.h"

namespace hapnav::sim {

/// True when the file starts with a NIfTI-2 header: sizeof_hdr (its first 4 bytes) is 540 in
/// either byte order, read through zlib, so raw and gzip files alike. Judged by content only,
/// never by the name; false for a missing or unreadable file and for anything else (NIfTI-1 says
/// 348).
bool IsNifti2File(const std::filesystem::path& path);

/// A NIfTI-2 volume in hapnav's terms, before its voxels become labels.
struct Nifti2Volume {
  /// The integer voxel types a label volume accepts, as NIfTI names them (DT_INT8 … DT_UINT64).
  enum class Component { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kInt64, kUInt64 };

  haptics::Index3 dims;     ///< voxels along i, j, k (each ≥ 1)
  haptics::Vec3 origin_m;   ///< centre of voxel (0, 0, 0) in the volume frame V (LPS), metres
  haptics::Vec3 spacing_m;  ///< voxel size along i, j, k, metres (> 0)
  haptics::Mat3 direction;  ///< columns: unit i, j, k axes in V (LPS); orthonormal within 1e-4
  Component component = Component::kUInt8;
  std::vector<char> voxels;  ///< dims.prod() values of `component`, native byte order, i fastest
};

/// Reads a NIfTI-2 file (.nii, .nii.gz, or a .hdr/.img pair) whose voxels are integer labels.
///
/// Geometry, chosen the way ITK 5.2 chooses for NIfTI-1 (checked against ITK in the tests), so a
/// volume loads the same from either version of the format:
///   - the sform (srow_x/y/z) when sform_code > 0, it is a rotation times the pixdim scaling
///     (columns' lengths within 1e-3 of pixdim[1..3], unit columns orthonormal within 1e-4), and
///     either qform_code = 0 or sform_code = 1 (SCANNER_ANAT);
///   - else the qform (quaternion, qoffset, pixdim, qfac) when qform_code > 0;
///   - else, both codes 0: origin 0, identity direction, spacing pixdim[1..3] (NIfTI's "method 1";
///     ITK does not flip it to LPS since it has no orientation).
/// NIfTI's world is RAS; V is LPS: the first two rows of the chosen index-to-world affine are
/// negated. Spacing is the length of each affine column, direction the unit columns, origin the
/// translation. Lengths are in the file's `xyzt_units` (metre, mm, micron; 0 = unknown means mm,
/// the medical convention, as ITK does) and are converted to metres. Byte order is either
/// (nifticlib swaps header and voxels).
///
/// Throws VolumeLoadError (naming the file) when the header is truncated, its magic is not
/// NIfTI-2's, the name has no extension nifticlib can open (.nii, .nii.gz, .hdr), the image is not
/// 3D (dimensions beyond the third must be 1), the datatype is not an integer type (float,
/// complex, RGB: "labels must be integers"), the data are scaled (scl_slope ≠ 0 and not the
/// identity: ITK would report float), pixdim[1..3] is not positive, the spatial unit code is not
/// one of NIfTI's lengths, there is an sform only and it is not a rotation times pixdim (ITK 5.2
/// refuses that too), the volume has more than 2^31 voxels, or the voxel data are truncated or
/// corrupt.
Nifti2Volume ReadNifti2Volume(const std::filesystem::path& path);

}  // namespace hapnav::sim
