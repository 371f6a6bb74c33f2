#include "haptics/tool_surface_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "haptics/satellite_layout.h"

namespace hapnav::haptics {
namespace {

constexpr int kSurfacePoints = 2000;
constexpr int kRimPoints = 64;
constexpr int kMaxReferencePoints = 16;

}  // namespace

ToolSurfaceDistance::ToolSurfaceDistance(const ToolShape& tool) {
  ValidateToolShape(tool);
  LayoutOptions surface;
  surface.kind = LayoutKind::kSurface;
  surface.count = kSurfacePoints;
  for (const auto& s : MakeLayout(tool, surface).points) points_T_.push_back(s.p_T);
  if (tool.kind == ToolShapeKind::kCylinder) {
    for (const double z : {0.0, tool.length_m}) {
      for (int i = 0; i < kRimPoints; ++i) {
        const double theta = 2.0 * std::numbers::pi * i / kRimPoints;
        points_T_.push_back(Vec3(tool.radius_m * std::cos(theta), tool.radius_m * std::sin(theta), z));
      }
    }
  }
  // Reference points on the axis, about one diameter apart, for the Lipschitz bound.
  const int refs = std::clamp(static_cast<int>(std::ceil(tool.length_m / (2.0 * tool.radius_m))), 1, kMaxReferencePoints);
  for (int r = 0; r < refs; ++r) refs_T_.push_back(Vec3(0, 0, tool.length_m * (r + 0.5) / refs));
  const std::size_t ref_count = refs_T_.size();
  cover_.assign(ref_count, 0.0);
  std::vector<std::size_t> nearest_of(points_T_.size(), 0);
  std::vector<std::size_t> members(ref_count, 0);
  for (std::size_t i = 0; i < points_T_.size(); ++i) {
    const Vec3& p = points_T_[i];
    std::size_t nearest = 0;
    for (std::size_t r = 0; r < ref_count; ++r)
      if ((p - refs_T_[r]).norm() < (p - refs_T_[nearest]).norm()) nearest = r;
    for (std::size_t r = 0; r < ref_count; ++r) reach_.push_back((p - refs_T_[r]).norm());
    cover_[nearest] = std::max(cover_[nearest], (p - refs_T_[nearest]).norm());
    nearest_of[i] = nearest;
    ++members[nearest];
  }
  cluster_begin_.assign(ref_count + 1, 0);
  for (std::size_t r = 0; r < ref_count; ++r) cluster_begin_[r + 1] = cluster_begin_[r] + members[r];
  cluster_points_.resize(points_T_.size());
  std::vector<std::size_t> next(cluster_begin_.begin(), cluster_begin_.end() - 1);
  for (std::size_t i = 0; i < points_T_.size(); ++i) {
    const std::size_t r = nearest_of[i];
    const std::size_t lo = r > 0 ? r - 1 : r, hi = r + 1 < ref_count ? r + 1 : r;
    const Vec3& p = points_T_[i];
    cluster_points_[next[r]++] = ClusterPoint{p, {(p - refs_T_[lo]).norm(), (p - refs_T_[r]).norm(), (p - refs_T_[hi]).norm()}};
    points_near_.push_back(cluster_points_[next[r] - 1]);
  }
  cluster_of_ = nearest_of;
  cluster_low_.resize(ref_count);
  phi_ref_.resize(ref_count);
  have_ref_.resize(ref_count);
  // The coarse-to-fine tree: a complete binary tree stored heap-style, each node halving its
  // range of clusters; a node's reference is the middle one of its range.
  std::size_t capacity = 1;
  while (capacity < ref_count) capacity *= 2;
  nodes_.resize(2 * capacity - 1);
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    Node& node = nodes_[k];
    if (k == 0) {
      node.first = 0, node.last = ref_count;
    } else {
      const Node& parent = nodes_[(k - 1) / 2];
      const std::size_t mid = parent.first + (parent.last - parent.first) / 2;
      const bool left = k % 2 == 1;
      node.first = left ? parent.first : mid;
      node.last = left ? mid : parent.last;
      if (parent.last - parent.first < 2) node.first = node.last = 0;  // below a leaf: unused
    }
    if (node.first >= node.last) continue;
    node.ref = node.first + (node.last - node.first) / 2;
    for (std::size_t i = cluster_begin_[node.first]; i < cluster_begin_[node.last]; ++i)
      node.radius = std::max(node.radius, (cluster_points_[i].p_T - refs_T_[node.ref]).norm());
  }
}

