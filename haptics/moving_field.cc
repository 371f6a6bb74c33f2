#include "haptics/moving_field.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace hapnav::haptics {
namespace {

void CheckRigid(const Pose& X, const char* function) {
  if (!X.matrix().allFinite()) throw std::invalid_argument(std::string(function) + ": X_WO is not finite");
  const Mat3 R = X.linear();
  const double orthonormality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (orthonormality > 1e-9 || std::abs(det - 1.0) > 1e-9) {
    throw std::invalid_argument(std::string(function) + ": X_WO is not rigid (|RᵀR − I| = " +
                                std::to_string(orthonormality) + ", det R = " + std::to_string(det) + ")");
  }
}

}  // namespace

MovingField::MovingField(std::shared_ptr<const DistanceField> inner, const Pose& X_WO) : inner_(std::move(inner)) {
  if (!inner_) throw std::invalid_argument("MovingField: inner field is null");
  set_X_WO(X_WO);
}

void MovingField::set_X_WO(const Pose& X_WO) {
  CheckRigid(X_WO, "MovingField::set_X_WO");
  X_WO_ = X_WO;
  R_OW_ = X_WO.linear().transpose();
}

FieldSample MovingField::Evaluate(const Vec3& p_W) const noexcept {
  const Vec3 p_O = R_OW_ * (p_W - X_WO_.translation());
  FieldSample s = inner_->Evaluate(p_O);
  s.normal_W = X_WO_.linear() * s.normal_W;
  return s;
}

double MovingField::Phi(const Vec3& p_W) const noexcept { return inner_->Phi(R_OW_ * (p_W - X_WO_.translation())); }

void MovingField::EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept {
  Vec3 p_O[kChunk];
  for (int first = 0; first < n; first += kChunk) {
    const int count = n - first < kChunk ? n - first : kChunk;
    for (int m = 0; m < count; ++m) p_O[m] = R_OW_ * (p_W[first + m] - X_WO_.translation());
    inner_->EvaluateMany(p_O, count, out + first);
    for (int m = 0; m < count; ++m) out[first + m].normal_W = X_WO_.linear() * out[first + m].normal_W;
  }
}

void MovingField::PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept {
  Vec3 p_O[kChunk];
  for (int first = 0; first < n; first += kChunk) {
    const int count = n - first < kChunk ? n - first : kChunk;
    for (int m = 0; m < count; ++m) p_O[m] = R_OW_ * (p_W[first + m] - X_WO_.translation());
    inner_->PhiMany(p_O, count, phi_m + first);
  }
}

FieldState MovingField::state() const noexcept {
  const FieldState inner = inner_->state();
  if (inner.shape == 0) return {};
  return {inner.shape, X_WO_ * inner.X_WO};
}

}  // namespace hapnav::haptics
