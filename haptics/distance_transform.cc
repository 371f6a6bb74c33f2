#include "haptics/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hapnav::haptics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t CheckedVoxelCount(const char* function, const Index3& dims, const Vec3& spacing_m,
                              std::size_t mask_size) {
  for (int a = 0; a < 3; ++a) {
    if (dims[a] < 1) {
      std::ostringstream msg;
      msg << function << ": dims[" << a << "] = " << dims[a] << " must be >= 1";
      throw std::invalid_argument(msg.str());
    }
    if (!std::isfinite(spacing_m[a]) || spacing_m[a] <= 0.0) {
      std::ostringstream msg;
      msg << function << ": spacing_m[" << a << "] = " << spacing_m[a] << " must be finite and > 0";
      throw std::invalid_argument(msg.str());
    }
  }
  const std::size_t count =
      static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(dims.z());
  if (mask_size != count) {
    std::ostringstream msg;
    msg << function << ": mask has " << mask_size << " entries, dims " << dims.transpose() << " need " << count;
    throw std::invalid_argument(msg.str());
  }
  return count;
}

// Scratch for the 1D lower envelope of parabolas (FH 2012, algorithm DT(f)), in index units:
// parabola q is s²(p − q)² + f[q] = s²((p − q)² + g_q) with g_q = f[q]/s².
struct Envelope {
  std::vector<double> z, gv, fv, half_inv;
  std::vector<int> v;
  explicit Envelope(int n) : z(n + 1), gv(n), fv(n), half_inv(n), v(n) {
    for (int m = 1; m < n; ++m) half_inv[m] = 0.5 / m;
  }

  // In place on line[t·stride], t < n: d[p] = min_q s2 (p − q)² + f[q] over the finite f[q];
  // a line without any finite value is left as it is (+∞).
  void Run(double* line, std::size_t stride, int n, double s2, double inv_s2) {
    int k = -1;
    for (int q = 0; q < n; ++q) {
      const double fq = line[q * stride];
      if (fq == kInf) continue;
      const double gq = fq * inv_s2 + static_cast<double>(q) * q;
      double s = -kInf;
      while (k >= 0) {
        s = (gq - gv[k]) * half_inv[q - v[k]];  // where parabola q overtakes parabola v[k]
        if (s > z[k]) break;
        --k;
        s = -kInf;
      }
      ++k;
      v[k] = q;
      gv[k] = gq;
      fv[k] = fq;
      z[k] = s;
    }
    if (k < 0) return;
    z[k + 1] = kInf;
    int j = 0;
    for (int p = 0; p < n; ++p) {
      while (z[j + 1] < p) ++j;
      const double dp = p - v[j];
      line[p * stride] = s2 * dp * dp + fv[j];
    }
  }
};

// Squared EDT to the voxels where (mask != 0) == feature_value, written into out[0, count).
void Transform(const std::vector<std::uint8_t>& mask, const Index3& dims, const Vec3& spacing_m, bool feature_value,
               double* out) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * static_cast<std::size_t>(ny);
  const std::size_t count = sz * static_cast<std::size_t>(nz);

  // Pass x: exact 1D distance to the nearest feature on the row: a backward scan records the
  // next feature, a forward scan writes each value once.
  const double hx2 = spacing_m.x() * spacing_m.x();
  std::vector<int> next(nx);
  for (std::size_t row = 0; row < count; row += sy) {
    const std::uint8_t* m = mask.data() + row;
    double* o = out + row;
    int n_next = -1;
    for (int i = nx - 1; i >= 0; --i) {
      if ((m[i] != 0) == feature_value) n_next = i;
      next[i] = n_next;
    }
    int last = -1;
    for (int i = 0; i < nx; ++i) {
      if ((m[i] != 0) == feature_value) last = i;
      const int to_last = last < 0 ? -1 : i - last, to_next = next[i] < 0 ? -1 : next[i] - i;
      const int best = to_last < 0 ? to_next : (to_next < 0 ? to_last : std::min(to_last, to_next));
      o[i] = best < 0 ? kInf : hx2 * double(best) * double(best);
    }
  }

  // Pass y: each z-plane is a contiguous ny × nx block; its columns have stride nx.
  if (ny > 1) {
    Envelope env(ny);
    const double s2 = spacing_m.y() * spacing_m.y();
    for (int k = 0; k < nz; ++k) {
      for (int i = 0; i < nx; ++i) env.Run(out + k * sz + i, sy, ny, s2, 1.0 / s2);
    }
  }
  // Pass z: gather the nz × nx slab of each y into a contiguous block (sequential rows), run
  // its columns there, scatter it back.
  if (nz > 1) {
    Envelope env(nz);
    const double s2 = spacing_m.z() * spacing_m.z();
    std::vector<double> slab(static_cast<std::size_t>(nz) * sy);
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) std::copy_n(out + k * sz + j * sy, sy, slab.data() + k * sy);
      for (int i = 0; i < nx; ++i) env.Run(slab.data() + i, sy, nz, s2, 1.0 / s2);
      for (int k = 0; k < nz; ++k) std::copy_n(slab.data() + k * sy, sy, out + k * sz + j * sy);
    }
  }
}

}  // namespace

std::vector<double> SquaredDistanceToFeatures(const std::vector<std::uint8_t>& is_feature, const Index3& dims,
                                              const Vec3& spacing_m) {
  CheckedVoxelCount("SquaredDistanceToFeatures", dims, spacing_m, is_feature.size());
  std::vector<double> out(is_feature.size());
  Transform(is_feature, dims, spacing_m, true, out.data());
  return out;
}

void SignedDistanceFromMaskInto(const std::vector<std::uint8_t>& inside, const Index3& dims, const Vec3& spacing_m,
                                float* out, std::size_t stride) {
  const std::size_t count = CheckedVoxelCount("SignedDistanceFromMask", dims, spacing_m, inside.size());
  if (stride == 0) throw std::invalid_argument("SignedDistanceFromMaskInto: stride must be >= 1");
  const std::size_t inside_count =
      static_cast<std::size_t>(std::count_if(inside.begin(), inside.end(), [](std::uint8_t m) { return m != 0; }));
  if (inside_count == 0) throw std::invalid_argument("SignedDistanceFromMask: mask has no inside voxel");
  if (inside_count == count) throw std::invalid_argument("SignedDistanceFromMask: mask has no outside voxel");

  const double half_h = 0.5 * spacing_m.minCoeff();
  const std::unique_ptr<double[]> d2(new double[count]);  // uninitialised: every entry is written
  Transform(inside, dims, spacing_m, true, d2.get());     // outside voxels: distance to the inside
  for (std::size_t v = 0; v < count; ++v) {
    if (inside[v] == 0) out[v * stride] = static_cast<float>(std::sqrt(d2[v]) - half_h);
  }
  Transform(inside, dims, spacing_m, false, d2.get());  // inside voxels: distance to the outside
  for (std::size_t v = 0; v < count; ++v) {
    if (inside[v] != 0) out[v * stride] = static_cast<float>(half_h - std::sqrt(d2[v]));
  }
}

std::vector<float> SignedDistanceFromMask(const std::vector<std::uint8_t>& inside, const Index3& dims,
                                          const Vec3& spacing_m) {
  CheckedVoxelCount("SignedDistanceFromMask", dims, spacing_m, inside.size());
  std::vector<float> phi(inside.size());
  SignedDistanceFromMaskInto(inside, dims, spacing_m, phi.data(), 1);
  return phi;
}

}  // namespace hapnav::haptics
