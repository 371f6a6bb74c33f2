#include "haptics/voxel_distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"
#include "haptics/distance_transform.h"
#include "haptics/labelled_voxel_hold.h"
#include "haptics/voxelize.h"

namespace hapnav::haptics {
namespace {

constexpr double kOrthogonalityTolerance = 1e-6;  // |cos| between index axes in the world
constexpr double kMinGradientNorm = 1e-6;         // |∇φ| is 1 for an exact distance
constexpr std::size_t kMaxSamples = std::size_t{1} << 31;

[[noreturn]] void Fail(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string(function) + ": " + what);
}

// One pass of [1 2 1]/4 along every axis on φ (x-fastest over dims); the first and last
// sample of each line are held.
void Smooth(float* phi, const Index3& dims) {
  const std::size_t stride[3] = {1, static_cast<std::size_t>(dims.x()),
                                 static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y())};
  for (int axis = 0; axis < 3; ++axis) {
    const int n = dims[axis];
    const std::size_t s = stride[axis];
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    for (int b = 0; b < dims[w]; ++b) {
      for (int a = 0; a < dims[u]; ++a) {
        float* line = phi + static_cast<std::size_t>(a) * stride[u] + static_cast<std::size_t>(b) * stride[w];
        double prev = line[0];
        for (int t = 1; t + 1 < n; ++t) {
          const double cur = line[t * s];
          line[t * s] = static_cast<float>(0.25 * (prev + 2.0 * cur + line[(t + 1) * s]));
          prev = cur;
        }
      }
    }
  }
}

// The central-difference gradient of psi in index units (one-sided on the sample-box faces),
// taken to the world by the chain rule (∇_W = Aᵀ ∇_ijk), into gradient_W[3 v .. 3 v + 2].
void WorldGradients(const std::vector<float>& psi, const Index3& d, const Mat3& A, std::vector<float>* gradient_W) {
  const std::size_t stride[3] = {1, static_cast<std::size_t>(d.x()),
                                 static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(d.y())};
  gradient_W->resize(3 * psi.size());
  const Mat3 At = A.transpose();
  std::size_t v = 0;
  for (int k = 0; k < d.z(); ++k) {
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i, ++v) {
        const int ijk[3] = {i, j, k};
        const float* at = psi.data() + v;
        Vec3 g;
        for (int a = 0; a < 3; ++a) {
          const std::ptrdiff_t s = static_cast<std::ptrdiff_t>(stride[a]);
          float ga;
          if (ijk[a] == 0) {
            ga = at[s] - at[0];
          } else if (ijk[a] == d[a] - 1) {
            ga = at[0] - at[-s];
          } else {
            ga = 0.5f * (at[s] - at[-s]);
          }
          g[a] = ga;
        }
        const Vec3 g_W = At * g;
        for (int a = 0; a < 3; ++a) (*gradient_W)[3 * v + a] = static_cast<float>(g_W[a]);
      }
    }
  }
}

}  // namespace

void VoxelFieldConfig::Validate() const {
  constexpr ConfigCheck Require("VoxelFieldConfig");
  Require.NonNegative("padding_m", padding_m);
  Require(smoothing_passes >= 0, "smoothing_passes", ">= 0", smoothing_passes);
  Require(normal_smoothing_passes >= 0, "normal_smoothing_passes", ">= 0", normal_smoothing_passes);
}

namespace {
// Build's steps, in order after the lattice checks.

// The object's voxels as a mask over the sample box (dims, its corner at `origin` in volume
// indices); voxels outside the volume are outside the object. Fails for an empty object.
template <typename InsideFn>
std::vector<std::uint8_t> ObjectMask(const char* function, const LabelVolume& geometry, const Index3& object_min,
                                     const Index3& object_max, InsideFn inside, const Index3& origin,
                                     const Index3& dims) {
  const std::size_t count =
      static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(dims.z());
  std::vector<std::uint8_t> mask(count, 0);
  const Index3 lo = object_min.cwiseMax(Index3::Zero());
  const Index3 hi = object_max.cwiseMin(geometry.dims() - Index3::Ones());
  std::size_t inside_count = 0;
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const Index3 ijk(i, j, k);
        if (!inside(geometry.LinearIndex(ijk))) continue;
        const Index3 s = ijk - origin;
        mask[static_cast<std::size_t>(s.x()) +
             static_cast<std::size_t>(dims.x()) *
                 (static_cast<std::size_t>(s.y()) + static_cast<std::size_t>(dims.y()) * s.z())] = 1;
        ++inside_count;
      }
    }
  }
  if (inside_count == 0) Fail(function, "the object has no voxel (empty mask)");
  return mask;
}

