#include "haptics/stability_probes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

Region RegionLike(const RegionConfig& base, RegionShape shape) {
  RegionConfig o = base;
  o.shape = shape;
  return MakeRegion(o);
}

Spread SpreadOf(std::vector<double> magnitudes) {
  Spread s;
  const auto [lo, hi] = std::minmax_element(magnitudes.begin(), magnitudes.end());
  s.value = *lo > 0.0 ? *hi / *lo : std::numeric_limits<double>::infinity();
  s.magnitudes = std::move(magnitudes);
  return s;
}

}  // namespace

ProbeRegions MakeProbeRegions(const RegionConfig& base) {
  return ProbeRegions{RegionLike(base, RegionShape::kPlane), RegionLike(base, RegionShape::kSphere),
                      RegionLike(base, RegionShape::kCylinder), RegionLike(base, RegionShape::kCorner),
                      RegionLike(base, RegionShape::kOblique)};
}

Mat3 RotationWithZAxis(const Vec3& axis_W) {
  const Vec3 z = axis_W.normalized();
  // Seed the x axis with the world axis least aligned with z.
  Vec3 seed = Vec3::UnitX();
  if (std::abs(z.x()) > std::abs(z.y()) && std::abs(z.x()) > std::abs(z.z())) seed = Vec3::UnitY();
  const Vec3 x = (seed - seed.dot(z) * z).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Pose HeadOnPose(RegionShape shape, const ToolShape& tool, double depth_m) {
  Pose X = Pose::Identity();
  switch (shape) {
    case RegionShape::kPlane:
    case RegionShape::kSphere:
    case RegionShape::kCylinder:
      X.translation() = Vec3(0, 0, -depth_m);
      return X;
    case RegionShape::kCorner:
      X.translation() = Vec3(tool.radius_m - depth_m, 0, -depth_m);
      return X;
    case RegionShape::kOblique: {
      const Vec3 n = ObliqueWallNormal();
      X.linear() = RotationWithZAxis(n);
      X.translation() = -depth_m * n;
      return X;
    }
    case RegionShape::kGap:
      break;
  }
  throw std::invalid_argument("HeadOnPose: the gap has no head-on pose");
}

Spread CountSpread(ForceModelKind kind, const HapticsConfig& config, const DistanceField& field, const Pose& X_WT,
                   const ProbeConfig& settings) {
  std::vector<double> magnitudes;
  for (int n : settings.counts) {
    HapticsConfig c = config;
    c.layout.kind = LayoutKind::kFibonacci;
    c.layout.count = n;
    ForceModel model = MakeForceModel(kind, c);
    magnitudes.push_back(model.Evaluate(X_WT, field).force_W.norm());
  }
  if (kind == ForceModelKind::kTipProbe) {
    Spread s;
    s.value = 1.0;
    s.magnitudes = std::move(magnitudes);
    return s;
  }
  return SpreadOf(std::move(magnitudes));
}

Spread ShapeSpread(ForceModelKind kind, const HapticsConfig& config, const ProbeRegions& regions,
                   const ProbeConfig& settings) {
  ForceModel model = MakeForceModel(kind, config);
  std::vector<double> magnitudes;
  for (const Region* r : {&regions.plane, &regions.sphere, &regions.cylinder, &regions.corner}) {
    const Pose X = HeadOnPose(r->shape, config.tool, settings.depth_m);
    magnitudes.push_back(model.Evaluate(X, *r->field).force_W.norm());
  }
  return SpreadOf(std::move(magnitudes));
}

double Ripple(ForceModelKind kind, const HapticsConfig& config, const ProbeRegions& regions,
              const ProbeConfig& settings) {
  ForceModel model = MakeForceModel(kind, config);
  const Vec3 n = ObliqueWallNormal();
  const Vec3 t(1.0, 0.37, 0.0);
  const Vec3 u = (t - t.dot(n) * n).normalized();  // a sliding direction in the wall, off-grid
  Pose X = HeadOnPose(RegionShape::kOblique, config.tool, settings.depth_m);
  const Vec3 start = X.translation() - 0.5 * settings.ripple_length_m * u;
  double sum = 0.0, sum_sq = 0.0;
  const int count = std::max(2, settings.ripple_samples);
  for (int k = 0; k < count; ++k) {
    X.translation() = start + settings.ripple_length_m * k / (count - 1) * u;
    const double mag = model.Evaluate(X, *regions.oblique.field).force_W.norm();
    sum += mag;
    sum_sq += mag * mag;
  }
  const double mean = sum / count;
  if (!(mean > 0.0)) return std::numeric_limits<double>::infinity();
  const double var = std::max(0.0, sum_sq / count - mean * mean);
  return std::sqrt(var) / mean;
}

double LoopEnergy(ForceModelKind kind, const HapticsConfig& config, const DistanceField& field, const Pose& X_WT,
                  const Vec3& u_in, const Vec3& v_in, const ProbeConfig& settings) {
  ForceModel model = MakeForceModel(kind, config);
  const Vec3 u = u_in.normalized();
  const Vec3 v = (v_in - v_in.dot(u) * u).normalized();
  const Vec3 centre = X_WT.translation();
  const double r = settings.loop_radius_m;
  const int steps = std::max(8, settings.loop_steps);
  Pose X = X_WT;
  auto at = [&](int k) {
    const double a = 2.0 * std::numbers::pi * k / steps;
    return Vec3(centre + r * (std::cos(a) * u + std::sin(a) * v));
  };
  X.translation() = at(0);
  Vec3 f_prev = model.Evaluate(X, field).force_W;
  Vec3 p_prev = X.translation();
  double work = 0.0;
  for (int k = 1; k <= steps; ++k) {
    X.translation() = at(k);
    const Vec3 f = model.Evaluate(X, field).force_W;
    work += 0.5 * (f + f_prev).dot(X.translation() - p_prev);  // trapezoid rule
    f_prev = f;
    p_prev = X.translation();
  }
  return std::abs(work);
}

}  // namespace hapnav::haptics
