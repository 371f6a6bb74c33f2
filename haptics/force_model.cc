#include "haptics/force_model.h"

#include <algorithm>
#include <cmath>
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
}

double ForceModel::StalkReading(const DistanceField& field, const Vec3& root_W, const Vec3& s_W,
                                Vec3* normal_W) const noexcept {
  const double aura = satellites_.aura_m;
  const FieldSample root = field.Evaluate(root_W);
  if (root.phi_m <= margin_m_) {
    // The tool's own surface is inside the margin band: extrapolate the root's depth outward.
    const double cr = root.normal_W.dot(s_W);
    *normal_W = cr > 0.0 ? Vec3(root.normal_W - 2.0 * cr * s_W) : root.normal_W;
    return margin_m_ - root.phi_m + aura * std::abs(cr);
  }
  // Sphere tracing: φ is 1-Lipschitz, so a step of φ − m never jumps over the level φ = m.
  constexpr double kHitTolerance_m = 1e-7;
  double t = root.phi_m - margin_m_;
  for (int step = 0; step < kStalkTraceSteps && t < aura; ++step) {
    const FieldSample q = field.Evaluate(root_W + t * s_W);
    const double gap = q.phi_m - margin_m_;
    if (gap <= kHitTolerance_m) {
      // Finish with one Newton step along the ray, exact for a flat face.
      const double cos_in = -q.normal_W.dot(s_W);
      if (cos_in > 0.1) t += gap / cos_in;
      *normal_W = q.normal_W;
      return std::max(0.0, aura - t) * std::max(0.0, cos_in);
    }
    t += gap;
  }
  return 0.0;  // the stalk does not reach the region (or the trace did not converge: no reading)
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

  for (std::size_t i = 0; i < satellites_.points.size(); ++i) {
    const Satellite& sat = satellites_.points[i];
    SatelliteState& st = states_[i];
    st.p_W = X_WT * sat.p_T;
    const Vec3 s_W = R_WT * sat.n_T;
    const FieldSample at = field.Evaluate(st.p_W);
    st.in_bounds = at.in_bounds;
    st.crossed = false;
    if (!at.in_bounds) ++out.out_of_bounds;

    double x = margin_m_ - at.phi_m;
    Vec3 n = at.normal_W;
    const double c = n.dot(s_W);
    // Thin-structure rule (see the header): read the stalk too where the direct reading may be
    // short — inside the region, or with the region behind the satellite.
    if (x > 0.0 || (c > 0.0 && x > -aura)) {
      Vec3 n_stalk = Vec3::Zero();
      const double x_stalk = aura > 0.0 ? StalkReading(field, X_WT * sat.root_T, s_W, &n_stalk) : 0.0;
      const double extra = std::max(0.0, x_stalk - x);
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

  const double net = sum.norm();
  out.max_satellite_force_N = max_f;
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
  out.force_W = scale * sum;
  out.torque_W = scale * torque;
  if (!Finite(out.force_W) || !Finite(out.torque_W)) {
    out.force_W.setZero();
    out.torque_W.setZero();
    out.fault = true;
  }
  return out;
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
