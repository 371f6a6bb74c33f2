#include "haptics/satellite_layout.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

const double kGoldenAngle = std::numbers::pi * (3.0 - std::sqrt(5.0));

Satellite MakeSatellite(const Vec3& p_T, const Vec3& n_T, double aura_m) {
  return Satellite{p_T, n_T, p_T - aura_m * n_T};
}

// Meridian arc length at which the area below reaches `target` (bisection; AreaBelow is monotone).
double ArcForArea(const RevolutionProfile& profile, double target) {
  double lo = 0.0, hi = profile.length();
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (profile.AreaBelow(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

constexpr ConfigCheck Require("MakeLayout");

std::vector<Satellite> Spiral(const RevolutionProfile& profile, int count, double aura_m) {
  std::vector<Satellite> points;
  points.reserve(static_cast<std::size_t>(count));
  const double total = profile.area();
  for (int k = 0; k < count; ++k) {
    const double s = ArcForArea(profile, total * (k + 0.5) / count);
    Vec3 p, n;
    profile.PointAt(s, kGoldenAngle * k, &p, &n);
    points.push_back(MakeSatellite(p, n, aura_m));
  }
  return points;
}

}  // namespace

std::string_view ToString(LayoutKind kind) {
  switch (kind) {
    case LayoutKind::kCube26:
      return "cube26";
    case LayoutKind::kRings:
      return "rings";
    case LayoutKind::kFibonacci:
      return "fibonacci";
    case LayoutKind::kSurface:
      return "surface";
    case LayoutKind::kTip:
      return "tip";
  }
  return "?";
}

std::optional<LayoutKind> ParseLayoutKind(std::string_view name) {
  for (LayoutKind k :
       {LayoutKind::kCube26, LayoutKind::kRings, LayoutKind::kFibonacci, LayoutKind::kSurface, LayoutKind::kTip}) {
    if (ToString(k) == name) return k;
  }
  return std::nullopt;
}

double LayoutSatelliteCount(const LayoutConfig& options) {
  switch (options.kind) {
    case LayoutKind::kCube26:
      return 26.0;
    case LayoutKind::kRings:
      return static_cast<double>(options.rings) * options.per_ring + 2.0;
    case LayoutKind::kFibonacci:
    case LayoutKind::kSurface:
      return static_cast<double>(options.count);
    case LayoutKind::kTip:
      return 1.0;
  }
  return 0.0;
}

SatelliteSet MakeLayout(const ToolShape& tool, const LayoutConfig& options) {
  const double aura = options.kind == LayoutKind::kSurface ? 0.0 : options.aura_m;
  const RevolutionProfile profile = AuraProfile(tool, aura);  // validates tool and aura
  SatelliteSet set;
  set.kind = options.kind;
  set.aura_m = aura;
  switch (options.kind) {
    case LayoutKind::kCube26:
      for (int i = -1; i <= 1; ++i) {
        for (int j = -1; j <= 1; ++j) {
          for (int k = -1; k <= 1; ++k) {
            if (i == 0 && j == 0 && k == 0) continue;
            const Vec3 d = Vec3(i, j, k).normalized();
            set.points.push_back(MakeSatellite(profile.SupportPoint(d), d, aura));
          }
        }
      }
      break;
    case LayoutKind::kRings: {
      Require(options.rings >= 1, "rings", ">= 1", options.rings);
      Require(options.per_ring >= 1, "per_ring", ">= 1", options.per_ring);
      const double rho = profile.a + profile.b;
      for (int r = 0; r < options.rings; ++r) {
        const double z = options.rings == 1 ? 0.5 * (profile.z0 + profile.z1)
                                            : profile.z0 + (profile.z1 - profile.z0) * r / (options.rings - 1);
        const double stagger = (r % 2 == 1) ? std::numbers::pi / options.per_ring : 0.0;
        for (int m = 0; m < options.per_ring; ++m) {
          const double theta = 2.0 * std::numbers::pi * m / options.per_ring + stagger;
          const Vec3 n(std::cos(theta), std::sin(theta), 0.0);
          set.points.push_back(MakeSatellite(Vec3(rho * n.x(), rho * n.y(), z), n, aura));
        }
      }
      set.points.push_back(MakeSatellite(Vec3(0, 0, profile.z0 - profile.b), -Vec3::UnitZ(), aura));
      set.points.push_back(MakeSatellite(Vec3(0, 0, profile.z1 + profile.b), Vec3::UnitZ(), aura));
      break;
    }
    case LayoutKind::kFibonacci:
    case LayoutKind::kSurface:
      Require(options.count >= 1, "count", ">= 1", options.count);
      set.points = Spiral(profile, options.count, aura);
      break;
    case LayoutKind::kTip:
      set.points.push_back(MakeSatellite(Vec3(0, 0, profile.z0 - profile.b), -Vec3::UnitZ(), aura));
      break;
  }
  return set;
}

SatelliteSet MakePointShell(const ToolShape& tool, double spacing_m) {
  const RevolutionProfile profile = AuraProfile(tool, 0.0);  // validates the tool
  if (!std::isfinite(spacing_m) || spacing_m <= 0.0) {
    throw std::invalid_argument("MakePointShell: the point-shell spacing must be finite and > 0 m, got " +
                                std::to_string(spacing_m));
  }
  const double count = std::ceil(profile.area() / (spacing_m * spacing_m));
  if (!(count <= kMaxPointShellPoints)) {
    throw std::invalid_argument("MakePointShell: a point-shell spacing of " + std::to_string(spacing_m * 1e3) +
                                " mm gives " + std::to_string(count) + " points on this tool, more than " +
                                std::to_string(kMaxPointShellPoints) + "; use a coarser spacing");
  }
  SatelliteSet set;
  set.kind = LayoutKind::kSurface;
  set.aura_m = 0.0;
  set.points = Spiral(profile, std::max(1, static_cast<int>(count)), 0.0);
  return set;
}

double LargestNormalGap(const SatelliteSet& set) {
  // Dense near-uniform directions on the unit sphere (Fibonacci sphere).
  constexpr int kSamples = 20000;
  double worst = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / kSamples;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 u(rho * std::cos(kGoldenAngle * k), rho * std::sin(kGoldenAngle * k), z);
    double best = -1.0;
    for (const Satellite& s : set.points) best = std::max(best, u.dot(s.n_T));
    worst = std::max(worst, std::acos(std::clamp(best, -1.0, 1.0)));
  }
  return worst;
}

}  // namespace hapnav::haptics
