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

std::size_t CheckedVoxelCount(const char* function, const Index3& dims, const Vec3& spacing_m, std::size_t mask_size) {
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

  // The squared distance along the axis between centres n voxels apart.
  static double Along(int n, double s2) { return s2 * double(n) * double(n); }

  // In place on line[t·stride], t < n: d[p] = min_q s2 (p − q)² + f[q] over the finite f[q];
  // a line without any finite value is left as it is (+∞).
  void Run(double* line, std::size_t stride, int n, double s2) {
    const double inv_s2 = 1.0 / s2;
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

// The 1D lower envelope for the distance to voxel *cubes* rather than centres: the source q of a
// line contributes g(p − q) + f[q] with g(n) = s²((|n| − ½)⁺)², the squared distance along the
// axis from centre p to the cube of centre q. g is strictly convex on the integers, so the
// difference of two sources' terms is monotone in p and each source wins on one interval
// (Meijster, Roerdink & Hesselink 2000); where the interval starts is found by bisection.
struct CubeEnvelope {
  std::vector<int> source, start;
  std::vector<double> f;
  explicit CubeEnvelope(int n) : source(n), start(n), f(n) {}

  static double Along(int n, double s2) {
    const double a = std::abs(n) - 0.5;
    return n == 0 ? 0.0 : s2 * a * a;
  }

  void Run(double* line, std::size_t stride, int n, double s2) {
    for (int q = 0; q < n; ++q) f[q] = line[q * stride];
    auto term = [&](int p, int q) { return Along(p - q, s2) + f[q]; };
    int top = -1;
    for (int q = 0; q < n; ++q) {
      if (f[q] == kInf) continue;
      while (top >= 0 && term(start[top], q) <= term(start[top], source[top])) --top;
      if (top < 0) {
        top = 0, source[0] = q, start[0] = 0;
        continue;
      }
      // First p > start[top] where q is at least as near as source[top] (monotone: bisection).
      int lo = start[top], hi = n;
      while (hi - lo > 1) {
        const int mid = lo + (hi - lo) / 2;
        if (term(mid, q) <= term(mid, source[top])) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      if (hi < n) ++top, source[top] = q, start[top] = hi;
    }
    if (top < 0) return;
    int k = 0;
    for (int p = 0; p < n; ++p) {
      while (k < top && start[k + 1] <= p) ++k;
      line[p * stride] = term(p, source[k]);
    }
  }
};

// The separable transform (out[0, count)): min over the voxels where (mask != 0) == feature_value
// of Σ_a Env::Along(p_a − q_a, s_a²), 0 on those voxels, +∞ where there is none. Pass x is an
// exact 1D scan for the nearest feature on each row (Along grows with |n|); passes y and z take
// Env's lower envelope along the columns.
template <typename Env>
void SeparableTransform(const std::vector<std::uint8_t>& mask, const Index3& dims, const Vec3& spacing_m,
                        bool feature_value, double* out) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t sy = static_cast<std::size_t>(nx), sz = sy * static_cast<std::size_t>(ny);
  const std::size_t count = sz * static_cast<std::size_t>(nz);

  // Pass x: a backward scan records the next feature, a forward scan writes each value once.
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
      o[i] = best < 0 ? kInf : Env::Along(best, hx2);
    }
  }

  // Pass y: each z-plane is a contiguous ny × nx block; its columns have stride nx.
  if (ny > 1) {
    Env env(ny);
    const double s2 = spacing_m.y() * spacing_m.y();
    for (int k = 0; k < nz; ++k) {
      for (int i = 0; i < nx; ++i) env.Run(out + k * sz + i, sy, ny, s2);
    }
  }
  // Pass z: gather the nz × nx slab of each y into a contiguous block (sequential rows), run
  // its columns there, scatter it back.
  if (nz > 1) {
    Env env(nz);
    const double s2 = spacing_m.z() * spacing_m.z();
    std::vector<double> slab(static_cast<std::size_t>(nz) * sy);
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) std::copy_n(out + k * sz + j * sy, sy, slab.data() + k * sy);
      for (int i = 0; i < nx; ++i) env.Run(slab.data() + i, sy, nz, s2);
      for (int k = 0; k < nz; ++k) std::copy_n(slab.data() + k * sy, sy, out + k * sz + j * sy);
    }
  }
}

}  // namespace

std::vector<double> SquaredDistanceToFeatures(const std::vector<std::uint8_t>& is_feature, const Index3& dims,
                                              const Vec3& spacing_m) {
  CheckedVoxelCount("SquaredDistanceToFeatures", dims, spacing_m, is_feature.size());
  std::vector<double> out(is_feature.size());
  SeparableTransform<Envelope>(is_feature, dims, spacing_m, true, out.data());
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

  const std::unique_ptr<double[]> d2(new double[count]);                      // uninitialised: every entry is written
  SeparableTransform<CubeEnvelope>(inside, dims, spacing_m, true, d2.get());  // outside: to inside cubes
  for (std::size_t v = 0; v < count; ++v) {
    if (inside[v] == 0) out[v * stride] = static_cast<float>(std::sqrt(d2[v]));
  }
  SeparableTransform<CubeEnvelope>(inside, dims, spacing_m, false, d2.get());  // inside: to outside cubes
  for (std::size_t v = 0; v < count; ++v) {
    if (inside[v] != 0) out[v * stride] = static_cast<float>(-std::sqrt(d2[v]));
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
