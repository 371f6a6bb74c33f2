#pragma once
// Sampled signed distance field of one object of a label volume (docs/design.md §4, §5).

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "haptics/connected_objects.h"
#include "haptics/distance_field.h"
#include "haptics/field_bricks.h"
#include "haptics/label_volume.h"
#include "haptics/triangle_mesh.h"

namespace hapnav::haptics {

/// The φ smoothing passes hapnav's runs use when not told otherwise — scenarios'
/// `haptics.field_smoothing` and `hapnav curve --smoothing` share it — and the most they accept.
inline constexpr int kDefaultFieldSmoothingPasses = 1;
inline constexpr int kMaxFieldSmoothingPasses = 8;

/// How deep (in the lattice's finest spacing h_min) the zero level may lie inside the labelled
/// voxels' boundary at most: every point of the labelled voxels deeper than this reads φ ≤ 0
/// (haptics/labelled_voxel_hold.h; docs/force-models.md, "What a voxel field guarantees").
inline constexpr double kZeroLevelDepthInSpacings = 0.1;

struct VoxelFieldConfig {
  /// How far (m) the samples reach beyond the object's voxels: the largest aura + margin that
  /// will query this field (docs/design.md §5). Finite and ≥ 0.
  double padding_m = 3e-3;
  /// Passes of the separable [1 2 1]/4 filter applied to φ before the gradients are taken; each
  /// sample then keeps min(exact, smoothed), so smoothing may round the region outward but never
  /// shrinks it (every exact sample ≤ 0 stays ≤ 0; a one-voxel plate keeps its zero level). Each
  /// pass reproduces a linear field exactly (the sample-box faces are held fixed, which is the
  /// same as extrapolating linearly), so on a flat face it only removes the staircase of a binary
  /// mask; the raw staircase also tilts the normal near the surface of an oblique or curved
  /// object, and smoothing reduces that tilt where the smoothed value is the lower. ≥ 0.
  int smoothing_passes = 0;
  /// Passes of the same filter applied to the copy of φ whose central differences give the
  /// normals (φ itself is not changed by them). A binary mask's distance field has the normals of
  /// its staircase — tread, riser and corner directions, several degrees off an oblique or curved
  /// surface and switching from cell to cell — and smoothing averages them towards the surface
  /// the voxels sample. 4 passes (a kernel of standard deviation √2 voxels) bring max_normal's
  /// direction jitter on an oblique voxel wall from 96 to 4 °/mm at 0.25 mm voxels and from
  /// 1 175 to 4 °/mm at 0.1 mm (docs/force-models.md). ≥ 0.
  int normal_smoothing_passes = kDefaultNormalSmoothingPasses;
  static constexpr int kDefaultNormalSmoothingPasses = 4;

