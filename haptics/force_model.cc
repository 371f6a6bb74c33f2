#include "haptics/force_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace hapnav::haptics {
namespace {

constexpr std::array<ForceModelKind, 8> kAll = {ForceModelKind::kMaxNormal,  ForceModelKind::kSum,
                                                ForceModelKind::kVps10,      ForceModelKind::kMean,
                                                ForceModelKind::kSurfaceSum, ForceModelKind::kSurfaceMean,
                                                ForceModelKind::kTipProbe,   ForceModelKind::kContinuousAura};

bool Finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

bool FinitePose(const Pose& X) { return X.matrix().allFinite(); }

}  // namespace

std::string_view ToString(ForceModelKind kind) {
  switch (kind) {
    case ForceModelKind::kMaxNormal:
      return "max_normal";
    case ForceModelKind::kSum:
      return "sum";
    case ForceModelKind::kVps10:
      return "vps10";
    case ForceModelKind::kMean:
      return "mean";
    case ForceModelKind::kSurfaceSum:
      return "surface_sum";
    case ForceModelKind::kSurfaceMean:
      return "surface_mean";
    case ForceModelKind::kTipProbe:
      return "tip_probe";
    case ForceModelKind::kContinuousAura:
      return "continuous_aura";
  }
  return "?";
}

std::optional<ForceModelKind> ParseForceModelKind(std::string_view name) {
  for (ForceModelKind k : kAll) {
    if (ToString(k) == name) return k;
  }
  return std::nullopt;
}

const std::array<ForceModelKind, 8>& AllForceModels() { return kAll; }

std::string ForceModelNames() {
  std::string names;
  for (ForceModelKind k : kAll) names += (names.empty() ? "" : ", ") + std::string(ToString(k));
  return names;
}

ForceModel::ForceModel(ForceModelKind kind, SatelliteSet satellites, MappingFunction mapping, double margin_m)
    : kind_(kind), satellites_(std::move(satellites)), mapping_(std::move(mapping)), margin_m_(margin_m) {
  if (satellites_.points.empty()) {
    throw std::invalid_argument("ForceModel: the satellite set of model " + std::string(ToString(kind)) + " is empty");
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    std::ostringstream msg;
    msg << "ForceModel: margin must be finite and >= 0, got " << margin_m;
    throw std::invalid_argument(msg.str());
  }
  states_.resize(satellites_.points.size());
  active_.resize(satellites_.points.size());
  direct_.resize(satellites_.points.size());
  marches_.resize(satellites_.points.size());
  entry_.resize(satellites_.points.size());
  marching_.resize(satellites_.points.size());
  // Reference points for culling, spread along the tool axis so that each covers a stretch
  // about as long as the aura is wide; small sets gain nothing from them.
  if (satellites_.points.size() >= kMinPointsForCulling) {
    double z_lo = 0.0, z_hi = 0.0, radius = 0.0;
    for (const Satellite& s : satellites_.points) {
      z_lo = std::min(z_lo, s.p_T.z());
      z_hi = std::max(z_hi, s.p_T.z());
      radius = std::max(radius, std::hypot(s.p_T.x(), s.p_T.y()));
    }
    const double span = z_hi - z_lo;
    const int count = std::clamp(static_cast<int>(std::ceil(span / std::max(2.0 * radius, 1e-9))), 1,
                                 static_cast<int>(kMaxReferences));
    for (int r = 0; r < count; ++r) {
      references_T_.push_back(Vec3(0, 0, z_lo + span * (r + 0.5) / count));
    }
    for (const Satellite& s : satellites_.points) {
      for (const Vec3& ref : references_T_) reach_.push_back((s.p_T - ref).norm());
    }
  }
  if (satellites_.points.size() >= kMinPointsForClusters) {
    clusters_ = CullingClusters::Build(satellites_, kClusterSize);
    in_live_cluster_.resize(clusters_.size());
    cluster_read_.resize(clusters_.size());
    const std::size_t refs = references_T_.size();
    cluster_reach_.assign(clusters_.size() * refs, 0.0);
    for (std::size_t c = 0; c < clusters_.size(); ++c) {
      for (std::size_t k = clusters_.begin[c]; k < clusters_.begin[c + 1]; ++k) {
        const std::size_t i = clusters_.order[k];
        for (std::size_t r = 0; r < refs; ++r) {
          cluster_reach_[c * refs + r] = std::max(cluster_reach_[c * refs + r], reach_[i * refs + r]);
        }
      }
    }
  }
  if (!references_T_.empty()) {
    std::vector<Vec3> points_T;
    points_T.reserve(satellites_.points.size());
    for (const Satellite& s : satellites_.points) points_T.push_back(s.p_T);
    carried_ = CarriedBounds(points_T, {}, 1);
    cluster_stamp_.assign(clusters_.size(), -std::numeric_limits<double>::infinity());
    cluster_least_.assign(clusters_.size(), -std::numeric_limits<double>::infinity());
    cluster_of_.assign(satellites_.points.size(), 0);
    for (std::size_t c = 0; c < clusters_.size(); ++c) {
      for (std::size_t k = clusters_.begin[c]; k < clusters_.begin[c + 1]; ++k) cluster_of_[clusters_.order[k]] = c;
    }
  }
  const std::size_t batch = std::max(satellites_.points.size(), clusters_.size());
  query_W_.resize(batch);
  reading_.resize(batch);
  query_phi_.resize(batch);
}