// The exact φ of `mask`; the gradients (world frame) come from φ smoothed over
// normal_smoothing_passes; φ itself keeps min(exact, smoothed over smoothing_passes), so
// smoothing never shrinks the region: {φ ≤ 0} holds the exact field's zero set (a thin plate
// keeps its depth).
std::vector<float> SmoothedPhiAndGradients(const std::vector<std::uint8_t>& mask, const Index3& dims,
                                           const Vec3& metric_spacing, const Mat3& A, const VoxelFieldConfig& options,
                                           std::vector<float>* gradient_W) {
  std::vector<float> phi(mask.size());
  SignedDistanceFromMaskInto(mask, dims, metric_spacing, phi.data(), 1);
  const int passes = std::max(options.smoothing_passes, options.normal_smoothing_passes);
  std::vector<float> work, smoothed;
  if (passes > 0) work = phi;
  for (int pass = 0; pass <= passes; ++pass) {
    if (pass == options.normal_smoothing_passes) WorldGradients(passes > 0 ? work : phi, dims, A, gradient_W);
    if (pass == options.smoothing_passes && pass > 0) smoothed = work;
    if (pass < passes) Smooth(work.data(), dims);
  }
  if (options.smoothing_passes > 0) {
    for (std::size_t v = 0; v < phi.size(); ++v) phi[v] = std::min(smoothed[v], phi[v]);
  }
  return phi;
}

// Lipschitz bound of the trilinear interpolant of the stored (quantised, step `step`) values of
// `phi` over every cell of the box, band or not (see the header): per cell, the steepest edge
// along each axis. (In steps, not clamped to the stored range: the band's samples are those
// values.) At least 1.
double QuantisedLipschitzBound(std::vector<float> phi, const Index3& d, double step, const Vec3& metres_per_index) {
  const std::size_t stride[3] = {1, static_cast<std::size_t>(d.x()),
                                 static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(d.y())};
  for (float& value : phi) value = static_cast<float>(std::round(value / step));
  double lipschitz2 = 1.0;
  for (int k = 0; k + 1 < d.z(); ++k) {
    for (int j = 0; j + 1 < d.y(); ++j) {
      for (int i = 0; i + 1 < d.x(); ++i) {
        const std::size_t base = static_cast<std::size_t>(i) + stride[1] * static_cast<std::size_t>(j) +
                                 stride[2] * static_cast<std::size_t>(k);
        double cell2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          const int b = (a + 1) % 3, c = (a + 2) % 3;
          double steepest = 0.0;
          for (int e = 0; e < 4; ++e) {
            const std::size_t from = base + (e & 1 ? stride[b] : 0) + (e & 2 ? stride[c] : 0);
            steepest = std::max(steepest, static_cast<double>(std::abs(phi[from + stride[a]] - phi[from])));
          }
          const double slope = steepest * step / metres_per_index[a];
          cell2 += slope * slope;
        }
        lipschitz2 = std::max(lipschitz2, cell2);
      }
    }
  }
  return std::sqrt(lipschitz2);
}

}  // namespace

