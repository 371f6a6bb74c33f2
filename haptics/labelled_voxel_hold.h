#pragma once
// Holding a field's zero level on its labelled voxels (docs/force-models.md, "What a voxel field
// guarantees", 2): where the trilinear interpolant of one exact sample per voxel rounds the
// region inward — at convex edges and corners, and at the end of a structure thinner than a
// coarse spacing — the field is lowered by a smooth offset just large enough that every point of
// the labelled voxels more than a stated depth from their boundary reads inside.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// Passes of the offset's dilation and of its smoothing (HoldLabelledVoxelsInside).
inline constexpr int kHoldOffsetPasses = 2;

/// Lowers `phi` (m, one sample per voxel centre of `dims`, x-fastest) by an offset c ≥ 0 so that
/// in every cell the trilinear interpolant reads ≤ −margin_m at every point of the union of the
/// `inside` voxels' cubes (centre ± half a spacing per axis, spacing `metric_spacing`, m) whose
/// Euclidean distance to the union's boundary is at least depth_m.
///
/// The points to hold: such a point's cube of half-size e = depth_m/√3 lies in the union (it is
/// inside the ball of radius depth_m), so they are a subset of the union eroded by that cube.
/// Within one cell (between 8 centres) the eroded union is a union of boxes whose vertices have,
/// per axis a, a cell fraction in {0, ½ − e/s_a, ½ + e/s_a, 1}, each in the octant of a labelled
/// corner voxel; a trilinear function's largest value over a box is at a vertex. So a cell C is
/// held when its ≤ 64 test points read ≤ −margin_m, and needs the offset
/// c_C = max(0, margin_m + the largest test reading) at its 8 corners (the interpolant of an
/// offset ≥ c_C at every corner is ≥ c_C everywhere in C).
///
/// The offset: m(v) = the largest c_C of the cells with corner v; then kHoldOffsetPasses passes of
/// a 3×3×3 maximum and as many of the separable [1 2 1]/4 filter. Each filtered value is an average
/// of maxima over neighbourhoods that all contain v, so c(v) ≥ m(v): every cell is held. The
/// offset is smooth over a few samples instead of a dip at each convex edge, so a convex object's
/// field stays convex-like along a ray (a stalk march's steps stay valid) and its slopes change
/// little; it is zero away from convex features (a flat face along the lattice keeps its exact
/// samples) and nearly uniform along a staircase (an oblique or curved surface is shifted
/// outward, not made bumpy). Every sample only goes down: the region grows (by about 0.3–0.45
/// of a spacing next to convex edges and corners, more at the end of a structure thinner than a
/// coarse spacing), it never shrinks, and labelled centres stay ≤ −h_min/2.
///
/// `inside` has phi's size; 0 ≤ depth_m < h_min/2; margin_m ≥ 0 (the caller's rounding of the
/// stored samples, so that the stored interpolant reads ≤ 0 too). Returns the largest offset (m).
double HoldLabelledVoxelsInside(const std::vector<std::uint8_t>& inside, const Index3& dims, const Vec3& metric_spacing,
                                double depth_m, double margin_m, std::vector<float>* phi);

}  // namespace hapnav::haptics