ForceModel::ForceModel(const ToolShape& tool, double aura_m, MappingFunction mapping, double margin_m)
    : kind_(ForceModelKind::kContinuousAura), mapping_(std::move(mapping)), margin_m_(margin_m) {
  if (!std::isfinite(aura_m) || aura_m < 0.0) {
    std::ostringstream msg;
    msg << "ForceModel: the aura of model continuous_aura must be finite and >= 0, got " << aura_m;
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    std::ostringstream msg;
    msg << "ForceModel: margin must be finite and >= 0, got " << margin_m;
    throw std::invalid_argument(msg.str());
  }
  satellites_.aura_m = aura_m;
  surface_.emplace(tool);
  nearest_.resize(kMaxContinuousObjects);
  window_.resize(surface_->points_T().size());
  query_W_.resize(window_.size());
  reading_.resize(window_.size());
}

namespace {
// The field normal n at a tool-surface point with outward normal s, reflected about the surface
// (n − 2c·s) where it points along s (c = n·s > 0: the region lies behind that point, a thin
// structure pushed past its medial axis; the face that meets the tool is the other one).
Vec3 FacingNormal(const Vec3& n, const Vec3& s) {
  const double c = n.dot(s);
  return c > 0.0 ? Vec3(n - 2.0 * c * s) : n;
}
}  // namespace

ForceResult ForceModel::EvaluateContinuousAura(const Pose& X_WT, const DistanceField& field) noexcept {
  ForceResult out;
  const double reach = margin_m_ + satellites_.aura_m;
  int dropped = 0;
  const std::size_t n = surface_->NearestPerPart(X_WT, field, reach, nearest_, &dropped);
  surface_minimum_valid_ = n > 0 && dropped == 0;
  surface_minimum_m_ = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n; ++j) surface_minimum_m_ = std::min(surface_minimum_m_, nearest_[j].phi_m);
  const Mat3 R_WT = X_WT.linear();
  const Vec3 p_WTo = X_WT.translation();
  Vec3 sum = Vec3::Zero(), torque = Vec3::Zero();
  double max_f = 0.0;
  bool finite = dropped == 0;  // an object left out would be an unfelt contact: a fault
  for (std::size_t j = 0; j < n; ++j) {
    const ToolSurfaceDistance::PartNearest& q = nearest_[j];
    const double x = reach - q.phi_m;
    const DistanceField& part = field.part(q.part);
    // The normal blended over the sample points within the window of the minimum (the minimum's
    // own point has weight 1; the window holds every sample point, so nothing is dropped).
    // Read with their normals (EvaluateMany reads bit for bit as one at a time).
    const std::size_t in_window =
        surface_->PointsBelow(X_WT, part, q.phi_m + kContinuousAuraBlend_m, window_, nullptr, reading_);
    for (std::size_t i = 0; i < in_window; ++i) query_W_[i] = X_WT * window_[i].p_T;
    Vec3 blended = Vec3::Zero(), at_W = Vec3::Zero();
    double weights = 0.0;
    for (std::size_t i = 0; i < in_window; ++i) {
      const ToolSurfaceDistance::PointReading& p = window_[i];
      const double closeness = std::max(0.0, 1.0 - (p.phi_m - q.phi_m) / kContinuousAuraBlend_m);
      const double w = closeness * closeness;
      const Vec3& p_W = query_W_[i];
      blended += w * FacingNormal(reading_[i].normal_W, R_WT * p.n_T);
      at_W += w * p_W;
      weights += w;
    }
    Vec3 normal;
    Vec3 q_W = X_WT * q.p_T;
    if (weights > 0.0 && blended.squaredNorm() > 1e-24) {
      normal = blended.normalized();
      q_W = at_W / weights;
    } else {
      // Opposed normals cancelling (or no point read, which the minimum's own point rules out).
      normal = FacingNormal(part.Evaluate(q_W).normal_W, R_WT * q.n_T);
    }
    const double magnitude = mapping_(x);
    const Vec3 f = magnitude * normal;
    if (!std::isfinite(x) || !Finite(f)) finite = false;
    ++out.contacts;
    max_f = std::max(max_f, magnitude);
    sum += f;
    torque += (q_W - p_WTo).cross(f);
  }
  out.field_queries = 0;
  out.max_satellite_force_N = max_f;
  out.sum_force_W = sum;
  out.sum_torque_W = torque;
  Aggregate(&out);
  if (!finite) {
    out.force_W.setZero();
    out.torque_W.setZero();
    out.fault = true;
  }
  return out;
}

