#include "haptics/voxel_distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptics/distance_transform.h"
#include "haptics/voxelize.h"

namespace hapnav::haptics {
namespace {

constexpr double kOrthogonalityTolerance = 1e-6;  // |cos| between index axes in the world
constexpr double kMinGradientNorm = 1e-6;         // |∇φ| is 1 for an exact distance
constexpr std::size_t kMaxSamples = std::size_t{1} << 31;

[[noreturn]] void Fail(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string(function) + ": " + what);
}

void CheckOptions(const char* function, const VoxelFieldOptions& options) {
  if (!std::isfinite(options.padding_m) || options.padding_m < 0.0) {
    std::ostringstream msg;
    msg << "padding_m = " << options.padding_m << " must be finite and >= 0";
    Fail(function, msg.str());
  }
  if (options.smoothing_passes < 0) {
    Fail(function, "smoothing_passes = " + std::to_string(options.smoothing_passes) + " must be >= 0");
  }
  if (options.normal_smoothing_passes < 0) {
    Fail(function, "normal_smoothing_passes = " + std::to_string(options.normal_smoothing_passes) + " must be >= 0");
  }
}

// One pass of [1 2 1]/4 along every axis on φ = phi[4 v]; the first and last sample of each
// line are held.
void Smooth(float* phi, const Index3& dims) {
  const std::size_t stride[3] = {4, 4 * static_cast<std::size_t>(dims.x()),
                                 4 * static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y())};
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

// The central-difference gradient of φ = phi[4 v] in index units into phi[4 v + 1 .. 3]
// (one-sided on the sample-box faces).
void CentralDifferences(float* samples, const Index3& d) {
  const std::size_t stride[3] = {1, static_cast<std::size_t>(d.x()),
                                 static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(d.y())};
  std::size_t v = 0;
  for (int k = 0; k < d.z(); ++k) {
    for (int j = 0; j < d.y(); ++j) {
      for (int i = 0; i < d.x(); ++i, ++v) {
        const int ijk[3] = {i, j, k};
        float* out = samples + 4 * v;
        for (int a = 0; a < 3; ++a) {
          const std::size_t s = 4 * stride[a];
          if (ijk[a] == 0) {
            out[1 + a] = out[s] - out[0];
          } else if (ijk[a] == d[a] - 1) {
            out[1 + a] = out[0] - out[-static_cast<std::ptrdiff_t>(s)];
          } else {
            out[1 + a] = 0.5f * (out[s] - out[-static_cast<std::ptrdiff_t>(s)]);
          }
        }
      }
    }
  }
}

}  // namespace

template <typename InsideFn>
VoxelDistanceField VoxelDistanceField::Build(const char* function, const LabelVolume& geometry,
                                             const Index3& object_min, const Index3& object_max, InsideFn inside,
                                             const VoxelFieldOptions& options) {
  CheckOptions(function, options);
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

  // Mask over the sample box; voxels outside the volume are outside the object.
  const Index3& vd = geometry.dims();
  std::vector<std::uint8_t> mask(count, 0);
  const Index3 lo = object_min.cwiseMax(Index3::Zero());
  const Index3 hi = object_max.cwiseMin(vd - Index3::Ones());
  std::size_t inside_count = 0;
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const Index3 ijk(i, j, k);
        if (!inside(geometry.LinearIndex(ijk))) continue;
        const Index3 s = ijk - field.origin_index_;
        mask[static_cast<std::size_t>(s.x()) +
             static_cast<std::size_t>(field.dims_.x()) *
                 (static_cast<std::size_t>(s.y()) + static_cast<std::size_t>(field.dims_.y()) * s.z())] = 1;
        ++inside_count;
      }
    }
  }
  if (inside_count == 0) Fail(function, "the object has no voxel (empty mask)");

  // φ into slot 0 of each interleaved sample, its central-difference gradient in index units
  // into slots 1..3.
  field.samples_.resize(4 * count);
  float* samples = field.samples_.data();
  SignedDistanceFromMaskInto(mask, field.dims_, metric_spacing, samples, 4);
  mask = {};
  // The gradients come from φ smoothed over normal_smoothing_passes; φ itself keeps
  // min(exact, smoothed over smoothing_passes), so smoothing never shrinks the region: {φ ≤ 0}
  // holds the exact field's zero set (a thin plate keeps its depth).
  const int passes = std::max(options.smoothing_passes, options.normal_smoothing_passes);
  std::vector<float> exact, smoothed;
  if (passes > 0) {
    exact.resize(count);
    for (std::size_t v = 0; v < count; ++v) exact[v] = samples[4 * v];
  }
  for (int pass = 0; pass <= passes; ++pass) {
    if (pass == options.normal_smoothing_passes) CentralDifferences(samples, field.dims_);
    if (pass == options.smoothing_passes && pass > 0) {
      smoothed.resize(count);
      for (std::size_t v = 0; v < count; ++v) smoothed[v] = samples[4 * v];
    }
    if (pass < passes) Smooth(samples, field.dims_);
  }
  if (passes > 0) {
    for (std::size_t v = 0; v < count; ++v) {
      samples[4 * v] = options.smoothing_passes > 0 ? std::min(smoothed[v], exact[v]) : exact[v];
    }
  }

  const Index3& d = field.dims_;
  const std::size_t stride[3] = {1, static_cast<std::size_t>(d.x()),
                                 static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(d.y())};
  // Lipschitz bound of the trilinear interpolant (see the header): per cell, the steepest edge
  // along each axis.
  double lipschitz2 = 1.0;
  const Vec3& metres_per_index = metric_spacing;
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
            steepest =
                std::max(steepest, static_cast<double>(std::abs(samples[4 * (from + stride[a])] - samples[4 * from])));
          }
          const double slope = steepest / metres_per_index[a];
          cell2 += slope * slope;
        }
        lipschitz2 = std::max(lipschitz2, cell2);
      }
    }
  }
  field.lipschitz_ = std::sqrt(lipschitz2);

  field.spacing_m_ = geometry.spacing();
  field.padding_m_ = options.padding_m;
  field.b_ = affine.col(3) - field.origin_index_.cast<double>();
  field.upper_ = (d - Index3::Ones()).cast<double>();
  field.box_lo_ = (object_min - field.origin_index_).cast<double>() - Vec3::Constant(0.5);
  field.box_hi_ = (object_max - field.origin_index_).cast<double>() + Vec3::Constant(0.5);
  for (int c = 0; c < 8; ++c) {
    field.corner_offset_[c] = (c & 1 ? stride[0] : 0) + (c & 2 ? stride[1] : 0) + (c & 4 ? stride[2] : 0);
  }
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
                                                  const VoxelFieldOptions& options) {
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
                                                const VoxelFieldOptions& options) {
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
    *normal_W = w / *phi_m;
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
  *normal_W = (side / face_normal_scale_[axis]) * A_.row(axis).transpose();
}

