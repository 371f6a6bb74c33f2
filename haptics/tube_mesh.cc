#include "haptics/tube_mesh.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hapnav::haptics {
namespace {

Vec3 AnyPerpendicular(const Vec3& t) {
  const Vec3 seed = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (seed - seed.dot(t) * t).normalized();
}

}  // namespace

std::vector<Vec3> SmoothCurve(const std::vector<Vec3>& control, int per_segment) {
  if (control.size() < 2) throw std::invalid_argument("SmoothCurve: needs at least 2 control points");
  if (per_segment < 1) throw std::invalid_argument("SmoothCurve: per_segment must be >= 1");
  std::vector<Vec3> out;
  const std::size_t n = control.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3& p0 = control[i == 0 ? 0 : i - 1];
    const Vec3& p1 = control[i];
    const Vec3& p2 = control[i + 1];
    const Vec3& p3 = control[i + 2 < n ? i + 2 : n - 1];
    for (int k = 0; k < per_segment; ++k) {
      const double t = static_cast<double>(k) / per_segment;
      const double t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                           (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3));
    }
  }
  out.push_back(control.back());
  return out;
}

TriangleMesh MakeTubeMesh(const std::vector<Vec3>& c, double radius, int sides, int cap_rings) {
  if (c.size() < 2) throw std::invalid_argument("MakeTubeMesh: needs at least 2 centre-line points");
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw std::invalid_argument("MakeTubeMesh: radius must be finite and > 0, got " + std::to_string(radius));
  }
  if (sides < 3 || cap_rings < 1) throw std::invalid_argument("MakeTubeMesh: needs sides >= 3 and cap_rings >= 1");
  const std::size_t n = c.size();
  std::vector<Vec3> tangent(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = c[i == 0 ? 0 : i - 1], b = c[i + 1 < n ? i + 1 : n - 1];
    if ((b - a).norm() == 0.0)
      throw std::invalid_argument("MakeTubeMesh: consecutive points coincide at " + std::to_string(i));
    tangent[i] = (b - a).normalized();
  }
  // Parallel transport of the cross-section frame along the curve.
  std::vector<Vec3> u(n), v(n);
  u[0] = AnyPerpendicular(tangent[0]);
  for (std::size_t i = 1; i < n; ++i) {
    const Vec3 w = u[i - 1] - u[i - 1].dot(tangent[i]) * tangent[i];
    u[i] = w.norm() > 1e-9 ? Vec3(w.normalized()) : AnyPerpendicular(tangent[i]);
  }
  for (std::size_t i = 0; i < n; ++i) v[i] = tangent[i].cross(u[i]);

  TriangleMesh mesh;
  // Rings: cap rings at the start (from the pole outward), the body, cap rings at the end.
  std::vector<std::pair<Vec3, double>> ring_centre_radius;  // centre and ring radius, frame index
  std::vector<std::size_t> ring_frame;
  for (int k = cap_rings; k >= 1; --k) {
    const double a = 0.5 * std::numbers::pi * k / (cap_rings + 1);
    ring_centre_radius.emplace_back(c[0] - radius * std::sin(a) * tangent[0], radius * std::cos(a));
    ring_frame.push_back(0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    ring_centre_radius.emplace_back(c[i], radius);
    ring_frame.push_back(i);
  }
  for (int k = 1; k <= cap_rings; ++k) {
    const double a = 0.5 * std::numbers::pi * k / (cap_rings + 1);
    ring_centre_radius.emplace_back(c[n - 1] + radius * std::sin(a) * tangent[n - 1], radius * std::cos(a));
    ring_frame.push_back(n - 1);
  }
  for (std::size_t r = 0; r < ring_centre_radius.size(); ++r) {
    const auto& [centre, rho] = ring_centre_radius[r];
    const std::size_t f = ring_frame[r];
    for (int s = 0; s < sides; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / sides;
      mesh.vertices.push_back(centre + rho * (std::cos(phi) * u[f] + std::sin(phi) * v[f]));
    }
  }
  const int rings = static_cast<int>(ring_centre_radius.size());
  const int start_pole = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(c[0] - radius * tangent[0]);
  const int end_pole = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(c[n - 1] + radius * tangent[n - 1]);

  auto at = [sides](int ring, int s) { return ring * sides + (s % sides); };
  // Side quads, wound so that normals point away from the centre line: with (radial, azimuth,
  // tangent) right-handed, azimuth × tangent is radial.
  for (int r = 0; r + 1 < rings; ++r) {
    for (int s = 0; s < sides; ++s) {
      mesh.triangles.emplace_back(at(r, s), at(r, s + 1), at(r + 1, s + 1));
      mesh.triangles.emplace_back(at(r, s), at(r + 1, s + 1), at(r + 1, s));
    }
  }
  for (int s = 0; s < sides; ++s) {
    mesh.triangles.emplace_back(start_pole, at(0, s + 1), at(0, s));
    mesh.triangles.emplace_back(end_pole, at(rings - 1, s), at(rings - 1, s + 1));
  }
  return mesh;
}

}  // namespace hapnav::haptics
