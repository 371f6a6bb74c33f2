#include "haptics/force_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace hapnav::haptics {
namespace {

constexpr std::array<ForceModelKind, 7> kAll = {
    ForceModelKind::kMaxNormal,  ForceModelKind::kSum,         ForceModelKind::kVps10,
    ForceModelKind::kMean,       ForceModelKind::kSurfaceSum,  ForceModelKind::kSurfaceMean,
    ForceModelKind::kTipProbe};

bool Finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

bool FinitePose(const Pose& X) {
  return X.matrix().allFinite();
}

}  // namespace

std::string_view ToString(ForceModelKind kind) {
  switch (kind) {
    case ForceModelKind::kMaxNormal: return "max_normal";
    case ForceModelKind::kSum: return "sum";
    case ForceModelKind::kVps10: return "vps10";
    case ForceModelKind::kMean: return "mean";
    case ForceModelKind::kSurfaceSum: return "surface_sum";
    case ForceModelKind::kSurfaceMean: return "surface_mean";
    case ForceModelKind::kTipProbe: return "tip_probe";
  }
  return "?";
}

std::optional<ForceModelKind> ParseForceModelKind(std::string_view name) {
  for (ForceModelKind k : kAll) {
    if (ToString(k) == name) return k;
  }
  return std::nullopt;
}

const std::array<ForceModelKind, 7>& AllForceModels() { return kAll; }

ForceModel::ForceModel(ForceModelKind kind, SatelliteSet satellites, MappingFunction mapping,
                       double margin_m)
    : kind_(kind), satellites_(std::move(satellites)), mapping_(std::move(mapping)), margin_m_(margin_m) {
  if (satellites_.points.empty()) {
    throw std::invalid_argument("ForceModel: the satellite set of model " + std::string(ToString(kind)) +
                                " is empty");
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    std::ostringstream msg;
    msg << "ForceModel: margin must be finite and >= 0, got " << margin_m;
    throw std::invalid_argument(msg.str());
  }
  states_.resize(satellites_.points.size());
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
}