inline bool VoxelDistanceField::InSampleBox(const Vec3& r) const noexcept {
  return r.x() >= 0.0 && r.y() >= 0.0 && r.z() >= 0.0 && r.x() <= upper_.x() && r.y() <= upper_.y() &&
         r.z() <= upper_.z();
}

template <int Channels>
inline void VoxelDistanceField::Interpolate(const Vec3& r, double* acc) const noexcept {
  const int i = std::min(static_cast<int>(r.x()), dims_.x() - 2);
  const int j = std::min(static_cast<int>(r.y()), dims_.y() - 2);
  const int k = std::min(static_cast<int>(r.z()), dims_.z() - 2);
  const double tx = r.x() - i, ty = r.y() - j, tz = r.z() - k;
  const float* base =
      samples_.data() +
      4 * (static_cast<std::size_t>(i) + static_cast<std::size_t>(dims_.x()) *
                                             (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims_.y()) * k));
  // Along x, then y, then z, channel by channel (the same operations for every channel count,
  // so Phi's φ has Evaluate's bits).
  const float* c[8];
  for (int n = 0; n < 8; ++n) c[n] = base + 4 * corner_offset_[static_cast<std::size_t>(n)];
  for (int ch = 0; ch < Channels; ++ch) {
    const double x00 = c[0][ch] + tx * (c[1][ch] - c[0][ch]);
    const double x10 = c[2][ch] + tx * (c[3][ch] - c[2][ch]);
    const double x01 = c[4][ch] + tx * (c[5][ch] - c[4][ch]);
    const double x11 = c[6][ch] + tx * (c[7][ch] - c[6][ch]);
    const double y0 = x00 + ty * (x10 - x00);
    const double y1 = x01 + ty * (x11 - x01);
    acc[ch] = y0 + tz * (y1 - y0);
  }
}

FieldSample VoxelDistanceField::Evaluate(const Vec3& p_W) const noexcept {
  const Vec3 r = A_ * p_W + b_;
  FieldSample out;
  if (InSampleBox(r)) {
    double acc[4];
    Interpolate<4>(r, acc);
    out.phi_m = acc[0];
    const Vec3 g_W = A_.transpose() * Vec3(acc[1], acc[2], acc[3]);
    const double norm = g_W.norm();
    if (norm >= kMinGradientNorm) {
      out.normal_W = g_W / norm;
    } else {
      double unused;
      BoxDistance(r, &unused, &out.normal_W);
    }
    out.in_bounds = true;
    return out;
  }
  out.in_bounds = false;
  if (!r.allFinite()) {  // a non-finite query: say so rather than invent a distance
    out.phi_m = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  BoxDistance(r, &out.phi_m, &out.normal_W);
  return out;
}

double VoxelDistanceField::Phi(const Vec3& p_W) const noexcept {
  // Evaluate's φ: the same interpolation, so the same bits.
  const Vec3 r = A_ * p_W + b_;
  if (InSampleBox(r)) {
    double phi;
    Interpolate<1>(r, &phi);
    return phi;
  }
  if (!r.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  double phi = 0.0;
  Vec3 unused;
  BoxDistance(r, &phi, &unused);
  return phi;
}

VoxelDistanceField VoxelDistanceField::FromClosedMesh(const TriangleMesh& mesh_W, double voxel_size_m,
                                                      const VoxelFieldOptions& options) {
  VoxelizeOptions vo;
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
