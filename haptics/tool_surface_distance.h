#pragma once
// The signed distance from the tool's real surface to a region: how far the tool is from the
// untouchable tissue (> 0) or how deep it is in it (< 0). The contact monitor's "errors" (paper
// §4, docs/design.md §2) and the runs' tool_distance column read it.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "haptics/carried_bounds.h"
#include "haptics/distance_field.h"
#include "haptics/tool_shape.h"

namespace hapnav::haptics {

/// min over the tool surface of φ, sampled densely: 2 000 area-uniform surface points plus, for a
/// cylinder, 64 points on each rim circle (a flat-ended tool's deepest point in a locally flat
/// surface lies on a rim or on a whole face; with 64 points per rim the sampled depth misses it by
/// at most r·(1 − cos(π/64)) ≈ 1.2e-3·r, i.e. 1.2 µm for r = 1 mm). The sample's spacing bounds the
/// error elsewhere.
///
/// Exact culling: φ is L-Lipschitz (DistanceField::lipschitz_bound), so φ(p) ≥ φ(ref) − L·|p − ref|
/// for reference points on the axis. The sample is grouped by its nearest reference r (cluster r,
/// radius cover_r); a cluster whose bound φ(ref_r) − L·cover_r cannot go below the least φ read so
/// far is skipped whole, and inside a cluster a point is read only if its bound from the
/// references r − 1, r, r + 1 is below it. A union field (UntouchableField: the marked objects) is
/// taken part by part (DistanceField::part), each with its own L, nearest part first, and within a
/// part the clusters are taken in increasing bound, each starting from its point of least bound:
/// the tool's nearest stretch of the nearest object sets a low minimum at once, and far objects
/// and stretches cost their reference readings only. Skipping a point only when its bound is not
/// below the minimum gives the brute-force minimum over the sample wherever the Lipschitz bounds
/// hold — inside every field's sample box; beyond a sampled field's padding φ is a lower bound
/// there (DistanceField's contract), and so is the result.
///
/// Carried bounds (haptics/carried_bounds.h): for parts with a shape number (DistanceField::state)
/// the bound at every point is also kept from call to call, less the Lipschitz bound times how far
/// the point can have moved in the part's frame since, and a point is read only where that bound
/// too is below the minimum. A tool that moves a few µm a tick re-reads the few points near its
/// minimum instead of a cluster. The result is the same brute-force minimum, to the bit: the carried
/// pass is used where the minimum lies below every part's lower_bound_floor_m (where every skipped
/// point's bound holds) and, for NearestPerPart, where one point alone reads the minimum (so the
/// reading order, which decides ties, cannot matter); elsewhere, and for a part first seen or
/// without a shape number, the reference pass above runs and leaves its bounds for the next call.
/// Keeps scratch buffers sized at construction, so calls do not allocate; not thread-safe.
class ToolSurfaceDistance {
 public:
  /// Throws std::invalid_argument for an invalid tool (ToolShape::Validate).
  explicit ToolSurfaceDistance(const ToolShape& tool);
  /// Signed distance, m, with the tool at X_WT in the field's world frame: the minimum of φ over
  /// the sample; +∞ for the empty region, NaN for a non-finite pose.
  double operator()(const Pose& X_WT, const DistanceField& field) const;
  /// Depth of the tool in the region, max(0, −min φ), m: the same sample, but the points that
  /// cannot be inside (Lipschitz bound ≥ 0) are skipped. The references are read coarse to fine:
  /// a binary tree over the clusters, each node read at one of its references and bounding all
  /// of its points (φ ≥ φ(ref) − L·radius), so a tool far from the region is out after one
  /// reading, and one near it reads only the references of the clusters that may be inside. With
  /// carried bounds (above) only the points whose bound is below 0 and the least φ so far are read
  /// (the same depth to the bit; the tree pass runs for a field first seen and leaves its bounds).
  double Depth(const Pose& X_WT, const DistanceField& field) const;
  /// Where the tool's surface comes nearest one part of a union field (DistanceField::part).
  struct PartNearest {
    int part = 0;             ///< the part's index
    double phi_m = 0.0;       ///< min of the part's φ over the sample, m
    Vec3 p_T = Vec3::Zero();  ///< the sample point where it is taken, tool frame
    Vec3 n_T = Vec3::Zero();  ///< the tool surface's outward unit normal there (a rim: the bisector)
  };
  /// For every part whose φ over the sample goes below `below_m`: its minimum and the point where
  /// it is taken (the first such sample point in the reading order; the same sample and culling
  /// as operator(), part by part, each part's minimum the brute-force one wherever the Lipschitz
  /// bounds hold). Fills out[0, n) in part order and returns n; parts beyond out.size() are left
  /// out and counted in *dropped (when given). Allocates nothing.
  std::size_t NearestPerPart(const Pose& X_WT, const DistanceField& field, double below_m, std::span<PartNearest> out,
                             int* dropped = nullptr) const;
  /// A point of the sample and φ there.
  struct PointReading {
    Vec3 p_T = Vec3::Zero();  ///< tool frame
    Vec3 n_T = Vec3::Zero();  ///< the tool surface's outward unit normal there
    double phi_m = 0.0;
  };
  /// Every point of the sample where φ of `part` (one field, not a union) is below `below_m`, with
  /// its φ, in the reading order (the same culling: a point is skipped only when its bound is not
  /// below below_m). Fills out[0, n) and returns n; points beyond out.size() are left out and
  /// counted in *dropped (when given). With `samples` (as long as `out`), the points are read
  /// with their normals (EvaluateMany, the same φ to the bit) and samples[i] is out[i]'s reading.
  /// Allocates nothing.
  std::size_t PointsBelow(const Pose& X_WT, const DistanceField& part, double below_m, std::span<PointReading> out,
                          int* dropped = nullptr, std::span<FieldSample> samples = {}) const;
  /// The surface sample, in the tool frame T.
  const std::vector<Vec3>& points_T() const { return points_T_; }

