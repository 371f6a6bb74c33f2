#pragma once
// Closed tube meshes swept along a polyline: nerves and vessels of the synthetic anatomy.

#include <vector>

#include "haptics/triangle_mesh.h"

namespace hapnav::haptics {

/// A tube of `radius_m` around the polyline `centre_W` (≥ 2 points, consecutive points distinct,
/// no turn sharper than 90° between segments), `sides` ≥ 3 vertices per ring, with a ring at every
/// polyline point (cross-sections turned by parallel transport, so the tube does not twist) and
/// hemispherical end caps of `cap_rings` ≥ 1 rings. The result is closed, welded and outward
/// (watertight). Throws std::invalid_argument naming the bad input.
TriangleMesh MakeTubeMesh(const std::vector<Vec3>& centre_W, double radius_m, int sides = 16, int cap_rings = 4);

/// A Catmull–Rom spline through `control_W` (≥ 2 points), sampled with `per_segment` points per
/// span: a smooth centre line for MakeTubeMesh.
std::vector<Vec3> SmoothCurve(const std::vector<Vec3>& control_W, int per_segment = 8);

}  // namespace hapnav::haptics
