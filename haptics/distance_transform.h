#pragma once
// Exact Euclidean distance transforms of binary voxel masks (DESIGN §5).
//
// Separable, linear time: one exact 1D scan along x, then the lower envelope of parabolas
// along y and z (Felzenszwalb & Huttenlocher, "Distance Transforms of Sampled Functions",
// Theory of Computing 8, 2012). Anisotropic spacing is exact: each 1D pass uses its own axis
// spacing. All grids are stored x-fastest: linear index i + nx·(j + ny·k).

#include <cstdint>
#include <vector>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// For every voxel centre, the squared Euclidean distance (m²) to the nearest feature voxel
/// centre (0 on a feature voxel, +∞ everywhere when there is no feature at all):
///   D(p) = min_{q feature} Σ_a (s_a (p_a − q_a))²        with s = spacing_m.
/// Exact up to the rounding of the products (no chamfer or vector-propagation approximation).
/// `is_feature` is non-zero on features and holds dims.x·dims.y·dims.z entries.
/// Throws std::invalid_argument when a dimension is < 1, a spacing is not finite and positive,
/// or is_feature has the wrong size.
std::vector<double> SquaredDistanceToFeatures(const std::vector<std::uint8_t>& is_feature, const Index3& dims,
                                              const Vec3& spacing_m);

/// Signed distance φ (m) at voxel centres, negative inside, whose zero level lies half-way
/// between inside and outside voxel centres:
///   outside voxel:  φ = d(p, nearest inside centre)  − h/2
///   inside voxel:   φ = −(d(p, nearest outside centre) − h/2)
/// with h = min(spacing_m). On an isotropic grid the zero level is half-way along every axis,
/// i.e. on the faces of the voxel cubes. On an anisotropic grid it is half-way along the finest
/// axis only: across a face normal to a coarser axis s_a > h the two neighbours read
/// ±(s_a − h/2), so the zero level stays at the cube face only along the finest axis.
/// `inside` is non-zero on inside voxels, same size and storage order as for
/// SquaredDistanceToFeatures.
/// The result has no sentinel values: a mask without any inside voxel, or without any outside
/// voxel, has no surface in the grid, and the function throws std::invalid_argument
/// ("mask has no inside voxel" / "mask has no outside voxel") instead of returning ±∞.
/// Callers that pad the mask with at least one outside layer (VoxelDistanceField does) and
/// check it is non-empty never see these. Also throws as SquaredDistanceToFeatures does.
std::vector<float> SignedDistanceFromMask(const std::vector<std::uint8_t>& inside, const Index3& dims,
                                          const Vec3& spacing_m);

/// As SignedDistanceFromMask, writing φ of voxel v to out[v · stride] instead (e.g. into
/// interleaved storage; nothing else of `out` is touched). `out` must hold at least
/// (voxel count − 1) · stride + 1 floats; stride ≥ 1. Throws as SignedDistanceFromMask, before
/// writing anything.
void SignedDistanceFromMaskInto(const std::vector<std::uint8_t>& inside, const Index3& dims, const Vec3& spacing_m,
                                float* out, std::size_t stride);

}  // namespace hapnav::haptics