template <typename InsideFn>
VoxelDistanceField VoxelDistanceField::Build(const char* function, const LabelVolume& geometry,
                                             const Index3& object_min, const Index3& object_max, InsideFn inside,
                                             const VoxelFieldConfig& options) {
  options.Validate();
  const Eigen::Matrix<double, 3, 4> affine = geometry.WorldToIndexAffine();
  VoxelDistanceField field;
  field.A_ = affine.leftCols<3>();
  field.M_ = field.A_.inverse();
  const Mat3 gram = field.M_.transpose() * field.M_;
  for (int a = 0; a < 3; ++a) {
    for (int c = a + 1; c < 3; ++c) {
      const double cosine = gram(a, c) / std::sqrt(gram(a, a) * gram(c, c));
      if (!(std::abs(cosine) <= kOrthogonalityTolerance)) {
        std::ostringstream msg;
        msg << "index axes " << a << " and " << c << " are not orthogonal in the world (cos = " << cosine
            << "); the exact EDT needs an orthogonal lattice, resample the volume first";
        Fail(function, msg.str());
      }
    }
  }
  // Metric spacing along each index axis; index units per metre across each pair of faces.
  const Vec3 metric_spacing = gram.diagonal().cwiseSqrt();
  for (int a = 0; a < 3; ++a) field.face_normal_scale_[a] = field.A_.row(a).norm();

  Index3 pad;
  for (int a = 0; a < 3; ++a) {
    const double voxels = std::ceil(options.padding_m * field.face_normal_scale_[a]);
    if (!(voxels <= 1e6)) {
      std::ostringstream msg;
      msg << "padding_m = " << options.padding_m << " is " << voxels << " voxels along axis " << a;
      Fail(function, msg.str());
    }
    pad[a] = static_cast<int>(voxels) + 1;
  }
  field.dims_ = object_max - object_min + Index3::Ones() + 2 * pad;
  field.origin_index_ = object_min - pad;
  field.object_min_ = object_min;
  field.object_max_ = object_max;
  const std::size_t count = static_cast<std::size_t>(field.dims_.x()) * static_cast<std::size_t>(field.dims_.y()) *
                            static_cast<std::size_t>(field.dims_.z());
  if (count > kMaxSamples) {
    std::ostringstream msg;
    msg << "sample box " << field.dims_.transpose() << " exceeds " << kMaxSamples << " samples";
    Fail(function, msg.str());
  }

  // The band: every cell with a corner below padding + the cell diagonal D. Outside it every
  // corner is ≥ padding + D, so the interpolant is too, and the distance is ≥ padding (the
  // samples do not exceed the exact distance, and every point is within D of its corners).
  const Index3& d = field.dims_;
  field.cell_diagonal_m_ = metric_spacing.norm();
  const double band_m = options.padding_m + field.cell_diagonal_m_, h_min = metric_spacing.minCoeff();
  std::vector<float> phi, gradient_W;
  {
    const std::vector<std::uint8_t> mask =
        ObjectMask(function, geometry, object_min, object_max, inside, field.origin_index_, field.dims_);
    phi = SmoothedPhiAndGradients(mask, field.dims_, metric_spacing, field.A_, options, &gradient_W);
    // The zero level within a tenth of the finest spacing of the labelled voxels' boundary, also
    // at edges, corners and coarse-axis ends; with a margin of the fixed-point step, so that the
    // stored samples' interpolant holds it too (every reading is within half a step). The offset
    // deepens inside samples, which may coarsen the step: then again with the coarser margin.
    const std::vector<float> unheld = phi;
    for (double margin = FieldBricks::PhiStepBound(phi, band_m, h_min);;) {
      field.zero_level_offset_m_ =
          HoldLabelledVoxelsInside(mask, d, metric_spacing, kZeroLevelDepthInSpacings * h_min, margin, &phi);
      const double step_bound = FieldBricks::PhiStepBound(phi, band_m, h_min);
      if (step_bound <= margin) break;
      margin = step_bound;
      phi = unheld;
    }
  }
  field.bricks_ = FieldBricks::Pack(d, phi, gradient_W, band_m, h_min);
  gradient_W = {};

  field.lipschitz_ = QuantisedLipschitzBound(std::move(phi), d, field.bricks_.phi_step_m(), metric_spacing);

  field.level_tolerance_m_ = kLevelToleranceInSpacings * h_min;
  field.spacing_m_ = geometry.spacing();
  field.padding_m_ = options.padding_m;
  field.b_ = affine.col(3) - field.origin_index_.cast<double>();
  field.upper_ = (d - Index3::Ones()).cast<double>();
  field.box_lo_ = (object_min - field.origin_index_).cast<double>() - Vec3::Constant(0.5);
  field.box_hi_ = (object_max - field.origin_index_).cast<double>() + Vec3::Constant(0.5);
  Vec3 lo_W = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi_W = -lo_W;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1 ? object_max.x() + 0.5 : object_min.x() - 0.5),
                      (c & 2 ? object_max.y() + 0.5 : object_min.y() - 0.5),
                      (c & 4 ? object_max.z() + 0.5 : object_min.z() - 0.5));
    const Vec3 p_W = geometry.IndexToWorld(corner);
    lo_W = lo_W.cwiseMin(p_W);
    hi_W = hi_W.cwiseMax(p_W);
  }
  field.object_bounds_W_ = Box3{lo_W, hi_W};
  return field;
}