  /// Throws std::invalid_argument "VoxelFieldConfig: FIELD must be RULE, got VALUE" for a padding
  /// that is not finite and ≥ 0 or a negative pass count.
  void Validate() const;
};

/// Signed distance to one object, sampled on the volume's own index lattice.
///
/// Samples: the voxel centres of the *sample box*, the object's voxel bounding box (voxel cubes,
/// i.e. centres ± half a spacing) grown by padding_m on every side plus one extra voxel, in
/// lattice indices (it may reach outside the volume; voxels there are outside the object).
/// φ at a sample is SignedDistanceFromMask (the exact signed distance from the centre to the
/// surface of the object's union of voxel cubes), optionally smoothed (never shrinking), then
/// lowered near convex voxel edges and corners by the zero-level hold (haptics/labelled_voxel_hold.h:
/// every point of the voxels deeper than kZeroLevelDepthInSpacings·h_min reads φ ≤ 0); beside
/// it the central-difference gradient (one-sided on the sample-box faces) of φ smoothed over
/// normal_smoothing_passes, taken to the world (∇_W φ = Aᵀ ∇_ijk φ).
///
/// Storage (haptics/field_bricks.h): only the *band* is kept — the 8³-sample bricks holding a
/// corner of a cell with a corner φ < padding_m + D (D = |spacing|, the cell diagonal), which
/// includes the whole inside of the object — each sample 8 bytes, four int16 {φ, ∇_W φ} in
/// fixed point. φ's step is phi_step_m() = (h_min/2)·2^−k (error ≤ phi_step_m()/2, e.g. 0.12 µm
/// for a 1 mm nerve at 0.25 mm voxels); the gradient's is gradient_step() (≤ √3/32 767; error ≤
/// half a step per component). Rounding is symmetric and monotone, so centres at −h_min/2 or
/// deeper stay there, faces between ∓s/2 samples read 0, and smoothing still only lowers φ.
///
/// Evaluate(p_W), frames: p_W is in the world; the volume's direction matrix and X_WV are
/// folded into one world → index affine ijk = A p_W + b (LabelVolume::WorldToIndexAffine).
///  - In a band cell (all 8 corners stored): φ trilinear in the 8 corner samples; the normal is
///    the trilinear blend of the 8 corner world gradients, normalised, so it is continuous across
///    cell borders. Where the blend is ~0 (|∇_W φ| < 1e-6, e.g. on a medial plane) the normal
///    falls back to that of the signed distance to the object's box (below). `in_bounds` = true.
///  - In the sample box but outside the band: φ = max(padding_m, distance to the object's
///    voxel box, m − D − phi_step_m()) with m the least value of the cell's corners (for those in
///    absent bricks, the least of the brick; FieldBricks::CornerMinimum): a lower bound of the
///    distance (every corner there reads ≥ padding_m + D, no sample exceeds the exact distance,
///    and the distance changes by ≤ D across a cell) and of the samples' interpolant (so culling
///    by the Lipschitz bound stays exact); normal = the box distance's, `in_bounds` = false.
///  - Outside the sample box: φ = the Euclidean distance (m) from p to the object's voxel box (an
///    oriented box in the world; exact, since the lattice axes are orthogonal), normal = unit
///    direction from the box's closest point to p, `in_bounds` = false. This is a lower bound of
///    the distance to the object, ≥ padding_m + half the smallest spacing, so no force arises
///    there. It equals the sampled φ across a sample-box face in front of a flat object face;
///    elsewhere φ drops from the sampled value to this lower bound at the border, both
///    ≥ padding_m.
/// A non-finite p_W gives φ = NaN (normal zero, in_bounds false). Evaluate is noexcept and
/// allocation free; the field is immutable and safe to query from several threads.
///
/// Lattice: the index axes must be orthogonal in the world (direction columns orthogonal,
/// |cos| ≤ 1e-6; any signs, any rotation X_WV). A sheared lattice (e.g. CT gantry tilt) has no
/// separable exact EDT; resample it first. Build throws std::invalid_argument for it.
class VoxelDistanceField final : public DistanceField {
 public:
  /// Bytes per stored sample (the band's; the sample box outside the band holds none).
  static constexpr std::size_t kBytesPerSample = FieldBricks::kBytesPerSample;

  /// The field of object `object_id` (1-based, see ObjectMap) of `volume`: the voxels of its
  /// layer that carry its id.
  /// Throws std::invalid_argument when the id does not exist, the map does not match the
  /// volume, the object has no voxel, the options are invalid or the lattice is sheared.
  static VoxelDistanceField FromObject(const LabelVolume& volume, const ObjectMap& objects, int object_id,
                                       const VoxelFieldConfig& options = {});

  /// The field of the voxels where `inside` is non-zero; `inside` is in the storage order of
  /// `geometry` (x-fastest) with geometry.voxel_count() entries; only the geometry of `geometry`
  /// is used, not its labels. Throws std::invalid_argument for a mask of the wrong size, an
  /// empty mask, invalid options or a sheared lattice.
  static VoxelDistanceField FromMask(const LabelVolume& geometry, const std::vector<std::uint8_t>& inside,
                                     const VoxelFieldConfig& options = {});

  /// The field of a closed mesh (vertices in W), voxelised at `voxel_size_m` over the mesh's bounds
  /// grown by options.padding_m (VoxelizeMesh, haptics/voxelize.h). Throws std::invalid_argument
  /// naming the edge counts when the mesh is not watertight — its inside is then undefined — and
  /// what VoxelizeMesh and FromMask throw.
  static VoxelDistanceField FromClosedMesh(const TriangleMesh& mesh_W, double voxel_size_m,
                                           const VoxelFieldConfig& options = {});

  FieldSample Evaluate(const Vec3& p_W) const noexcept override;
  /// Evaluate(p_W).phi_m, bit for bit.
  double Phi(const Vec3& p_W) const noexcept override;
  /// Evaluate / Phi of each point, bit for bit, taken kChunk points at a time (each stage over
  /// the chunk before the next), so that the loads of different points overlap.
  void EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept override;
  void PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept override;
  static constexpr int kChunk = 8;
  /// max over the sample cells (band or not) of √(Σ_a (max |Δ_a φ| over the cell's four a-edges /
  /// s_a)²) of the quantised samples, which bounds |∇φ| of the trilinear interpolant in each
  /// cell, and at least 1 (the box distance outside). Outside the band φ reads a lower bound of
  /// that interpolant, so culling by φ(ref) − L·|p − ref| stays exact. Computed once at
  /// construction.
  double lipschitz_bound() const noexcept override { return lipschitz_; }
  /// kLevelToleranceInSpacings of the finest spacing (see DistanceField::level_tolerance_m).
  double level_tolerance_m() const noexcept override { return level_tolerance_m_; }
  static constexpr double kLevelToleranceInSpacings = 0.1;
  /// Never changes after construction: its own shape number, fixed in the world.
  FieldState state() const noexcept override { return {shape_.value(), Pose::Identity()}; }
  /// The padding: outside the band φ reads max(padding, …) (above).
  double lower_bound_floor_m() const noexcept override { return padding_m_; }

