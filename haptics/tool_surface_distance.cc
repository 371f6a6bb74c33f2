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

// Inserts `value` (for part k) into low[0, count) kept increasing, with order[] alongside; ties keep
// the earlier part first.
template <std::size_t N>
void InsertByLow(std::array<double, N>& low, std::array<int, N>& order, int count, double value, int k) {
  int at = count;
  while (at > 0 && low[at - 1] > value) {
    low[at] = low[at - 1];
    order[at] = order[at - 1];
    --at;
  }
  low[at] = value;
  order[at] = k;
}

}  // namespace

ToolSurfaceDistance::ToolSurfaceDistance(const ToolShape& tool) {
  tool.Validate();
  LayoutConfig surface;
  surface.kind = LayoutKind::kSurface;
  surface.count = kSurfacePoints;
  for (const auto& s : MakeLayout(tool, surface).points) {
    points_T_.push_back(s.p_T);
    normals_T_.push_back(s.n_T);
  }
  if (tool.kind == ToolShapeKind::kCylinder) {
    for (const double z : {0.0, tool.length_m}) {
      for (int i = 0; i < kRimPoints; ++i) {
        const double theta = 2.0 * std::numbers::pi * i / kRimPoints;
        points_T_.push_back(Vec3(tool.radius_m * std::cos(theta), tool.radius_m * std::sin(theta), z));
        normals_T_.push_back(Vec3(std::cos(theta), std::sin(theta), z > 0.0 ? 1.0 : -1.0).normalized());
      }
    }
  }
  // Reference points on the axis, about one diameter apart, for the Lipschitz bound.
  const int refs =
      std::clamp(static_cast<int>(std::ceil(tool.length_m / (2.0 * tool.radius_m))), 1, kMaxReferencePoints);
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
    cluster_points_[next[r]++] =
        ClusterPoint{p, normals_T_[i], {(p - refs_T_[lo]).norm(), (p - refs_T_[r]).norm(), (p - refs_T_[hi]).norm()}};
  }
  cluster_low_.resize(ref_count);
  cluster_order_.resize(ref_count);
  phi_ref_.resize(kSortedParts * ref_count);
  have_ref_.resize(ref_count);
  point_bound_.resize(*std::max_element(members.begin(), members.end()));
  batch_index_.resize(point_bound_.size());
  batch_W_.resize(std::max(point_bound_.size(), ref_count));
  batch_phi_.resize(batch_W_.size());
  batch_sample_.resize(batch_W_.size());
  carried_ = CarriedBounds(points_T_, cluster_begin_);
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

inline double ToolSurfaceDistance::Bound(const ClusterPoint& p, std::size_t r, double lipschitz,
                                         const double* phi_ref) const {
  const std::size_t lo = r > 0 ? r - 1 : r, hi = r + 1 < refs_T_.size() ? r + 1 : r;
  return std::max(std::max(phi_ref[lo] - lipschitz * p.reach[0], phi_ref[r] - lipschitz * p.reach[1]),
                  phi_ref[hi] - lipschitz * p.reach[2]);
}

void ToolSurfaceDistance::ReadReferences(const Pose& X_WT, const DistanceField& field, double* phi_ref) const {
  for (std::size_t r = 0; r < refs_T_.size(); ++r) batch_W_[r] = X_WT * refs_T_[r];
  field.PhiMany(batch_W_.data(), static_cast<int>(refs_T_.size()), phi_ref);
}