VoxelDistanceField VoxelDistanceField::FromObject(const LabelVolume& volume, const ObjectMap& objects, int object_id,
                                                  const VoxelFieldConfig& options) {
  constexpr const char* kFunction = "VoxelDistanceField::FromObject";
  if (object_id < 1 || static_cast<std::size_t>(object_id) > objects.objects.size()) {
    std::ostringstream msg;
    msg << "object id " << object_id << " does not exist (the map has " << objects.objects.size() << " objects, ids 1.."
        << objects.objects.size() << ")";
    Fail(kFunction, msg.str());
  }
  const VolumeObject& object = objects.object(object_id);
  if (object.layer < 0 || object.layer >= objects.layer_count() ||
      objects.layer_objects(object.layer).size() != volume.voxel_count()) {
    std::ostringstream msg;
    msg << "the object map's layer " << object.layer << " of " << objects.layer_count()
        << " does not cover the volume's " << volume.voxel_count() << " voxels";
    Fail(kFunction, msg.str());
  }
  if (!volume.Contains(object.min_index) || !volume.Contains(object.max_index) ||
      (object.min_index.array() > object.max_index.array()).any()) {
    std::ostringstream msg;
    msg << "object " << object_id << " has index bounds [" << object.min_index.transpose() << "] .. ["
        << object.max_index.transpose() << "] outside the volume " << volume.dims().transpose();
    Fail(kFunction, msg.str());
  }
  const std::vector<int>& ids = objects.layer_objects(object.layer);
  return Build(
      kFunction, volume, object.min_index, object.max_index, [&](std::size_t v) { return ids[v] == object_id; },
      options);
}

VoxelDistanceField VoxelDistanceField::FromMask(const LabelVolume& geometry, const std::vector<std::uint8_t>& inside,
                                                const VoxelFieldConfig& options) {
  constexpr const char* kFunction = "VoxelDistanceField::FromMask";
  if (inside.size() != geometry.voxel_count()) {
    std::ostringstream msg;
    msg << "mask has " << inside.size() << " entries, the volume " << geometry.dims().transpose() << " has "
        << geometry.voxel_count();
    Fail(kFunction, msg.str());
  }
  const Index3& d = geometry.dims();
  Index3 lo = d, hi = -Index3::Ones();
  std::size_t v = 0;
  for (int k = 0; k < d.z(); ++k) {
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i, ++v) {
        if (inside[v] == 0) continue;
        lo = lo.cwiseMin(Index3(i, j, k));
        hi = hi.cwiseMax(Index3(i, j, k));
      }
    }
  }
  if (hi.x() < 0) Fail(kFunction, "the mask is empty (no inside voxel)");
  return Build(
      kFunction, geometry, lo, hi, [&](std::size_t w) { return inside[w] != 0; }, options);
}

