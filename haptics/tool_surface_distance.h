#pragma once
// The signed distance from the tool's real surface to a region: how far the tool is from the
// untouchable tissue (> 0) or how deep it is in it (< 0). The contact monitor's "errors" (paper
// §4, DESIGN §2) and the runs' tool_distance column read it.

#include <array>
#include <cstddef>
#include <vector>

#include "haptics/distance_field.h"
#include "haptics/tool_shape.h"

namespace hapnav::haptics {

/// min over the tool surface of φ, sampled densely: 2 000 area-uniform surface points plus, for a
/// cylinder, 64 points on each rim circle (a flat-ended tool's deepest point in a locally flat
/// surface lies on a rim or on a whole face; with 64 points per rim the sampled depth misses it by
/// at most r·(1 − cos(π/64)) ≈ 1.2e-3·r, i.e. 1.2 µm for r = 1 mm). The sample's spacing bounds the
/// error elsewhere. Exact culling: φ is L-Lipschitz (DistanceField::lipschitz_bound), so φ(p) ≥ φ(ref) − L·|p − ref| for reference
/// points on the axis; points whose bound cannot lower the minimum are skipped (same result).
/// The sample is grouped by its nearest reference point r (cluster r, radius cover_r). The bound
/// over all references is computed only for points that the cheaper bounds below it — the
/// cluster's φ(ref_r) − L·cover_r, then the references r − 1, r, r + 1 alone — cannot rule out;
/// so every skip and every reading is the one the full bound gives, in the same order, and the
/// result is the same bits at a small fraction of the bound arithmetic. (Beyond a sampled field's
/// padding φ is a lower bound that drops at the sample box's border, where the Lipschitz bound
/// need not hold; deciding exactly as the full bound does keeps the reading there unchanged.)
/// Keeps scratch buffers, so calls do not allocate after the first; not thread-safe.
class ToolSurfaceDistance {
 public:
  /// Throws std::invalid_argument for an invalid tool (ValidateToolShape).
  explicit ToolSurfaceDistance(const ToolShape& tool);
  /// Signed distance, m, with the tool at X_WT in the field's world frame.
  double operator()(const Pose& X_WT, const DistanceField& field) const;
  /// Depth of the tool in the region, max(0, −min φ), m: the same sample, but the points that
  /// cannot be inside (Lipschitz bound ≥ 0) are skipped. The references are read coarse to fine:
  /// a binary tree over the clusters, each node read at one of its references and bounding all
  /// of its points (φ ≥ φ(ref) − L·radius), so a tool far from the region is out after one
  /// reading, and one near it reads only the references of the clusters that may be inside.
  double Depth(const Pose& X_WT, const DistanceField& field) const;
  /// The surface sample, in the tool frame T.
  const std::vector<Vec3>& points_T() const { return points_T_; }

 private:
  // A point of the sample, grouped by its nearest reference point, with its distances to the
  // references r − 1, r, r + 1 (a missing neighbour repeats r).
  struct ClusterPoint {
    Vec3 p_T;
    std::array<double, 3> reach;
  };
  // The greatest of the three bounds φ(ref) − L·|p − ref| of cluster point `p` in cluster r.
  double Bound(const ClusterPoint& p, std::size_t r, double lipschitz) const;
  // The bound over every reference of sample point i (points_T_ order).
  double FullBound(std::size_t i, double lipschitz) const;

  std::vector<Vec3> points_T_;
  std::vector<Vec3> refs_T_;    // reference points on the tool axis
  std::vector<double> cover_;   // per reference: max |p_i − ref_r| over the points nearest to it
  std::vector<double> reach_;   // |p_i − ref_r|, point-major (points_T_ order)
  std::vector<std::size_t> cluster_of_;     // per point (points_T_ order): its nearest reference
  std::vector<ClusterPoint> points_near_;   // per point (points_T_ order): its three reaches
  std::vector<ClusterPoint> cluster_points_;  // the sample, cluster by cluster
  std::vector<std::size_t> cluster_begin_;    // cluster r is [cluster_begin_[r], cluster_begin_[r + 1])
  // A node of the coarse-to-fine tree over clusters [first, last): read at reference `ref`,
  // whose distance to every point of those clusters is at most `radius`.
  struct Node {
    std::size_t first = 0, last = 0, ref = 0;
    double radius = 0.0;
  };
  std::vector<Node> nodes_;  // nodes_[0] is the root; children of node k at 2k + 1, 2k + 2
  mutable std::vector<double> phi_ref_;
  mutable std::vector<char> have_ref_;  // Depth: whether phi_ref_[r] was read this call
  mutable std::vector<double> cluster_low_;  // φ(ref_r) − L·cover_r
};

}  // namespace hapnav::haptics