ForceResult ForceModel::Evaluate(const Pose& X_WT, const DistanceField& field) noexcept {
  ForceResult out;
  surface_minimum_valid_ = false;
  if (!FinitePose(X_WT)) {
    out.fault = true;
    return out;
  }
  if (kind_ == ForceModelKind::kContinuousAura) return EvaluateContinuousAura(X_WT, field);
  if (&field != entry_field_) {
    ForgetEntrySides();
    entry_field_ = &field;
  }
  // In passes over the satellites the culling keeps (active_), so that the field readings of
  // different satellites, which do not depend on each other, are taken as one batch each.
  CarriedBounds::Part* carried = CarriedFor(X_WT, field);
  const std::size_t active = CullSatellites(X_WT, field, carried, &out);
  ReadDirect(X_WT, field, active, carried, &out);
  MarchStalks(X_WT, field, active, &out);
  CombineReadings(X_WT, active, &out);
  Aggregate(&out);
  return out;
}

CarriedBounds::Part* ForceModel::CarriedFor(const Pose& X_WT, const DistanceField& field) noexcept {
  if (references_T_.empty()) return nullptr;
  // Below the floor every reading is the interpolant's, whose Lipschitz bound the stamps use.
  // (Skipping Advance here is safe: the next one bounds the motion since the last.)
  if (!(margin_m_ + field.lipschitz_bound() * satellites_.aura_m < field.lower_bound_floor_m())) return nullptr;
  CarriedBounds::Part* carried = carried_.Advance(field, X_WT);
  if (carried == nullptr) return nullptr;
  if (carried->fresh) {
    std::fill(cluster_stamp_.begin(), cluster_stamp_.end(), -std::numeric_limits<double>::infinity());
    std::fill(cluster_least_.begin(), cluster_least_.end(), -std::numeric_limits<double>::infinity());
    carried->fresh = false;
  }
  return carried;
}