void VoxelDistanceField::BoxDistance(const Vec3& r, double* phi_m, Vec3* normal_W) const noexcept {
  const Vec3 e = r - r.cwiseMax(box_lo_).cwiseMin(box_hi_);  // index offset from the closest point
  if (e.x() != 0.0 || e.y() != 0.0 || e.z() != 0.0) {
    // Orthogonal lattice: the index-space clamp is the world closest point.
    const Vec3 w = M_ * e;
    *phi_m = w.norm();
    if (normal_W != nullptr) *normal_W = w / *phi_m;
    return;
  }
  // Inside the box: the nearest face (ties: lowest axis, low side first).
  double best = std::numeric_limits<double>::infinity();
  int axis = 0;
  double side = -1.0;
  for (int a = 0; a < 3; ++a) {
    const double to_lo = (r[a] - box_lo_[a]) / face_normal_scale_[a];
    const double to_hi = (box_hi_[a] - r[a]) / face_normal_scale_[a];
    if (to_lo < best) best = to_lo, axis = a, side = -1.0;
    if (to_hi < best) best = to_hi, axis = a, side = 1.0;
  }
  *phi_m = -best;
  if (normal_W != nullptr) *normal_W = (side / face_normal_scale_[axis]) * A_.row(axis).transpose();
}

inline bool VoxelDistanceField::InSampleBox(const Vec3& r) const noexcept {
  return r.x() >= 0.0 && r.y() >= 0.0 && r.z() >= 0.0 && r.x() <= upper_.x() && r.y() <= upper_.y() &&
         r.z() <= upper_.z();
}

namespace {

// 1/√x for x ≥ 1e-12: a float estimate (IEEE square root and division: the same bits on every
// processor) and one Newton step in double, relative error ≤ 1.5·(2e-7)² < 1e-13.
inline double InverseSqrt(double x) {
  const double y = 1.0f / std::sqrt(static_cast<float>(x));
  return y * (1.5 - 0.5 * x * y * y);
}

}  // namespace

inline void VoxelDistanceField::Locate(const Vec3& p_W, Located* at) const noexcept {
  at->r = A_ * p_W + b_;
  const Vec3& r = at->r;
  if (!InSampleBox(r)) {
    at->where = r.allFinite() ? Where::kOutsideBox : Where::kNotFinite;
    return;
  }
  int ijk[3];
  for (int a = 0; a < 3; ++a) {
    ijk[a] = std::min(static_cast<int>(r[a]), dims_[a] - 2);
    at->t[a] = static_cast<float>(r[a] - ijk[a]);
  }
  at->cell = bricks_.Corners(ijk[0], ijk[1], ijk[2], at->corner);
  at->where = at->cell != FieldBricks::Cell::kAbsent ? Where::kBand : Where::kOutsideBand;
}

void VoxelDistanceField::OutsideBand(const Vec3& r, double* phi_m, Vec3* normal_W) const noexcept {
  BoxDistance(r, phi_m, normal_W);
  int ijk[3];
  for (int a = 0; a < 3; ++a) ijk[a] = std::min(static_cast<int>(r[a]), dims_[a] - 2);
  // Every corner c reads ≥ m − q/2 and the distance is ≥ φ(c) − D from any point of the cell.
  const double corners = bricks_.CornerMinimum(ijk[0], ijk[1], ijk[2]) - cell_diagonal_m_ - bricks_.phi_step_m();
  *phi_m = std::max({*phi_m, padding_m_, corners});
}

inline void VoxelDistanceField::Finish(const Located& at, const float blend[4], FieldSample* out) const noexcept {
  switch (at.where) {
    case Where::kBand: {
      out->phi_m = blend[0] * bricks_.phi_step_m();
      const double step = bricks_.gradient_step();
      const Vec3 g_W(blend[1] * step, blend[2] * step, blend[3] * step);
      const double norm2 = g_W.squaredNorm();
      if (norm2 >= kMinGradientNorm * kMinGradientNorm) {
        out->normal_W = g_W * InverseSqrt(norm2);
      } else {
        double unused;
        BoxDistance(at.r, &unused, &out->normal_W);
      }
      out->in_bounds = true;
      return;
    }
    case Where::kOutsideBand:
      OutsideBand(at.r, &out->phi_m, &out->normal_W);
      break;
    case Where::kOutsideBox:
      BoxDistance(at.r, &out->phi_m, &out->normal_W);
      break;
    case Where::kNotFinite:  // a non-finite query: say so rather than invent a distance
      out->phi_m = std::numeric_limits<double>::quiet_NaN();
      out->normal_W.setZero();
      break;
  }
  out->in_bounds = false;
}