  /// Number of samples per axis of the sample box.
  const Index3& sample_dims() const { return dims_; }
  /// Lattice index of sample (0, 0, 0).
  const Index3& sample_origin_index() const { return origin_index_; }
  /// Inclusive lattice index bounds of the object's voxels.
  const Index3& object_min_index() const { return object_min_; }
  const Index3& object_max_index() const { return object_max_; }
  /// World-axis-aligned bounds (m) of the object's voxel box (cubes, centres ± half spacing).
  const Box3& object_bounds_W() const { return object_bounds_W_; }
  /// Voxel spacing of the lattice (m), per index axis.
  const Vec3& spacing() const { return spacing_m_; }
  double padding_m() const { return padding_m_; }
  /// Bytes held by the band's bricks (kBytesPerSample per sample), their table and the object.
  std::size_t memory_bytes() const { return bricks_.memory_bytes() + sizeof(*this); }
  /// Samples kept (the band's bricks, 512 samples each).
  std::size_t band_sample_count() const { return bricks_.brick_count() * FieldBricks::kBrickSamples; }
  /// The largest amount (m) by which the zero-level hold lowered a sample (HoldLabelledVoxelsInside,
  /// haptics/labelled_voxel_hold.h): 0 for an object without convex voxel edges, about 0.3–0.45 of
  /// a spacing for most objects; the field reads at most this below its unheld value.
  double zero_level_offset_m() const { return zero_level_offset_m_; }
  /// The fixed-point steps of φ (m) and of the world gradient's components (see above).
  double phi_step_m() const { return bricks_.phi_step_m(); }
  double gradient_step() const { return bricks_.gradient_step(); }

 private:
  VoxelDistanceField() = default;
  template <typename InsideFn>
  static VoxelDistanceField Build(const char* function, const LabelVolume& geometry, const Index3& object_min,
                                  const Index3& object_max, InsideFn inside, const VoxelFieldConfig& options);
  // The signed distance to the object's box (index coordinates r relative to the sample box)
  // and its normal (none asked for: normal_W null); used outside the sample box and as the normal
  // of last resort.
  void BoxDistance(const Vec3& r, double* phi_m, Vec3* normal_W) const noexcept;
  // Whether sample-box-relative index r lies in the sample box (false for NaN).
  bool InSampleBox(const Vec3& r) const noexcept;
  // φ and normal (none asked for: normal_W null) in the sample box outside the band (see above).
  void OutsideBand(const Vec3& r, double* phi_m, Vec3* normal_W) const noexcept;
  // A reading in three stages: where the point is (and, in the band, its cell's 8 samples), the
  // blend of those samples, and the result.
  enum class Where : std::uint8_t { kBand, kOutsideBand, kOutsideBox, kNotFinite };
  struct Located {
    Vec3 r;                         // sample-box-relative index
    const std::int16_t* corner[8];  // in the band: the cell's samples
    float t[3];                     // in the band: r's fractions in its cell
    FieldBricks::Cell cell;         // in the band: how its samples lie
    Where where;
  };
  void Locate(const Vec3& p_W, Located* at) const noexcept;
  void Finish(const Located& at, const float blend[4], FieldSample* out) const noexcept;
  double FinishPhi(const Located& at) const noexcept;

  Index3 dims_ = Index3::Zero();
  Index3 origin_index_ = Index3::Zero();
  Index3 object_min_ = Index3::Zero();
  Index3 object_max_ = Index3::Zero();
  Box3 object_bounds_W_;
  Vec3 spacing_m_ = Vec3::Ones();
  double padding_m_ = 0.0;
  double cell_diagonal_m_ = 0.0;  // |metric spacing|
  double level_tolerance_m_ = 0.0;
  double lipschitz_ = 1.0;
  ShapeNumber shape_;
  double zero_level_offset_m_ = 0.0;
  Mat3 A_ = Mat3::Identity();              // world → index, linear part
  Vec3 b_ = Vec3::Zero();                  // world → sample-box-relative index, offset
  Mat3 M_ = Mat3::Identity();              // index → world, linear part (A⁻¹)
  Vec3 face_normal_scale_ = Vec3::Ones();  // |row a of A|: index units per metre across face a
  Vec3 upper_ = Vec3::Zero();              // dims − 1
  Vec3 box_lo_ = Vec3::Zero();             // object's voxel box, sample-box-relative index
  Vec3 box_hi_ = Vec3::Zero();
  FieldBricks bricks_;
};

}  // namespace hapnav::haptics
