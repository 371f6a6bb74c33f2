#pragma once
// Taubin's λ|μ smoothing of a triangle mesh (G. Taubin, "A signal processing approach to fair
// surface design", SIGGRAPH 1995), for display only: the surfaces extracted from a label volume
// (haptics/surface_extraction.h) are terraced at the voxel size, and drawn as they are every
// terrace shades as a stripe of its own, which a colour rule that sees lightness (CIELAB ΔE,
// region_labeler.h) splits into regions. Colliders and distance fields keep the voxel surface.
//
// Each pass moves every vertex p toward the mean of its 1-ring neighbours m(p) twice:
//   p ← p + λ·(m(p) − p), then p ← p + μ·(m(p) − p),   λ = 0.5, μ = −0.53
// (uniform umbrella weights, all vertices at once). The pair passes low frequencies (wavelengths
// of many edges: the tissue's shape) with almost no shrinkage and damps high ones (the terraces,
// a few edges long). Topology, triangles and vertex count are unchanged; vertices with no
// neighbour stay put. O(passes · (V + T)).

#include "haptics/triangle_mesh.h"

namespace hapnav::perception {

/// `mesh` after `passes` λ|μ passes (≥ 0; 0 returns it unchanged). Throws std::invalid_argument
/// for a negative pass count or a triangle index outside the vertices.
haptics::TriangleMesh TaubinSmooth(haptics::TriangleMesh mesh, int passes);

}  // namespace hapnav::perception