inline double VoxelDistanceField::FinishPhi(const Located& at) const noexcept {
  double phi = 0.0;
  switch (at.where) {
    case Where::kBand:
      return FieldBricks::BlendPhi(at.cell, at.corner, at.t[0], at.t[1], at.t[2]) * bricks_.phi_step_m();
    case Where::kOutsideBand:
      OutsideBand(at.r, &phi, nullptr);
      return phi;
    case Where::kOutsideBox:
      BoxDistance(at.r, &phi, nullptr);
      return phi;
    case Where::kNotFinite:
      return std::numeric_limits<double>::quiet_NaN();
  }
  return phi;
}

// In chunks of kChunk points: locate all, blend all, finish all, so that the loads of different
// points are in flight together (one point's chain of loads and arithmetic is ~100 cycles long).
void VoxelDistanceField::EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept {
  for (int first = 0; first < n; first += kChunk) {
    const int count = std::min(kChunk, n - first);
    Located at[kChunk];
    float blend[kChunk][4];
    for (int m = 0; m < count; ++m) Locate(p_W[first + m], &at[m]);
    for (int m = 0; m < count; ++m) {
      if (at[m].where != Where::kBand) continue;
      FieldBricks::Blend(at[m].cell, at[m].corner, at[m].t[0], at[m].t[1], at[m].t[2], blend[m]);
    }
    for (int m = 0; m < count; ++m) Finish(at[m], blend[m], &out[first + m]);
  }
}

void VoxelDistanceField::PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept {
  for (int first = 0; first < n; first += kChunk) {
    const int count = std::min(kChunk, n - first);
    Located at[kChunk];
    for (int m = 0; m < count; ++m) Locate(p_W[first + m], &at[m]);
    for (int m = 0; m < count; ++m) phi_m[first + m] = FinishPhi(at[m]);
  }
}

FieldSample VoxelDistanceField::Evaluate(const Vec3& p_W) const noexcept {
  Located at;
  float blend[4];
  Locate(p_W, &at);
  if (at.where == Where::kBand) FieldBricks::Blend(at.cell, at.corner, at.t[0], at.t[1], at.t[2], blend);
  FieldSample out;
  Finish(at, blend, &out);
  return out;
}

double VoxelDistanceField::Phi(const Vec3& p_W) const noexcept {
  // Evaluate's φ: the same operations on the φ channel, so the same bits.
  Located at;
  Locate(p_W, &at);
  return FinishPhi(at);
}

VoxelDistanceField VoxelDistanceField::FromClosedMesh(const TriangleMesh& mesh_W, double voxel_size_m,
                                                      const VoxelFieldConfig& options) {
  VoxelizeConfig vo;
  vo.voxel_size_m = voxel_size_m;
  vo.padding_m = options.padding_m;
  const VoxelizeResult vox = VoxelizeMesh(mesh_W, vo);
  const MeshTopology& t = vox.topology;
  if (!t.watertight()) {
    std::ostringstream msg;
    msg << "VoxelDistanceField::FromClosedMesh: the mesh is not closed (" << t.boundary_edges << " boundary, "
        << t.nonmanifold_edges << " non-manifold, " << t.misoriented_edges
        << " misoriented edges); its inside is undefined";
    throw std::invalid_argument(msg.str());
  }
  std::vector<std::uint8_t> inside(vox.volume.voxel_count());
  for (std::size_t i = 0; i < inside.size(); ++i) inside[i] = vox.volume.labels()[i] != 0 ? 1 : 0;
  return FromMask(vox.volume, inside, options);
}

}  // namespace hapnav::haptics
