#pragma once
// Satellite points on the tool's aura (paper §3-3, Fig. 4(a); docs/design.md §4).

#include <optional>
#include <string_view>
#include <vector>

#include "haptics/tool_shape.h"

namespace hapnav::haptics {

/// One satellite in the tool frame T.
struct Satellite {
  Vec3 p_T;     ///< position on the aura (m)
  Vec3 n_T;     ///< outward unit normal of the aura there
  Vec3 root_T;  ///< the point of the tool's own surface it stands on: p_T − aura·n_T
};

enum class LayoutKind {
  kCube26,     ///< the paper's 26 points: the 26 directions of the 3×3×3 neighbourhood
  kRings,      ///< rings along the side × points per ring, plus one point on each end cap
  kFibonacci,  ///< any N, area-uniform golden-angle spiral over the aura
  kSurface,    ///< as kFibonacci on the tool's own surface (aura 0)
  kTip,        ///< one point at the tool tip
};

std::string_view ToString(LayoutKind kind);
std::optional<LayoutKind> ParseLayoutKind(std::string_view name);

struct LayoutConfig {
  LayoutKind kind = LayoutKind::kCube26;
  double aura_m = 2e-3;  ///< δ: how far the satellites stand off the tool surface (ignored by kSurface)
  int count = 26;        ///< N for kFibonacci and kSurface
  int rings = 3;         ///< kRings: rings along the side (≥ 1)
  int per_ring = 8;      ///< kRings: points per ring (≥ 1)
};

/// A layout, realised for one tool.
struct SatelliteSet {
  LayoutKind kind = LayoutKind::kCube26;
  double aura_m = 0.0;
  std::vector<Satellite> points;
};

/// How many satellites MakeLayout places for `options` (26, rings·per_ring + 2, count or 1), as a
/// double so that counts past int (10⁵ × 10⁵ rings) are counted without overflow; for the memory
/// estimate made before the layout is (sim/common/memory_budget.h).
double LayoutSatelliteCount(const LayoutConfig& options);

/// Places the satellites. Layout rules (all on the aura profile of tool ⊕ ball(δ)):
///  - kCube26: for each d ∈ {−1,0,1}³ \ {0}, the aura's support point in direction d (ties resolve
///    to the face centre), normal d/|d|; so 8 points around the middle of the side, 9 on each end.
///  - kRings: rings at equal spacing over the side (staggered by half a step on odd rings), plus
///    the centres of both ends; N = rings·per_ring + 2.
///  - kFibonacci / kSurface: point k at the area fraction (k + ½)/N along the meridian and azimuth
///    k·π(3 − √5) — near uniform on any surface of revolution.
///  - kTip: the aura's lowest point on the axis, normal −z.
/// Throws std::invalid_argument naming the field for a bad tool, a negative or non-finite aura,
/// or counts < 1.
SatelliteSet MakeLayout(const ToolShape& tool, const LayoutConfig& options);

/// Most points a point shell may have: 200 000 covers a 45 mm × 1 mm tool at 0.04 mm spacing, and
/// its readings, held by a force model, stay below 40 MB.
constexpr int kMaxPointShellPoints = 200000;

/// The point shell of Voxmap-PointShell (McNeely, Puterbaugh, Troy 1999): points over the whole
/// surface of the tool, tip and back included, one per spacing_m² of surface area — a point per
/// surface voxel when spacing_m is the voxel spacing — placed as kSurface (area-uniform spiral,
/// aura 0; each point's n_T is the outward normal, so the shell's inward normal is −n_T).
/// Throws std::invalid_argument for a spacing that is not finite and positive, or that would give
/// more than kMaxPointShellPoints points.
SatelliteSet MakePointShell(const ToolShape& tool, double spacing_m);

/// Largest angle (rad) between any unit direction and its nearest satellite normal: the
/// layout's angular gap, estimated on a dense spherical sample. Used to derive force bounds.
double LargestNormalGap(const SatelliteSet& set);

}  // namespace hapnav::haptics