std::size_t ForceModel::CullSatellites(const Pose& X_WT, const DistanceField& field, CarriedBounds::Part* carried,
                                       ForceResult* out) noexcept {
  const double aura = satellites_.aura_m;
  const std::size_t refs = references_T_.size();
  const double cull_at = margin_m_ + aura;
  const double lipschitz = field.lipschitz_bound();
  const bool clustered = clusters_.size() > 0;
  // Carried bounds: a stamp at or above `silent` bounds φ at or above m + L·δ (CarriedFor).
  const double silent =
      carried ? carried->Threshold(margin_m_ + carried->lipschitz * aura) : std::numeric_limits<double>::infinity();
  auto cluster_silent = [&](std::size_t c) { return cluster_stamp_[c] >= silent || cluster_least_[c] >= silent; };
  auto satellite_silent = [&](std::size_t i) {
    return carried->stamp[i] >= silent || (clustered && cluster_stamp_[cluster_of_[i]] >= silent);
  };
  // A bound from this update's readings, kept as a stamp of every member of cluster c.
  auto keep_cluster = [&](std::size_t c, double bound) {
    cluster_stamp_[c] = std::max(cluster_stamp_[c], carried->StampOf(bound));
  };
  // The references are read unless the carried bounds leave every satellite out.
  bool need_references = carried == nullptr;
  if (!need_references) {
    if (clustered) {
      for (std::size_t c = 0; c < clusters_.size() && !need_references; ++c) need_references = !cluster_silent(c);
    } else {
      for (std::size_t i = 0; i < satellites_.points.size() && !need_references; ++i)
        need_references = !satellite_silent(i);
    }
  }
  // Culling: φ is L-Lipschitz (L = field.lipschitz_bound()), so φ(p_i) ≥ φ(ref) − L·|p_i − ref|
  // for every reference point on the tool axis. A satellite whose bound reaches m + δ can neither
  // touch nor need its stalk.
  // The readings of each stage are independent of each other and taken as one batch.
  std::array<double, kMaxReferences> phi_ref{};
  std::array<Vec3, kMaxReferences> ref_W;
  if (need_references) {
    for (std::size_t r = 0; r < refs; ++r) ref_W[r] = X_WT * references_T_[r];
    field.PhiMany(ref_W.data(), static_cast<int>(refs), phi_ref.data());
    out->field_queries += static_cast<int>(refs);
  }
  if (clustered) {
    std::fill(in_live_cluster_.begin(), in_live_cluster_.end(), std::uint8_t{0});
    // Clusters the references rule out need no reading of their own: each member's bound from
    // the references is at least the cluster's, so the members would be culled below anyway.
    std::size_t to_read = 0;
    for (std::size_t c = 0; c < clusters_.size(); ++c) {
      if (carried && cluster_silent(c)) continue;
      double bound = -std::numeric_limits<double>::infinity();
      for (std::size_t r = 0; r < refs; ++r)
        bound = std::max(bound, phi_ref[r] - lipschitz * cluster_reach_[c * refs + r]);
      if (carried && refs > 0) keep_cluster(c, bound);
      if (refs > 0 && bound >= cull_at) continue;
      query_W_[to_read] = X_WT * clusters_.centres_T[c];
      cluster_read_[to_read++] = c;
    }
    field.PhiMany(query_W_.data(), static_cast<int>(to_read), query_phi_.data());
    out->field_queries += static_cast<int>(to_read);
    for (std::size_t j = 0; j < to_read; ++j) {
      const std::size_t c = cluster_read_[j];
      const double bound = query_phi_[j] - lipschitz * clusters_.radii_m[c];
      if (carried) keep_cluster(c, bound);
      if (bound >= cull_at) continue;
      in_live_cluster_[c] = 1;
    }
  }
  // The work comes in passes over the satellites that survive the culling (active_), so that the
  // field readings of different satellites, which do not depend on each other, follow one another
  // and overlap in the processor; each satellite's arithmetic is the same as in one pass.
  // Only the satellites read last time carry a reading to clear; the others are clear already.
  for (std::size_t k = 0; k < read_count_; ++k) {
    SatelliteState& st = states_[active_[k]];
    st.crossed = false;
    st.in_bounds = true;
    st.penetration_m = 0.0;
    st.normal_W.setZero();
    st.force_W.setZero();
  }
  std::size_t active = 0;
  const bool carry = carried != nullptr;
  auto consider = [&](std::size_t i) {
    // A satellite that remembers its entry side is read wherever it is (haptics/entry_side.h).
    const bool remembered = entry_[i].active();
    if (refs > 0 && !remembered) {
      if (carry && satellite_silent(i)) return;
      double bound = -std::numeric_limits<double>::infinity();
      for (std::size_t r = 0; r < refs; ++r) bound = std::max(bound, phi_ref[r] - lipschitz * reach_[i * refs + r]);
      if (carry) carried->KeepReading(i, bound);
      if (bound >= cull_at) return;
    }
    active_[active++] = i;
  };
  if (clustered) {
    // Cluster by cluster, so that a cluster ruled out costs nothing per member (unless some
    // satellite remembers an entry side: those are read wherever they are); then in satellite
    // order, the order of the sums.
    for (std::size_t c = 0; c < clusters_.size(); ++c) {
      const std::size_t* member = clusters_.order.data() + clusters_.begin[c];
      const std::size_t* end = clusters_.order.data() + clusters_.begin[c + 1];
      if (in_live_cluster_[c]) {
        for (; member != end; ++member) consider(*member);
      } else if (remembered_count_ > 0) {
        for (; member != end; ++member) {
          if (entry_[*member].active()) consider(*member);
        }
      }
    }
    std::sort(active_.begin(), active_.begin() + static_cast<std::ptrdiff_t>(active));
  } else {
    for (std::size_t i = 0; i < satellites_.points.size(); ++i) consider(i);
  }
  for (std::size_t k = 0; k < active; ++k) states_[active_[k]].p_W = X_WT * satellites_.points[active_[k]].p_T;
  read_count_ = active;
  states_pose_ = X_WT;
  return active;
}

