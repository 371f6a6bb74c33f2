#include "haptics/analytic_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

// Below this offset (m) from a medial point the direction is numerically undefined (squares
// underflow); far below any physical scale.
constexpr double kMedialEpsilon = 1e-100;

[[noreturn]] void Fail(const char* where, const std::string& what) {
  throw std::invalid_argument(std::string(where) + ": " + what);
}

}  // namespace

PlaneField::PlaneField(const Vec3& point_W, const Vec3& normal_W) : point_W_(point_W) {
  ConfigCheck("PlaneField").Finite("point_W", point_W);
  ConfigCheck("PlaneField").Finite("normal_W", normal_W);
  const double norm = normal_W.norm();
  RequireField(norm > 0.0 && std::isfinite(norm), "PlaneField", "normal_W", "non-zero", normal_W);
  normal_W_ = normal_W / norm;
}

FieldSample PlaneField::Evaluate(const Vec3& p_W) const noexcept {
  return {normal_W_.dot(p_W - point_W_), normal_W_, true};
}

SphereField::SphereField(const Vec3& centre_W, double radius_m) : centre_W_(centre_W), radius_m_(radius_m) {
  ConfigCheck("SphereField").Finite("centre_W", centre_W);
  ConfigCheck("SphereField").Positive("radius_m", radius_m);
}

FieldSample SphereField::Evaluate(const Vec3& p_W) const noexcept {
  const Vec3 d = p_W - centre_W_;
  const double r = d.norm();
  return {r - radius_m_, r > kMedialEpsilon ? Vec3(d / r) : Vec3::UnitX(), true};
}

CapsuleField::CapsuleField(const Vec3& a_W, const Vec3& b_W, double radius_m)
    : a_W_(a_W), b_W_(b_W), radius_m_(radius_m) {
  ConfigCheck("CapsuleField").Finite("a_W", a_W);
  ConfigCheck("CapsuleField").Finite("b_W", b_W);
  ConfigCheck("CapsuleField").Positive("radius_m", radius_m);
  axis_ = b_W - a_W;
  const double length2 = axis_.squaredNorm();
  if (!std::isfinite(length2)) Fail("CapsuleField", "the segment a_W–b_W is too long to represent");
  inv_length2_ = length2 > 0.0 ? 1.0 / length2 : 0.0;
  axis_normal_W_ = Vec3::UnitX();
  if (length2 > 0.0) {
    const Vec3 u = axis_ / std::sqrt(length2);
    int least = 0;
    for (int a = 1; a < 3; ++a) {
      if (std::abs(u[a]) < std::abs(u[least])) least = a;
    }
    axis_normal_W_ = u.cross(Vec3::Unit(least)).normalized();
  }
}

FieldSample CapsuleField::Evaluate(const Vec3& p_W) const noexcept {
  const double t = std::clamp((p_W - a_W_).dot(axis_) * inv_length2_, 0.0, 1.0);
  const Vec3 d = p_W - (a_W_ + t * axis_);
  const double r = d.norm();
  return {r - radius_m_, r > kMedialEpsilon ? Vec3(d / r) : axis_normal_W_, true};
}

BoxField::BoxField(const Pose& X_WB, const Vec3& half_extents_m) : X_WB_(X_WB), half_extents_m_(half_extents_m) {
  if (!X_WB.matrix().allFinite()) Fail("BoxField", "X_WB must be finite");
  const Mat3 R = X_WB.linear();
  const double error = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(error <= 1e-9) || !(R.determinant() > 0.0)) {
    std::ostringstream msg;
    msg << "X_WB rotation must be orthonormal with det +1 (|RᵀR − I| = " << error << ", det = " << R.determinant()
        << ")";
    Fail("BoxField", msg.str());
  }
  for (int a = 0; a < 3; ++a) {
    ConfigCheck("BoxField").Positive("half_extents_m[" + std::to_string(a) + "]", half_extents_m[a]);
  }
  X_BW_ = X_WB.inverse(Eigen::Isometry);
}

FieldSample BoxField::Evaluate(const Vec3& p_W) const noexcept {
  const Vec3 p_B = X_BW_ * p_W;
  const Vec3 q = p_B.cwiseAbs() - half_extents_m_;
  const Vec3 sign = p_B.unaryExpr([](double x) { return x >= 0.0 ? 1.0 : -1.0; });
  FieldSample out;
  const Vec3 outside = q.cwiseMax(0.0);
  const double out_norm = outside.norm();
  if (out_norm > 0.0) {
    out.phi_m = out_norm;
    out.normal_W = X_WB_.linear() * (sign.cwiseProduct(outside) / out_norm);
  } else {
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (q[a] > q[axis]) axis = a;
    }
    out.phi_m = q[axis];
    out.normal_W = X_WB_.linear().col(axis) * sign[axis];
  }
  return out;
}

UnionField::UnionField(std::vector<std::shared_ptr<const DistanceField>> members) : members_(std::move(members)) {
  for (std::size_t i = 0; i < members_.size(); ++i) {
    if (!members_[i]) Fail("UnionField", "member " + std::to_string(i) + " is null");
    lipschitz_ = std::max(lipschitz_, members_[i]->lipschitz_bound());
    level_tolerance_m_ = std::max(level_tolerance_m_, members_[i]->level_tolerance_m());
  }
}

FieldSample UnionField::Evaluate(const Vec3& p_W) const noexcept {
  FieldSample best{std::numeric_limits<double>::infinity(), Vec3::Zero(), true};
  for (const auto& member : members_) {
    const FieldSample s = member->Evaluate(p_W);
    if (s.phi_m < best.phi_m) best = s;
    if (std::isnan(s.phi_m)) return s;  // propagate a non-finite query
  }
  return best;
}

}  // namespace hapnav::haptics
