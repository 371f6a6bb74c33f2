#pragma once
// A 3D label volume: integer labels on a regular grid with origin, spacing and a direction
// matrix (the ITK / NRRD convention), placed in the world by X_WV.

#include <cstdint>
#include <vector>

#include "haptics/geometry_types.h"

namespace hapnav::haptics {

/// Label value type; 0 is background by convention.
using Label = std::int32_t;

/// Labelled voxel grid. Index (i, j, k) is the voxel centre at
///   p_V = origin_V + direction * diag(spacing) * (i, j, k)ᵀ      (volume frame V, metres)
///   p_W = X_WV * p_V                                              (world frame W)
/// `direction` is any invertible 3×3 matrix whose columns are the unit index axes in V; it may
/// hold negative entries (e.g. LPS volumes). Storage is x-fastest: i + nx·(j + ny·k).
class LabelVolume {
 public:
  /// Throws std::invalid_argument (naming the bad value) when a dimension is < 1, a spacing is
  /// not finite and positive, or the direction matrix is singular or not finite.
  LabelVolume(const Index3& dims, const Vec3& origin_V, const Vec3& spacing_m, const Mat3& direction = Mat3::Identity(),
              const Pose& X_WV = Pose::Identity());

  const Index3& dims() const { return dims_; }
  const Vec3& origin() const { return origin_V_; }
  const Vec3& spacing() const { return spacing_m_; }
  const Mat3& direction() const { return direction_; }
  const Pose& X_WV() const { return X_WV_; }
  void set_X_WV(const Pose& X_WV);

  std::size_t voxel_count() const { return labels_.size(); }
  bool Contains(const Index3& ijk) const;
  std::size_t LinearIndex(const Index3& ijk) const {
    return static_cast<std::size_t>(ijk.x()) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(ijk.y()) +
                static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(ijk.z()));
  }
  Label at(const Index3& ijk) const { return labels_[LinearIndex(ijk)]; }
  void set(const Index3& ijk, Label label) { labels_[LinearIndex(ijk)] = label; }
  const std::vector<Label>& labels() const { return labels_; }
  std::vector<Label>& mutable_labels() { return labels_; }

  /// Continuous index → volume frame / world frame (metres).
  Vec3 IndexToVolume(const Vec3& ijk) const;
  Vec3 IndexToWorld(const Vec3& ijk) const;
  /// World point → continuous index (inverse of IndexToWorld).
  Vec3 WorldToIndex(const Vec3& p_W) const;
  /// The affine map world → continuous index as a 3×4 matrix [A | b]: ijk = A p_W + b.
  Eigen::Matrix<double, 3, 4> WorldToIndexAffine() const;

 private:
  Index3 dims_;
  Vec3 origin_V_;
  Vec3 spacing_m_;
  Mat3 direction_;
  Pose X_WV_;
  Mat3 index_to_volume_;  // direction * diag(spacing)
  Mat3 volume_to_index_;  // its inverse
  std::vector<Label> labels_;
};

}  // namespace hapnav::haptics