std::span<const SatelliteState> ForceModel::satellite_states() const {
  // The satellites not read in the last update are where that pose put them.
  for (std::size_t i = 0; i < states_.size(); ++i) states_[i].p_W = states_pose_ * satellites_.points[i].p_T;
  return states_;
}

void ForceModel::ReadDirect(const Pose& X_WT, const DistanceField& field, std::size_t active,
                            CarriedBounds::Part* carried, ForceResult* out) noexcept {
  const Mat3 R_WT = X_WT.linear();
  const double aura = satellites_.aura_m;
  const double lipschitz = field.lipschitz_bound();
  // Direct readings.
  for (std::size_t k = 0; k < active; ++k) query_W_[k] = states_[active_[k]].p_W;
  field.EvaluateMany(query_W_.data(), static_cast<int>(active), reading_.data());
  out->field_queries += static_cast<int>(active);
  for (std::size_t k = 0; k < active; ++k) {
    const std::size_t i = active_[k];
    const FieldSample& at = reading_[k];
    DirectReading& d = direct_[k];
    d.s_W = R_WT * satellites_.points[i].n_T;
    d.x = margin_m_ - at.phi_m;
    d.n = at.normal_W;
    d.c = d.n.dot(d.s_W);
    states_[i].in_bounds = at.in_bounds;
    if (!at.in_bounds) ++out->out_of_bounds;
    if (carried) carried->KeepReading(i, at.phi_m);
    // Thin-structure rule (see the header): read the stalk too where the direct reading may be
    // short — inside the region, or with the region behind the satellite.
    // Outside with the region behind: the stalk lies within δ of the satellite, so it can meet the
    // region only if φ(p) < m + L·δ (L-Lipschitz; exact for any shape — a tangent-plane test would
    // be exact only for convex regions, and a voxel staircase is not convex).
    const bool stalk_may_hit = d.c > 0.0 && d.x > -lipschitz * aura;
    d.stalk = d.x > 0.0 || stalk_may_hit || entry_[i].active();
  }
  // The live clusters' least member stamps, tightened by this update's bounds and readings (a
  // stamp only grows, so elsewhere the least held stays a bound).
  if (carried) {
    for (std::size_t c = 0; c < clusters_.size(); ++c) {
      if (!in_live_cluster_[c]) continue;
      double least = std::numeric_limits<double>::infinity();
      for (std::size_t k = clusters_.begin[c]; k < clusters_.begin[c + 1]; ++k)
        least = std::min(least, carried->stamp[clusters_.order[k]]);
      cluster_least_[c] = least;
    }
  }
}

