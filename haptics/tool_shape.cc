#include "haptics/tool_shape.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

}  // namespace

void ToolShape::Validate() const {
  constexpr ConfigCheck Require("ToolShape");
  Require.Positive("radius_m", radius_m);
  Require.Positive("length_m", length_m);
  if (kind == ToolShapeKind::kCapsule) {
    Require(length_m >= 2.0 * radius_m, "length_m", "for a capsule >= 2 * radius_m = " + std::to_string(2.0 * radius_m),
            length_m);
  }
}

RevolutionProfile AuraProfile(const ToolShape& tool, double aura_m) {
  tool.Validate();
  if (!std::isfinite(aura_m) || aura_m < 0.0) {
    throw std::invalid_argument("AuraProfile: aura must be finite and >= 0, got " + std::to_string(aura_m));
  }
  RevolutionProfile p;
  if (tool.kind == ToolShapeKind::kCylinder) {
    p.z0 = 0.0;
    p.z1 = tool.length_m;
    p.a = tool.radius_m;
    p.b = aura_m;
  } else {
    p.z0 = tool.radius_m;
    p.z1 = tool.length_m - tool.radius_m;
    p.a = 0.0;
    p.b = tool.radius_m + aura_m;
  }
  return p;
}

double RevolutionProfile::length() const { return 2.0 * a + 2.0 * kHalfPi * b + (z1 - z0); }

void RevolutionProfile::PointAt(double s, double theta, Vec3* p_T, Vec3* n_T) const {
  const double c = std::cos(theta);
  const double sn = std::sin(theta);
  const double rim = kHalfPi * b;
  const double side = z1 - z0;
  double rho = 0.0, z = 0.0, nr = 0.0, nz = 0.0;
  s = std::clamp(s, 0.0, length());
  if (s <= a) {  // bottom disc
    rho = s;
    z = z0 - b;
    nz = -1.0;
  } else if (s <= a + rim) {  // bottom rim
    const double alpha = b > 0.0 ? (s - a) / b : 0.0;
    rho = a + b * std::sin(alpha);
    z = z0 - b * std::cos(alpha);
    nr = std::sin(alpha);
    nz = -std::cos(alpha);
  } else if (s <= a + rim + side) {  // side
    rho = a + b;
    z = z0 + (s - a - rim);
    nr = 1.0;
  } else if (s <= a + 2.0 * rim + side) {  // top rim
    const double alpha = b > 0.0 ? (s - a - rim - side) / b : 0.0;
    rho = a + b * std::cos(alpha);
    z = z1 + b * std::sin(alpha);
    nr = std::cos(alpha);
    nz = std::sin(alpha);
  } else {  // top disc
    rho = length() - s;
    z = z1 + b;
    nz = 1.0;
  }
  *p_T = Vec3(rho * c, rho * sn, z);
  *n_T = Vec3(nr * c, nr * sn, nz);
}

double RevolutionProfile::AreaBelow(double s) const {
  const double two_pi = 2.0 * std::numbers::pi;
  const double rim = kHalfPi * b;
  const double side = z1 - z0;
  s = std::clamp(s, 0.0, length());
  double area = 0.0;
  // Each segment's area element is 2π ρ ds.
  const double disc = std::min(s, a);
  area += std::numbers::pi * disc * disc;
  if (s <= a) return area;
  if (b > 0.0) {
    const double alpha = std::min(s - a, rim) / b;
    area += two_pi * b * (a * alpha + b * (1.0 - std::cos(alpha)));
  }
  if (s <= a + rim) return area;
  area += two_pi * (a + b) * std::min(s - a - rim, side);
  if (s <= a + rim + side) return area;
  if (b > 0.0) {
    const double alpha = std::min(s - a - rim - side, rim) / b;
    area += two_pi * b * (a * alpha + b * std::sin(alpha));
  }
  if (s <= a + 2.0 * rim + side) return area;
  const double top = length() - s;  // remaining radius of the top disc
  area += std::numbers::pi * (a * a - top * top);
  return area;
}

Vec3 RevolutionProfile::SupportPoint(const Vec3& d) const {
  const Vec3 u = d.normalized();
  const double radial = std::hypot(u.x(), u.y());
  Vec3 core(0.0, 0.0, 0.5 * (z0 + z1));
  if (radial > 1e-12) {
    core.x() = a * u.x() / radial;
    core.y() = a * u.y() / radial;
  }
  if (u.z() > 1e-12) core.z() = z1;
  if (u.z() < -1e-12) core.z() = z0;
  return core + b * u;
}

}  // namespace hapnav::haptics