double ToolSurfaceDistance::MinOverPart(const Pose& X_WT, const DistanceField& part, const double* phi_ref, double best,
                                        const ClusterPoint** argmin, CarriedBounds::Part* keep) const {
  std::size_t found = CarriedBounds::kNone;  // the point of the minimum, for keep's seed
  auto take = [&](std::size_t i) {
    const double phi = part.Phi(X_WT * cluster_points_[i].p_T);
    if (keep) keep->KeepReading(i, phi);
    if (phi < best) {
      best = phi;
      found = i;
      if (argmin) *argmin = &cluster_points_[i];
    }
  };
  const double lipschitz = part.lipschitz_bound();
  const std::size_t refs = refs_T_.size();
  for (std::size_t r = 0; r < refs; ++r) {
    cluster_low_[r] = phi_ref[r] - lipschitz * cover_[r];
    if (keep) {
      for (std::size_t i = cluster_begin_[r]; i < cluster_begin_[r + 1]; ++i) keep->KeepReading(i, cluster_low_[r]);
    }
    // Insertion by increasing bound; ties keep the axis order.
    std::size_t at = r;
    while (at > 0 && cluster_low_[cluster_order_[at - 1]] > cluster_low_[r]) {
      cluster_order_[at] = cluster_order_[at - 1];
      --at;
    }
    cluster_order_[at] = r;
  }
  for (std::size_t n = 0; n < refs; ++n) {
    const std::size_t r = cluster_order_[n];
    if (!(cluster_low_[r] < best)) break;  // this cluster and every later one
    const std::size_t begin = cluster_begin_[r], count = cluster_begin_[r + 1] - begin;
    // The point of least bound first: it is the likeliest minimiser, and a low minimum early
    // rules out more of the rest.
    std::size_t seed = 0;
    for (std::size_t i = 0; i < count; ++i) {
      point_bound_[i] = Bound(cluster_points_[begin + i], r, lipschitz, phi_ref);
      if (keep) keep->KeepReading(begin + i, point_bound_[i]);
      if (point_bound_[i] < point_bound_[seed]) seed = i;
    }
    if (count == 0 || !(point_bound_[seed] < best)) continue;
    take(begin + seed);
    // The rest as one batch: a point the one-by-one order would skip (its bound ≥ a minimum
    // found meanwhile) reads φ ≥ that bound, so it never wins; the result is the same.
    std::size_t batch = 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (i == seed || !(point_bound_[i] < best)) continue;
      batch_index_[batch] = i;
      batch_W_[batch++] = X_WT * cluster_points_[begin + i].p_T;
    }
    part.PhiMany(batch_W_.data(), static_cast<int>(batch), batch_phi_.data());
    for (std::size_t b = 0; b < batch; ++b) {
      const std::size_t i = begin + batch_index_[b];
      if (keep) keep->KeepReading(i, batch_phi_[b]);
      if (batch_phi_[b] < best) {
        best = batch_phi_[b];
        found = i;
        if (argmin) *argmin = &cluster_points_[i];
      }
    }
  }
  if (keep) {
    for (std::size_t r = 0; r < refs; ++r) keep->Refresh(r, cluster_begin_[r], cluster_begin_[r + 1]);
    if (found != CarriedBounds::kNone) keep->seed = found;
    keep->fresh = false;
  }
  return best;
}

double ToolSurfaceDistance::CarriedMinOverPart(const Pose& X_WT, const DistanceField& part, CarriedBounds::Part& mem,
                                               double best, std::size_t* argmin, bool* tied) const {
  std::size_t found = CarriedBounds::kNone;
  int ties = 0;  // points reading the minimum so far, after the first
  auto consider = [&](std::size_t i, double phi) {
    mem.KeepReading(i, phi);
    if (phi < best) {
      best = phi;
      found = i;
      ties = 0;
    } else if (phi == best && found != CarriedBounds::kNone) {
      ++ties;
    }
  };
  const std::size_t seed = mem.seed;
  if (seed != CarriedBounds::kNone && mem.stamp[seed] <= mem.Threshold(best))
    consider(seed, part.Phi(X_WT * cluster_points_[seed].p_T));
  const std::size_t clusters = cluster_begin_.size() - 1;
  for (std::size_t r = 0; r < clusters; ++r) {
    const double threshold = mem.Threshold(best);
    if (mem.least[r] > threshold) continue;
    const std::size_t begin = cluster_begin_[r], end = cluster_begin_[r + 1];
    std::size_t batch = 0;
    for (std::size_t i = begin; i < end; ++i) {
      // The seed was read above if it could win (and its stamp is now its reading).
      if (i == seed || mem.stamp[i] > threshold) continue;
      batch_index_[batch] = i;
      batch_W_[batch++] = X_WT * cluster_points_[i].p_T;
    }
    part.PhiMany(batch_W_.data(), static_cast<int>(batch), batch_phi_.data());
    for (std::size_t b = 0; b < batch; ++b) consider(batch_index_[b], batch_phi_[b]);
    mem.Refresh(r, begin, end);
  }
  if (found != CarriedBounds::kNone) mem.seed = found;
  if (argmin) *argmin = found;
  if (tied) *tied = ties > 0;
  return best;
}

