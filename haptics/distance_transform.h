#pragma once
// Exact Euclidean distance transforms of binary voxel masks (docs/design.md §5).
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

/// Signed distance φ (m) at voxel centres to the surface of the inside voxels' union of cubes
/// (each voxel the box of its centre ± half a spacing per axis), negative inside:
///   outside voxel:  φ =  d(p, ∪ inside cubes)
///   inside voxel:   φ = −d(p, ∪ outside cubes)
/// exact for every spacing: the squared distance to a cube is Σ_a (s_a (|p_a − q_a| − ½)⁺)², a sum
/// of per-axis convex terms, so the same separable scheme gives its exact minimum (a lower
/// envelope of those terms instead of parabolas). Across a face normal to axis a the two
/// neighbours read ∓s_a/2, so the zero level of a linear interpolant lies on the cube faces along
/// every axis, coarse or fine; an edge or corner neighbour reads its true distance to the edge or
/// corner. No voxel reads 0: |φ| ≥ min(spacing_m)/2.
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