void ForceModel::MarchStalks(const Pose& X_WT, const DistanceField& field, std::size_t active,
                             ForceResult* out) noexcept {
  const double aura = satellites_.aura_m;
  // The stalks, marched in lockstep: one reading of every unfinished march per round.
  std::size_t marching = 0;
  if (aura > 0.0) {
    for (std::size_t k = 0; k < active; ++k) {
      if (!direct_[k].stalk) continue;
      marches_[k].Begin(X_WT * satellites_.points[active_[k]].root_T, direct_[k].s_W, aura, margin_m_,
                        field.level_tolerance_m());
      marching_[marching++] = k;
    }
  }
  while (marching > 0) {
    for (std::size_t j = 0; j < marching; ++j) query_W_[j] = marches_[marching_[j]].pending_W();
    field.EvaluateMany(query_W_.data(), static_cast<int>(marching), reading_.data());
    out->field_queries += static_cast<int>(marching);
    std::size_t still = 0;
    for (std::size_t j = 0; j < marching; ++j) {
      StalkMarch& march = marches_[marching_[j]];
      march.Feed(reading_[j]);
      if (!march.done()) marching_[still++] = marching_[j];
    }
    marching = still;
  }
}

void ForceModel::CombineReadings(const Pose& X_WT, std::size_t active, ForceResult* out) noexcept {
  const Vec3 p_WTo = X_WT.translation();
  const double aura = satellites_.aura_m;
  Vec3 sum = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  double max_f = 0.0;
  const bool point_shell = kind_ == ForceModelKind::kSurfaceSum || kind_ == ForceModelKind::kSurfaceMean;
  for (std::size_t k = 0; k < active; ++k) {
    const DirectReading& d = direct_[k];
    SatelliteState& st = states_[active_[k]];
    double x = d.x;
    Vec3 n = d.n;
    const double c = d.c;
    if (point_shell) {
      // VPS's tangent-plane force (see the header): depth below the plane ⟂ −s through the
      // nearest surface point, along the shell's inward normal −s.
      x = d.x > 0.0 ? d.x * std::max(0.0, -c) : 0.0;
      n = -d.s_W;
    } else if (d.stalk) {
      const double x_stalk = aura > 0.0 ? marches_[k].reading_m() : 0.0;
      const Vec3 n_stalk = aura > 0.0 ? marches_[k].normal_W() : Vec3::Zero();
      // With the region in front (c ≤ 0) the stalk only adds to a direct reading that is already
      // there, ramped in over kStalkBlend_m of direct depth: on a curved face the stalk meets the
      // surface sooner than the tangent plane, so taking it in full the moment the satellite
      // enters would make the reading jump from 0.
      // With the region behind (c > 0) the stalk counts in full from c = kStalkBlendCosine on,
      // and from c = 0 up to there it is ramped in, so that the reading and its normal do not
      // jump where c changes sign (a ray grazing one face may meet another head-on).
      const double ramp_by_depth = std::clamp(x / kStalkBlend_m, 0.0, 1.0);
      const double ramp_by_cosine = c > 0.0 ? std::min(1.0, c / kStalkBlendCosine) : 0.0;
      const double extra = std::max(ramp_by_depth, ramp_by_cosine) * std::max(0.0, x_stalk - x);
      // The region behind: the direct normal reflected, n − 2c·s (the face that meets the tool).
      if (c > 0.0) n -= 2.0 * c * d.s_W;
      if (c > 0.0 ? x_stalk > 0.0 : extra > 0.0) {
        // The stalk meets the region (behind) or reads deeper (in front): turn to its normal as
        // its excess grows over kStalkBlend_m, and with the region behind also as c grows to
        // kStalkBlendCosine.
        const double w = std::max(std::min(1.0, extra / kStalkBlend_m), ramp_by_cosine);
        const Vec3 blend = (1.0 - w) * n + w * n_stalk;
        n = blend.norm() > 1e-12 ? Vec3(blend.normalized()) : n_stalk;
      }
      x += extra;
      bool crossed = x > 0.0 && (c > 0.0 || extra > 0.0);
      // Past the middle of a thin structure, the face the root came in through.
      if (aura > 0.0) {
        const StalkMarch& march = marches_[k];
        EntrySide& entry = entry_[active_[k]];
        const bool was_remembered = entry.active();
        if (entry.Update(march.root_W(), march.root_phi_m(), march.root_normal_W(), d.s_W, margin_m_, aura, &x, &n)) {
          crossed = x > 0.0;
        }
        remembered_count_ += static_cast<int>(entry.active()) - static_cast<int>(was_remembered);
      }
      if (crossed) {
        st.crossed = true;
        ++out->crossed;
      }
    }
    if (!(x > 0.0)) continue;
    st.penetration_m = x;
    st.normal_W = n;
    const double magnitude = mapping_(x);
    st.force_W = magnitude * n;
    ++out->contacts;
    if (magnitude > max_f) max_f = magnitude;
    sum += st.force_W;
    torque += (st.p_W - p_WTo).cross(st.force_W);
  }

  out->max_satellite_force_N = max_f;
  out->sum_force_W = sum;
  out->sum_torque_W = torque;
}