double ToolSurfaceDistance::ReferenceMinimum(const Pose& X_WT, const DistanceField& field,
                                             CarriedBounds::Part* const* mem) const {
  const std::size_t refs = refs_T_.size();
  const int parts = field.part_count();
  const int sorted = std::min(parts, kSortedParts);
  // Each part's references and its least cluster bound, a lower bound of its φ over the sample.
  std::array<double, kSortedParts> part_low{};
  std::array<int, kSortedParts> part_order{};
  for (int k = 0; k < sorted; ++k) {
    const DistanceField& part = field.part(k);
    double* phi_ref = &phi_ref_[static_cast<std::size_t>(k) * refs];
    ReadReferences(X_WT, part, phi_ref);
    const double lipschitz = part.lipschitz_bound();
    double low = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < refs; ++r) low = std::min(low, phi_ref[r] - lipschitz * cover_[r]);
    InsertByLow(part_low, part_order, k, low, k);
  }
  double best = std::numeric_limits<double>::infinity();
  for (int n = 0; n < sorted; ++n) {
    const int k = part_order[n];
    // From the first part whose bound is not below the minimum on, no part reads below it; one
    // with a memory still leaves its cluster bounds there.
    if (!(part_low[n] < best) && mem[k] == nullptr) break;
    best = MinOverPart(X_WT, field.part(k), &phi_ref_[static_cast<std::size_t>(k) * refs], best, nullptr, mem[k]);
  }
  // Parts beyond the kept ones, in their order (their references overwrite the first slot).
  for (int k = sorted; k < parts; ++k) {
    const DistanceField& part = field.part(k);
    ReadReferences(X_WT, part, phi_ref_.data());
    best = MinOverPart(X_WT, part, phi_ref_.data(), best);
  }
  return best;
}