double ForceModel::StalkReading(const DistanceField& field, const Vec3& root_W, const Vec3& s_W,
                                Vec3* normal_W, int* queries) const noexcept {
  const double aura = satellites_.aura_m;
  const FieldSample root = field.Evaluate(root_W);
  ++*queries;
  if (root.phi_m <= margin_m_) {
    // The tool's own surface is inside the margin band: extrapolate the root's depth outward.
    const double cr = root.normal_W.dot(s_W);
    *normal_W = cr > 0.0 ? Vec3(root.normal_W - 2.0 * cr * s_W) : root.normal_W;
    return margin_m_ - root.phi_m + aura * std::abs(cr);
  }
  // Ray march from the root to the level φ = m. Each step goes to where the ray meets the tangent
  // plane of the nearest surface point (gap / cos of incidence). For a convex region that plane
  // separates the ray point from the region, so the march never overshoots and converges in one
  // step on a flat face; elsewhere the step is capped at 1/kMinCosine sphere-tracing steps. Once a
  // step lands inside, the crossing is bracketed and the march goes on by Illinois regula falsi
  // inside the bracket (it cannot leave it, so it converges where trilinear voxel normals would
  // make the plane steps bounce); a bracket still open after the last step gives its
  // interpolated crossing.
  constexpr double kHitTolerance_m = 1e-8;
  constexpr double kMinCosine = 0.25;
  auto reading = [&](double t_hit, const FieldSample& at) {
    *normal_W = at.normal_W;
    return std::max(0.0, aura - t_hit) * std::max(0.0, -at.normal_W.dot(s_W));
  };
  double t = 0.0;
  double gap = root.phi_m - margin_m_;
  double cos_in = -root.normal_W.dot(s_W);
  double t_out = 0.0, gap_out = gap;  // the bracket: φ − m > 0 at t_out, < 0 at t_in
  double t_in = 0.0, gap_in = 0.0;
  double gap_before = gap;
  Vec3 last_normal = root.normal_W;
  bool bracketed = false;
  int kept_side = 0;  // Illinois: which end stayed put in the last step (+1 outside, −1 inside)
  for (int step = 0; step < kStalkTraceSteps; ++step) {
    if (!bracketed) {
      // Outside, not heading for the nearest surface and no nearer than the last point: the ray
      // has passed its closest approach and misses (exact for convex regions). A normal that
      // turns away while the gap still shrinks (trilinear voxel normals tilt near curved
      // surfaces) gets a plain sphere-tracing step instead, which cannot overshoot.
      if (cos_in <= 0.0 && (step == 0 || gap >= gap_before)) return 0.0;
      gap_before = gap;
      t += cos_in > 0.0 ? gap / std::max(cos_in, kMinCosine) : gap;
      if (t >= aura + kHitTolerance_m) return 0.0;  // the crossing lies beyond the satellite
    } else {
      t = t_out + gap_out * (t_in - t_out) / (gap_out - gap_in);
    }
    const FieldSample q = field.Evaluate(root_W + t * s_W);
    ++*queries;
    gap = q.phi_m - margin_m_;
    cos_in = -q.normal_W.dot(s_W);
    last_normal = q.normal_W;
    if (std::abs(gap) <= kHitTolerance_m) return reading(t, q);
    if (gap > 0.0) {
      if (bracketed && kept_side == +1) gap_in *= 0.5;
      t_out = t, gap_out = gap;
      kept_side = -1;
    } else {
      if (bracketed && kept_side == -1) gap_out *= 0.5;
      t_in = t, gap_in = gap;
      kept_side = +1;
      bracketed = true;
    }
  }
  if (bracketed) {
    const double t_hit = t_out + gap_out * (t_in - t_out) / (gap_out - gap_in);
    ++*queries;
    return reading(t_hit, field.Evaluate(root_W + t_hit * s_W));
  }
  // Still closing in (at grazing incidence the capped steps converge linearly): the crossing is
  // where the ray meets the last tangent plane. Without this the reading would drop to zero
  // whenever the last gap is just above the tolerance.
  if (gap > 0.0 && cos_in > 0.0) {
    const double t_hit = t + gap / cos_in;
    if (t_hit < aura) {
      *normal_W = last_normal;
      return (aura - t_hit) * cos_in;
    }
  }
  return 0.0;  // no crossing found within the steps: the stalk does not reach the region
}