void ForceModel::ForgetEntrySides() noexcept {
  for (EntrySide& e : entry_) e.Forget();
  remembered_count_ = 0;
}

void ForceModel::Aggregate(ForceResult* result) const noexcept {
  ForceResult& out = *result;
  const Vec3& sum = out.sum_force_W;
  const Vec3& torque = out.sum_torque_W;
  const double max_f = out.max_satellite_force_N;
  const double net = sum.norm();
  out.net_force_N = net;
  out.opposed = out.contacts > 1 && net < max_f * (1.0 - 1e-9);

  double scale = 1.0;
  switch (kind_) {
    case ForceModelKind::kMaxNormal:
    case ForceModelKind::kContinuousAura:
      scale = net > 0.0 ? std::min(max_f, net) / net : 0.0;
      break;
    case ForceModelKind::kSum:
    case ForceModelKind::kSurfaceSum:
    case ForceModelKind::kTipProbe:
      scale = 1.0;
      break;
    case ForceModelKind::kVps10:
      scale = 1.0 / std::max(1.0, out.contacts / 10.0);
      break;
    case ForceModelKind::kMean:
    case ForceModelKind::kSurfaceMean:
      scale = out.contacts > 0 ? 1.0 / out.contacts : 0.0;
      break;
  }
  out.fault = false;
  out.force_W = scale * sum;
  out.torque_W = scale * torque;
  if (!Finite(out.force_W) || !Finite(out.torque_W)) {
    out.force_W.setZero();
    out.torque_W.setZero();
    out.fault = true;
  }
}

ForceResult ForceModel::FromReadings(const ForceResult& readings) const noexcept {
  ForceResult out = readings;
  // A non-finite pose faults before any reading: every model returns the same empty result.
  if (readings.fault && Finite(readings.sum_force_W) && Finite(readings.sum_torque_W)) return out;
  Aggregate(&out);
  return out;
}

bool SameReadings(ForceModelKind a, ForceModelKind b) {
  auto group = [](ForceModelKind k) {
    switch (k) {
      case ForceModelKind::kMaxNormal:
      case ForceModelKind::kSum:
      case ForceModelKind::kVps10:
      case ForceModelKind::kMean:
        return 0;
      case ForceModelKind::kSurfaceSum:
      case ForceModelKind::kSurfaceMean:
        return 1;
      case ForceModelKind::kTipProbe:
        return 2;
      case ForceModelKind::kContinuousAura:
        return 3;
    }
    return 4;
  };
  return group(a) == group(b);
}

ForceModel MakeForceModel(ForceModelKind kind, const HapticsConfig& config) {
  switch (kind) {
    case ForceModelKind::kMaxNormal:
    case ForceModelKind::kSum:
    case ForceModelKind::kVps10:
    case ForceModelKind::kMean:
      return ForceModel(kind, MakeLayout(config.tool, config.layout), config.mapping, config.margin_m);
    case ForceModelKind::kSurfaceSum:
    case ForceModelKind::kSurfaceMean:
      return ForceModel(kind, MakePointShell(config.tool, config.pointshell_spacing_m), config.mapping, 0.0);
    case ForceModelKind::kTipProbe: {
      LayoutConfig tip = config.layout;
      tip.kind = LayoutKind::kTip;
      tip.aura_m = 0.0;
      return ForceModel(kind, MakeLayout(config.tool, tip), config.mapping, 0.0);
    }
    case ForceModelKind::kContinuousAura:
      return ForceModel(config.tool, config.layout.aura_m, config.mapping, config.margin_m);
  }
  throw std::invalid_argument("MakeForceModel: unknown model");
}

}  // namespace hapnav::haptics
