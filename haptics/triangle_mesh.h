#pragma once
// Indexed triangle meshes: the surface form of tissue and tools (loaded by sim/, voxelised here).

#include <cstddef>
#include <string_view>
#include <vector>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// An indexed triangle mesh, vertices in metres in the frame the caller names (e.g. mesh_W).
/// Each triangle lists three vertex indices counter-clockwise seen from outside, so the normal
/// (v1 − v0) × (v2 − v0) points outward. Functions taking a mesh throw std::invalid_argument when
/// a triangle references a vertex out of range or a vertex is not finite.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

/// Throws std::invalid_argument, naming `function`, the triangle and the index, when a triangle
/// references a vertex out of range, or naming the vertex when one is not finite.
void ValidateMesh(const TriangleMesh& mesh, std::string_view function);

/// Axis-aligned bounds of all vertices (referenced or not), in the mesh's frame.
/// Throws std::invalid_argument when the mesh has no vertices or a vertex is not finite.
Box3 MeshBounds(const TriangleMesh& mesh);

/// Edge-use report of a mesh. An undirected edge is *boundary* when one triangle uses it,
/// *non-manifold* when more than two do, *misoriented* when exactly two use it in the same
/// direction. A triangle is *degenerate* when it repeats a vertex index or its area is at most
/// 1e-12 × (longest edge)² (collinear up to rounding). Triangles repeating an index contribute no
/// edges; other degenerate triangles count like any triangle.
struct MeshTopology {
  std::size_t boundary_edges = 0;
  std::size_t nonmanifold_edges = 0;
  std::size_t misoriented_edges = 0;
  std::size_t degenerate_triangles = 0;
  /// Closed, 2-manifold, consistently oriented: every undirected edge is used by exactly two
  /// triangles in opposite directions. Degenerate triangles do not affect this.
  bool watertight() const { return boundary_edges == 0 && nonmanifold_edges == 0 && misoriented_edges == 0; }
};

/// Edge and triangle report of `mesh` (O(T log T)). Throws std::invalid_argument on a vertex
/// index out of range.
MeshTopology AnalyzeTopology(const TriangleMesh& mesh);

/// Enclosed volume (m³) by the divergence theorem, V = Σ (v0 − c)·((v1 − c) × (v2 − c)) / 6 with c
/// the bounds centre (for precision); positive for outward orientation. Exact for a closed mesh;
/// for an open one the value depends on c and means little. 0 for a mesh without triangles.
double SignedVolume(const TriangleMesh& mesh);

/// Merges vertices by position (STL soups arrive unwelded, docs/design.md §12). Vertices are visited in
/// index order; each one joins the lowest-index earlier representative within `tolerance_m`
/// (Euclidean), else becomes a representative itself, keeping its position. Neighbours are found
/// by hashing onto a grid of cell `tolerance_m` (27 cells), so the result is deterministic and
/// expected linear time. Triangles that repeat a vertex after merging are dropped; vertices no
/// kept triangle uses are removed; the kept vertices stay in index order.
/// Throws std::invalid_argument when `tolerance_m` is not finite and positive, when a coordinate
/// divided by it does not fit the grid (|p| / tolerance ≥ 2⁶²), or on an invalid mesh.
TriangleMesh WeldVertices(const TriangleMesh& mesh, double tolerance_m);

/// The mesh with every vertex mapped by X_AB (mesh given in B, result in A). Triangles unchanged.
TriangleMesh TransformMesh(const TriangleMesh& mesh_B, const Pose& X_AB);

/// Closed, outward, welded meshes for tests and simple tools (metres). All vertices lie on the
/// exact surface, so the meshes are inscribed polyhedra. Throw std::invalid_argument on
/// non-finite or non-positive sizes or too few segments.
/// Box centred at the origin: 8 vertices, 12 triangles.
TriangleMesh MakeBoxMesh(const Vec3& half_extents);
/// UV sphere centred at the origin with poles on ±z: `slices` ≥ 3 around z, `stacks` ≥ 2 from
/// pole to pole; 2 + slices·(stacks − 1) vertices, 2·slices·(stacks − 1) triangles.
TriangleMesh MakeUvSphereMesh(double radius, int slices, int stacks);
/// Capped cylinder along +z from z = 0 to z = length, `slices` ≥ 3; 2·slices + 2 vertices
/// (the cap centres included), 4·slices triangles.
TriangleMesh MakeCylinderMesh(double radius, double length, int slices);

}  // namespace hapnav::haptics
