#include "haptics/label_volume.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hapnav::haptics {
namespace {

template <typename Derived>
std::string FormatVector(const Eigen::MatrixBase<Derived>& v) {
  std::ostringstream out;
  out << '(';
  for (Eigen::Index i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v(i);
  out << ')';
  return out.str();
}

std::string FormatMatrix(const Mat3& m) {
  std::ostringstream out;
  out << '[';
  for (int r = 0; r < 3; ++r) out << (r ? ", " : "") << FormatVector(m.row(r));
  out << ']';
  return out.str();
}

// X_WV must be a finite rigid transform: Isometry3d::inverse() assumes an orthonormal rotation.
void CheckPose(const Pose& X_WV, const char* function) {
  const Mat3 R = X_WV.linear();
  // Products of a few rotations stay orthonormal to ~1e-15; 1e-9 only rejects real mistakes.
  constexpr double kOrthonormalTolerance = 1e-9;
  const bool finite = X_WV.matrix().allFinite();
  if (!finite || (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > kOrthonormalTolerance ||
      R.determinant() < 0.0) {
    throw std::invalid_argument(std::string(function) +
                                ": X_WV must be a finite rigid transform (orthonormal rotation, det +1), got "
                                "rotation " +
                                FormatMatrix(R) + " and translation " + FormatVector(X_WV.translation()));
  }
}

}  // namespace

LabelVolume::LabelVolume(const Index3& dims, const Vec3& origin_V, const Vec3& spacing_m, const Mat3& direction,
                         const Pose& X_WV)
    : dims_(dims), origin_V_(origin_V), spacing_m_(spacing_m), direction_(direction), X_WV_(X_WV) {
  if ((dims.array() < 1).any()) {
    throw std::invalid_argument("LabelVolume: dims must all be >= 1, got " + FormatVector(dims));
  }
  const double count = static_cast<double>(dims.x()) * dims.y() * dims.z();
  if (count > static_cast<double>(std::vector<Label>().max_size())) {
    throw std::invalid_argument("LabelVolume: dims " + FormatVector(dims) + " give more voxels than can be stored");
  }
  if (!spacing_m.allFinite() || (spacing_m.array() <= 0.0).any()) {
    throw std::invalid_argument("LabelVolume: spacing must be finite and positive, got " + FormatVector(spacing_m));
  }
  if (!origin_V.allFinite()) {
    throw std::invalid_argument("LabelVolume: origin must be finite, got " + FormatVector(origin_V));
  }
  const double det = direction.determinant();
  if (!direction.allFinite() || !(std::abs(det) > 1e-12)) {
    std::ostringstream det_text;
    det_text << det;
    throw std::invalid_argument("LabelVolume: direction must be finite and invertible (|det| > 1e-12), got " +
                                FormatMatrix(direction) + " with det " + det_text.str());
  }
  CheckPose(X_WV, "LabelVolume");
  index_to_volume_ = direction * spacing_m.asDiagonal();
  volume_to_index_ = index_to_volume_.inverse();
  labels_.assign(
      static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(dims.z()),
      Label{0});
}

void LabelVolume::set_X_WV(const Pose& X_WV) {
  CheckPose(X_WV, "LabelVolume::set_X_WV");
  X_WV_ = X_WV;
}

bool LabelVolume::Contains(const Index3& ijk) const {
  return (ijk.array() >= 0).all() && (ijk.array() < dims_.array()).all();
}

Vec3 LabelVolume::IndexToVolume(const Vec3& ijk) const { return origin_V_ + index_to_volume_ * ijk; }

Vec3 LabelVolume::IndexToWorld(const Vec3& ijk) const { return X_WV_ * IndexToVolume(ijk); }

Vec3 LabelVolume::WorldToIndex(const Vec3& p_W) const {
  // Undo each step of IndexToWorld in reverse order (better conditioned than one folded affine).
  const Vec3 p_V = X_WV_.linear().transpose() * (p_W - X_WV_.translation());
  return volume_to_index_ * (p_V - origin_V_);
}

Eigen::Matrix<double, 3, 4> LabelVolume::WorldToIndexAffine() const {
  // ijk = M Rᵀ (p_W − t) − M o = (M Rᵀ) p_W − M (Rᵀ t + o)
  const Mat3 Rt = X_WV_.linear().transpose();
  Eigen::Matrix<double, 3, 4> affine;
  affine.leftCols<3>() = volume_to_index_ * Rt;
  affine.col(3) = -volume_to_index_ * (Rt * X_WV_.translation() + origin_V_);
  return affine;
}

}  // namespace hapnav::haptics