double ToolSurfaceDistance::operator()(const Pose& X_WT, const DistanceField& field) const {
  if (!X_WT.matrix().allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const int parts = field.part_count();
  std::array<CarriedBounds::Part*, kSortedParts> mem{};
  bool carried = parts <= CarriedBounds::kSlots;
  for (int k = 0; k < parts && carried; ++k) {
    mem[k] = carried_.Advance(field.part(k), X_WT);
    carried = mem[k] != nullptr && !mem[k]->fresh;
  }
  if (!carried) return ReferenceMinimum(X_WT, field, mem.data());
  // Parts by increasing carried bound at their last minimum: the nearest sets a low minimum first.
  std::array<int, CarriedBounds::kSlots> order{};
  std::array<double, CarriedBounds::kSlots> low{};
  double floor = std::numeric_limits<double>::infinity();
  for (int k = 0; k < parts; ++k) {
    const CarriedBounds::Part& m = *mem[k];
    const double l = m.seed == CarriedBounds::kNone ? -std::numeric_limits<double>::infinity()
                                                    : m.stamp[m.seed] - m.lipschitz * m.budget_m;
    InsertByLow(low, order, k, l, k);
    floor = std::min(floor, field.part(k).lower_bound_floor_m());
  }
  double best = std::numeric_limits<double>::infinity();
  for (int n = 0; n < parts; ++n) {
    const int k = order[n];
    best = CarriedMinOverPart(X_WT, field.part(k), *mem[k], best, nullptr, nullptr);
  }
  // A minimum at or above a floor may rest on a lower bound a skipped point beats: by references.
  if (!(best < floor)) return ReferenceMinimum(X_WT, field, mem.data());
  return best;
}

std::size_t ToolSurfaceDistance::NearestPerPart(const Pose& X_WT, const DistanceField& field, double below_m,
                                                std::span<PartNearest> out, int* dropped) const {
  if (dropped) *dropped = 0;
  if (!X_WT.matrix().allFinite()) return 0;
  std::size_t n = 0;
  for (int k = 0; k < field.part_count(); ++k) {
    const DistanceField& part = field.part(k);
    CarriedBounds::Part* mem = carried_.Advance(part, X_WT);
    const ClusterPoint* nearest = nullptr;
    double phi = below_m;
    bool by_references = true;
    if (mem != nullptr && !mem->fresh && below_m < part.lower_bound_floor_m()) {
      std::size_t argmin = CarriedBounds::kNone;
      bool tied = false;
      phi = CarriedMinOverPart(X_WT, part, *mem, below_m, &argmin, &tied);
      // A tie is decided by the reading order, which is the reference pass's.
      by_references = tied;
      if (argmin != CarriedBounds::kNone) nearest = &cluster_points_[argmin];
    }
    if (by_references) {
      nearest = nullptr;
      ReadReferences(X_WT, part, phi_ref_.data());
      phi = MinOverPart(X_WT, part, phi_ref_.data(), below_m, &nearest, mem);
    }
    if (nearest == nullptr) continue;
    if (n == out.size()) {
      if (dropped) ++*dropped;
      continue;
    }
    out[n++] = PartNearest{k, phi, nearest->p_T, nearest->n_T};
  }
  return n;
}

std::size_t ToolSurfaceDistance::PointsBelow(const Pose& X_WT, const DistanceField& part, double below_m,
                                             std::span<PointReading> out, int* dropped,
                                             std::span<FieldSample> samples) const {
  const bool with_normals = !samples.empty();
  if (dropped) *dropped = 0;
  if (!X_WT.matrix().allFinite()) return 0;
  CarriedBounds::Part* mem = carried_.Advance(part, X_WT);
  const bool carried = mem != nullptr && !mem->fresh && below_m < part.lower_bound_floor_m();
  const double lipschitz = part.lipschitz_bound();
  if (!carried) ReadReferences(X_WT, part, phi_ref_.data());
  std::size_t n = 0;
  for (std::size_t r = 0; r + 1 < cluster_begin_.size(); ++r) {
    const std::size_t begin = cluster_begin_[r], end = cluster_begin_[r + 1];
    // Which points may read below below_m: by their carried stamps, or by the references (then
    // their bounds are kept for the next call).
    std::size_t batch = 0;
    if (carried) {
      const double threshold = mem->Threshold(below_m);
      if (mem->least[r] > threshold) continue;
      for (std::size_t i = begin; i < end; ++i) {
        if (mem->stamp[i] > threshold) continue;
        batch_index_[batch] = i;
        batch_W_[batch++] = X_WT * cluster_points_[i].p_T;
      }
    } else {
      const double low = phi_ref_[r] - lipschitz * cover_[r];
      if (mem) {
        for (std::size_t i = begin; i < end; ++i) mem->KeepReading(i, low);
      }
      if (!(low < below_m)) {
        if (mem) mem->Refresh(r, begin, end);
        continue;
      }
      for (std::size_t i = begin; i < end; ++i) {
        const double bound = Bound(cluster_points_[i], r, lipschitz, phi_ref_.data());
        if (mem) mem->KeepReading(i, bound);
        if (!(bound < below_m)) continue;
        batch_index_[batch] = i;
        batch_W_[batch++] = X_WT * cluster_points_[i].p_T;
      }
    }
    if (with_normals) {
      part.EvaluateMany(batch_W_.data(), static_cast<int>(batch), batch_sample_.data());
      for (std::size_t b = 0; b < batch; ++b) batch_phi_[b] = batch_sample_[b].phi_m;
    } else {
      part.PhiMany(batch_W_.data(), static_cast<int>(batch), batch_phi_.data());
    }
    for (std::size_t b = 0; b < batch; ++b) {
      if (mem) mem->KeepReading(batch_index_[b], batch_phi_[b]);
      if (!(batch_phi_[b] < below_m)) continue;
      if (n == out.size() || (with_normals && n == samples.size())) {
        if (dropped) ++*dropped;
        continue;
      }
      const ClusterPoint& p = cluster_points_[batch_index_[b]];
      if (with_normals) samples[n] = batch_sample_[b];
      out[n++] = PointReading{p.p_T, p.n_T, batch_phi_[b]};
    }
    if (mem) mem->Refresh(r, begin, end);
  }
  if (mem) mem->fresh = false;
  return n;
}

double ToolSurfaceDistance::Depth(const Pose& X_WT, const DistanceField& field) const {
  // Only points that may lie inside (φ < 0) matter.
  CarriedBounds::Part* mem = carried_.Advance(field, X_WT);
  if (mem != nullptr && !mem->fresh && 0.0 < field.lower_bound_floor_m()) {
    // By the carried bounds alone: the points whose bound is below the least φ so far (and 0).
    double best = 0.0;
    for (std::size_t r = 0; r + 1 < cluster_begin_.size(); ++r) {
      const double threshold = mem->Threshold(best);
      if (mem->least[r] > threshold) continue;
      const std::size_t begin = cluster_begin_[r], end = cluster_begin_[r + 1];
      std::size_t batch = 0;
      for (std::size_t i = begin; i < end; ++i) {
        if (mem->stamp[i] > threshold) continue;
        batch_index_[batch] = i;
        batch_W_[batch++] = X_WT * cluster_points_[i].p_T;
      }
      field.PhiMany(batch_W_.data(), static_cast<int>(batch), batch_phi_.data());
      for (std::size_t b = 0; b < batch; ++b) {
        mem->KeepReading(batch_index_[b], batch_phi_[b]);
        best = std::min(best, batch_phi_[b]);
      }
      mem->Refresh(r, begin, end);
    }
    return best < 0.0 ? -best : 0.0;
  }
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
  // A bound of every point of clusters [first, last), kept for the next call.
  auto keep = [&](std::size_t first, std::size_t last, double bound) {
    if (mem == nullptr) return;
    for (std::size_t i = cluster_begin_[first]; i < cluster_begin_[last]; ++i) mem->KeepReading(i, bound);
  };
  double best = 0.0;
  // Depth-first over the tree; a node whose bound is ≥ 0 holds no point inside.
  std::array<std::size_t, 64> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::size_t k = stack[--top];
    const Node& node = nodes_[k];
    if (node.first >= node.last) continue;
    if (phi_ref(node.ref) >= lipschitz * node.radius) {
      keep(node.first, node.last, phi_ref_[node.ref] - lipschitz * node.radius);
      continue;
    }
    if (node.last - node.first > 1) {
      stack[top++] = 2 * k + 2;
      stack[top++] = 2 * k + 1;
      continue;
    }
    // A leaf: cluster r, its points bounded by the references r − 1, r, r + 1.
    const std::size_t r = node.first;
    phi_ref(r > 0 ? r - 1 : r);
    phi_ref(r + 1 < refs ? r + 1 : r);
    const double low = phi_ref_[r] - lipschitz * cover_[r];
    keep(r, r + 1, low);
    if (!(low < best)) continue;
    // As one batch (see MinOverPart: the minimum is the same).
    std::size_t batch = 0;
    for (std::size_t i = cluster_begin_[r]; i < cluster_begin_[r + 1]; ++i) {
      const double bound = Bound(cluster_points_[i], r, lipschitz, phi_ref_.data());
      if (mem) mem->KeepReading(i, bound);
      if (!(bound < best)) continue;
      batch_index_[batch] = i;
      batch_W_[batch++] = X_WT * cluster_points_[i].p_T;
    }
    field.PhiMany(batch_W_.data(), static_cast<int>(batch), batch_phi_.data());
    for (std::size_t b = 0; b < batch; ++b) {
      if (mem) mem->KeepReading(batch_index_[b], batch_phi_[b]);
      best = std::min(best, batch_phi_[b]);
    }
  }
  if (mem) {
    for (std::size_t r = 0; r + 1 < cluster_begin_.size(); ++r)
      mem->Refresh(r, cluster_begin_[r], cluster_begin_[r + 1]);
    mem->fresh = false;
  }
  return best < 0.0 ? -best : 0.0;
}

}  // namespace hapnav::haptics