ForceResult ForceModel::Evaluate(const Pose& X_WT, const DistanceField& field) noexcept {
  ForceResult out;
  if (!FinitePose(X_WT)) {
    out.fault = true;
    return out;
  }
  const Mat3 R_WT = X_WT.linear();
  const Vec3 p_WTo = X_WT.translation();
  const double aura = satellites_.aura_m;
  Vec3 sum = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  double max_f = 0.0;

  // Culling: φ is L-Lipschitz (L = field.lipschitz_bound()), so φ(p_i) ≥ φ(ref) − L·|p_i − ref|
  // for every reference point on the tool axis. A satellite whose bound reaches m + δ can neither touch nor need its stalk.
  std::array<double, kMaxReferences> phi_ref{};
  const std::size_t refs = references_T_.size();
  for (std::size_t r = 0; r < refs; ++r) {
    phi_ref[r] = field.Phi(X_WT * references_T_[r]);
    ++out.field_queries;
  }
  const double cull_at = margin_m_ + aura;
  const double lipschitz = field.lipschitz_bound();

  for (std::size_t i = 0; i < satellites_.points.size(); ++i) {
    const Satellite& sat = satellites_.points[i];
    SatelliteState& st = states_[i];
    st.p_W = X_WT * sat.p_T;
    st.crossed = false;
    st.in_bounds = true;
    if (refs > 0) {
      double bound = -std::numeric_limits<double>::infinity();
      for (std::size_t r = 0; r < refs; ++r) bound = std::max(bound, phi_ref[r] - lipschitz * reach_[i * refs + r]);
      if (bound >= cull_at) {
        st.penetration_m = 0.0;
        st.normal_W.setZero();
        st.force_W.setZero();
        continue;
      }
    }
    const Vec3 s_W = R_WT * sat.n_T;
    const FieldSample at = field.Evaluate(st.p_W);
    ++out.field_queries;
    st.in_bounds = at.in_bounds;
    if (!at.in_bounds) ++out.out_of_bounds;

    double x = margin_m_ - at.phi_m;
    Vec3 n = at.normal_W;
    const double c = n.dot(s_W);
    // Thin-structure rule (see the header): read the stalk too where the direct reading may be
    // short — inside the region, or with the region behind the satellite.
    // Outside with the region behind: the stalk lies within δ of the satellite, so it can meet the
    // region only if φ(p) < m + L·δ (L-Lipschitz; exact for any shape — a tangent-plane test would
    // be exact only for convex regions, and a voxel staircase is not convex).
    const bool stalk_may_hit = c > 0.0 && x > -lipschitz * aura;
    if (x > 0.0 || stalk_may_hit) {
      Vec3 n_stalk = Vec3::Zero();
      const double x_stalk =
          aura > 0.0 ? StalkReading(field, X_WT * sat.root_T, s_W, &n_stalk, &out.field_queries) : 0.0;
      // With the region in front (c ≤ 0) the stalk only adds to a direct reading that is already
      // there, ramped in over kStalkBlend_m of direct depth: on a curved face the stalk meets the
      // surface sooner than the tangent plane, so taking it in full the moment the satellite
      // enters would make the reading jump from 0.
      const double ramp = c > 0.0 ? 1.0 : std::clamp(x / kStalkBlend_m, 0.0, 1.0);
      const double extra = ramp * std::max(0.0, x_stalk - x);
      if (c > 0.0) {
        // The region is behind the satellite: only the stalk knows which face meets the tool.
        n = x_stalk > 0.0 ? n_stalk : Vec3(n - 2.0 * c * s_W);
      } else if (extra > 0.0) {
        // The stalk reads deeper: turn to its normal over a band of kStalkBlend_m.
        const double w = std::min(1.0, extra / kStalkBlend_m);
        const Vec3 blend = (1.0 - w) * n + w * n_stalk;
        n = blend.norm() > 1e-12 ? Vec3(blend.normalized()) : n_stalk;
      }
      x += extra;
      if (x > 0.0 && (c > 0.0 || extra > 0.0)) {
        st.crossed = true;
        ++out.crossed;
      }
    }
    if (!(x > 0.0)) {
      st.penetration_m = 0.0;
      st.normal_W.setZero();
      st.force_W.setZero();
      continue;
    }
    st.penetration_m = x;
    st.normal_W = n;
    const double magnitude = mapping_(x);
    st.force_W = magnitude * n;
    ++out.contacts;
    if (magnitude > max_f) max_f = magnitude;
    sum += st.force_W;
    torque += (st.p_W - p_WTo).cross(st.force_W);
  }

  out.max_satellite_force_N = max_f;
  out.sum_force_W = sum;
  out.sum_torque_W = torque;
  Aggregate(&out);
  return out;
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
      case ForceModelKind::kMean: return 0;
      case ForceModelKind::kSurfaceSum:
      case ForceModelKind::kSurfaceMean: return 1;
      case ForceModelKind::kTipProbe: return 2;
    }
    return 3;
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
    case ForceModelKind::kSurfaceMean: {
      LayoutOptions surface = config.layout;
      surface.count = static_cast<int>(MakeLayout(config.tool, config.layout).points.size());
      surface.kind = LayoutKind::kSurface;
      return ForceModel(kind, MakeLayout(config.tool, surface), config.mapping, 0.0);
    }
    case ForceModelKind::kTipProbe: {
      LayoutOptions tip = config.layout;
      tip.kind = LayoutKind::kTip;
      tip.aura_m = 0.0;
      return ForceModel(kind, MakeLayout(config.tool, tip), config.mapping, 0.0);
    }
  }
  throw std::invalid_argument("MakeForceModel: unknown model");
}

}  // namespace hapnav::haptics