inline double ToolSurfaceDistance::Bound(const ClusterPoint& p, std::size_t r, double lipschitz) const {
  const std::size_t lo = r > 0 ? r - 1 : r, hi = r + 1 < refs_T_.size() ? r + 1 : r;
  return std::max(std::max(phi_ref_[lo] - lipschitz * p.reach[0], phi_ref_[r] - lipschitz * p.reach[1]),
                  phi_ref_[hi] - lipschitz * p.reach[2]);
}

double ToolSurfaceDistance::FullBound(std::size_t i, double lipschitz) const {
  const std::size_t refs = refs_T_.size();
  double b = -std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < refs; ++r) b = std::max(b, phi_ref_[r] - lipschitz * reach_[i * refs + r]);
  return b;
}

double ToolSurfaceDistance::operator()(const Pose& X_WT, const DistanceField& field) const {
  const double lipschitz = field.lipschitz_bound();
  const std::size_t refs = refs_T_.size();
  for (std::size_t r = 0; r < refs; ++r) {
    phi_ref_[r] = field.Phi(X_WT * refs_T_[r]);
    cluster_low_[r] = phi_ref_[r] - lipschitz * cover_[r];
  }
  // A lower bound of FullBound(i) (the same terms, fewer of them or with a larger reach), exact
  // in floating point too, so `low ≥ x` implies FullBound(i) ≥ x.
  auto low = [&](std::size_t i) {
    return std::max(cluster_low_[cluster_of_[i]], Bound(points_near_[i], cluster_of_[i], lipschitz));
  };
  // Start from the point of least full bound (the first such point).
  std::size_t first = 0;
  double first_bound = FullBound(0, lipschitz);
  for (std::size_t i = 1; i < points_T_.size(); ++i) {
    if (!(cluster_low_[cluster_of_[i]] < first_bound) || !(low(i) < first_bound)) continue;
    const double b = FullBound(i, lipschitz);
    if (b < first_bound) first = i, first_bound = b;
  }
  double best = field.Phi(X_WT * points_T_[first]);
  for (std::size_t i = 0; i < points_T_.size(); ++i) {
    if (i == first || !(cluster_low_[cluster_of_[i]] < best) || !(low(i) < best) || !(FullBound(i, lipschitz) < best))
      continue;
    best = std::min(best, field.Phi(X_WT * points_T_[i]));
  }
  return best;
}

double ToolSurfaceDistance::Depth(const Pose& X_WT, const DistanceField& field) const {
  const double lipschitz = field.lipschitz_bound();
  const std::size_t refs = refs_T_.size();
  std::fill(have_ref_.begin(), have_ref_.end(), 0);
  auto phi_ref = [&](std::size_t r) {
    if (!have_ref_[r]) {
      phi_ref_[r] = field.Phi(X_WT * refs_T_[r]);
      have_ref_[r] = 1;
    }
    return phi_ref_[r];
  };
  double best = 0.0;  // only points that may lie inside (φ < 0) matter
  // Depth-first over the tree; a node whose bound is ≥ 0 holds no point inside.
  std::array<std::size_t, 64> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::size_t k = stack[--top];
    const Node& node = nodes_[k];
    if (node.first >= node.last || phi_ref(node.ref) >= lipschitz * node.radius) continue;
    if (node.last - node.first > 1) {
      stack[top++] = 2 * k + 2;
      stack[top++] = 2 * k + 1;
      continue;
    }
    // A leaf: cluster r, its points bounded by the references r − 1, r, r + 1.
    const std::size_t r = node.first;
    phi_ref(r > 0 ? r - 1 : r);
    phi_ref(r + 1 < refs ? r + 1 : r);
    if (!(phi_ref_[r] - lipschitz * cover_[r] < best)) continue;
    for (std::size_t i = cluster_begin_[r]; i < cluster_begin_[r + 1]; ++i) {
      if (!(Bound(cluster_points_[i], r, lipschitz) < best)) continue;
      best = std::min(best, field.Phi(X_WT * cluster_points_[i].p_T));
    }
  }
  return best < 0.0 ? -best : 0.0;
}

}  // namespace hapnav::haptics