 private:
  // Parts of a union whose references are kept and sorted by distance; later parts are taken
  // in their own order (still exact, only slower).
  static constexpr int kSortedParts = 16;

  // A point of the sample, grouped by its nearest reference point r, with its distances to the
  // references r − 1, r, r + 1 (a missing neighbour repeats r).
  struct ClusterPoint {
    Vec3 p_T;
    Vec3 n_T;  // the surface's outward unit normal
    std::array<double, 3> reach;
  };
  // The greatest of the three bounds φ(ref) − L·|p − ref| of cluster point `p` in cluster r,
  // with φ at the references in `phi_ref`.
  double Bound(const ClusterPoint& p, std::size_t r, double lipschitz, const double* phi_ref) const;
  // φ of `field` at every reference, into phi_ref.
  void ReadReferences(const Pose& X_WT, const DistanceField& field, double* phi_ref) const;
  // min(best, min of φ of `part` over the sample), reading only the points whose bound is
  // below the running minimum; phi_ref holds the part's reference readings. *argmin (when given)
  // is set to the point each time the minimum drops below best.
  // keep (when given) is left with a bound at every point: the readings, each read point's
  // reference bound, and a skipped cluster's cluster bound.
  double MinOverPart(const Pose& X_WT, const DistanceField& part, const double* phi_ref, double best,
                     const ClusterPoint** argmin = nullptr, CarriedBounds::Part* keep = nullptr) const;
  // The same minimum from the carried bounds of `mem` alone (no reference readings): its seed
  // first, then every point whose stamp is below the threshold, a cluster at a time (skipping the
  // clusters whose least stamp is above it). *argmin (when given): the point of the minimum
  // (CarriedBounds::kNone when none reads below best); *tied (when given): another point read the
  // same value.
  double CarriedMinOverPart(const Pose& X_WT, const DistanceField& part, CarriedBounds::Part& mem, double best,
                            std::size_t* argmin, bool* tied) const;
  // operator() by references, part by part (mem[k]: the memory to leave part k's bounds in, or
  // null; for k < kSortedParts).
  double ReferenceMinimum(const Pose& X_WT, const DistanceField& field, CarriedBounds::Part* const* mem) const;

  std::vector<Vec3> points_T_;
  std::vector<Vec3> normals_T_;               // outward unit normal at each point of points_T_
  std::vector<Vec3> refs_T_;                  // reference points on the tool axis
  std::vector<double> cover_;                 // per reference: max |p_i − ref_r| over the points nearest to it
  std::vector<ClusterPoint> cluster_points_;  // the sample, cluster by cluster
  std::vector<std::size_t> cluster_begin_;    // cluster r is [cluster_begin_[r], cluster_begin_[r + 1])
  // A node of the coarse-to-fine tree over clusters [first, last): read at reference `ref`,
  // whose distance to every point of those clusters is at most `radius`.
  struct Node {
    std::size_t first = 0, last = 0, ref = 0;
    double radius = 0.0;
  };
  std::vector<Node> nodes_;                         // nodes_[0] is the root; children of node k at 2k + 1, 2k + 2
  mutable std::vector<double> phi_ref_;             // kSortedParts × references, part-major
  mutable std::vector<char> have_ref_;              // Depth: whether phi_ref_[r] was read this call
  mutable std::vector<double> cluster_low_;         // φ(ref_r) − L·cover_r
  mutable std::vector<std::size_t> cluster_order_;  // clusters by increasing cluster_low_
  mutable std::vector<double> point_bound_;         // bounds of one cluster's points
  // One cluster's points still to read (indices into the cluster, world points, their φ), read as
  // one batch (DistanceField::PhiMany).
  mutable std::vector<std::size_t> batch_index_;
  mutable std::vector<Vec3> batch_W_;
  mutable std::vector<double> batch_phi_;
  mutable std::vector<FieldSample> batch_sample_;  // PointsBelow's readings with their normals
  mutable CarriedBounds carried_;
};

}  // namespace hapnav::haptics
