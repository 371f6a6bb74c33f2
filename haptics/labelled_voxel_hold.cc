#include "haptics/labelled_voxel_hold.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hapnav::haptics {
namespace {

// The ≤ 64 test points of a cell (see the header) and the cell's 8 samples.
class CellTests {
 public:
  CellTests(const Index3& dims, const Vec3& metric_spacing, double depth_m)
      : stride_{1, static_cast<std::size_t>(dims.x()),
                static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y())} {
    const double e = depth_m / std::sqrt(3.0);  // half-size of the cube inside the ball of radius depth_m
    for (int a = 0; a < 3; ++a) {
      const double ea = e / metric_spacing[a];
      fractions_[a] = {0.0, 0.5 - ea, 0.5 + ea, 1.0};
    }
    for (int p = 0; p < 64; ++p) {
      const int index[3] = {p & 3, (p >> 2) & 3, (p >> 4) & 3};
      octant_[p] = (index[0] >> 1) + 2 * (index[1] >> 1) + 4 * (index[2] >> 1);
      for (int c = 0; c < 8; ++c) {
        double w = 1.0;
        for (int a = 0; a < 3; ++a) w *= (c >> a) & 1 ? fractions_[a][index[a]] : 1.0 - fractions_[a][index[a]];
        weight_[p][c] = w;
      }
    }
  }
  // The samples of the cell with lower corner (i, j, k); false when all 8 are inside or none is
  // (nothing to hold: inside corners all read ≤ −h_min/2, and without one there is no point).
  bool Mixed(const std::vector<std::uint8_t>& inside, int i, int j, int k, std::array<std::size_t, 8>* at) const {
    const std::size_t base = i * stride_[0] + j * stride_[1] + k * stride_[2];
    int inside_corners = 0;
    for (int c = 0; c < 8; ++c) {
      (*at)[c] = base + (c & 1 ? stride_[0] : 0) + (c & 2 ? stride_[1] : 0) + (c & 4 ? stride_[2] : 0);
      inside_corners += inside[(*at)[c]] != 0;
    }
    return inside_corners > 0 && inside_corners < 8;
  }
  // Whether test point p is held (its octant's voxel is inside), and its weights.
  bool Tested(const std::vector<std::uint8_t>& inside, const std::array<std::size_t, 8>& at, int p) const {
    return inside[at[octant_[p]]] != 0;
  }
  const std::array<double, 8>& weights(int p) const { return weight_[p]; }

 private:
  std::size_t stride_[3];
  std::array<std::array<double, 4>, 3> fractions_;
  std::array<int, 64> octant_;
  std::array<std::array<double, 8>, 64> weight_;
};

template <typename Fn>
void ForEachMixedCell(const std::vector<std::uint8_t>& inside, const Index3& dims, const CellTests& tests, Fn fn) {
  std::array<std::size_t, 8> at;
  for (int k = 0; k + 1 < dims.z(); ++k)
    for (int j = 0; j + 1 < dims.y(); ++j)
      for (int i = 0; i + 1 < dims.x(); ++i)
        if (tests.Mixed(inside, i, j, k, &at)) fn(at);
}

// Along every axis in turn: values[v] ← combine(previous, v, next) on that axis; the ends of a
// line stand in for their missing neighbour.
template <typename Combine>
void AlongEachAxis(const Index3& dims, std::vector<float>* values, Combine combine) {
  const std::size_t stride[3] = {1, static_cast<std::size_t>(dims.x()),
                                 static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y())};
  for (int axis = 0; axis < 3; ++axis) {
    const int n = dims[axis], u = (axis + 1) % 3, w = (axis + 2) % 3;
    const std::size_t s = stride[axis];
    for (int b = 0; b < dims[w]; ++b) {
      for (int a = 0; a < dims[u]; ++a) {
        float* line =
            values->data() + static_cast<std::size_t>(a) * stride[u] + static_cast<std::size_t>(b) * stride[w];
        float before = line[0];
        for (int t = 0; t < n; ++t) {
          const float here = line[t * s];
          const float after = t + 1 < n ? line[(t + 1) * s] : here;
          line[t * s] = combine(before, here, after);
          before = here;
        }
      }
    }
  }
}

// Per sample, the offset its cells need, spread and smoothed (≥ what each cell needs at each of
// its corners).
std::vector<float> SmoothOffset(const std::vector<std::uint8_t>& inside, const Index3& dims, const CellTests& tests,
                                double margin_m, const std::vector<float>& phi) {
  std::vector<float> offset(phi.size(), 0.0f);
  ForEachMixedCell(inside, dims, tests, [&](const std::array<std::size_t, 8>& at) {
    double need = 0.0;
    for (int p = 0; p < 64; ++p) {
      if (!tests.Tested(inside, at, p)) continue;
      double reading = 0.0;
      for (int c = 0; c < 8; ++c) reading += tests.weights(p)[c] * phi[at[c]];
      need = std::max(need, reading + margin_m);
    }
    if (need <= 0.0) return;
    // Rounded up, so that the stored offset is never below the one computed.
    const float stored = std::nextafter(static_cast<float>(need), 1.0f);
    for (int c = 0; c < 8; ++c) offset[at[c]] = std::max(offset[at[c]], stored);
  });
  for (int pass = 0; pass < kHoldOffsetPasses; ++pass) {
    AlongEachAxis(dims, &offset, [](float a, float b, float c) { return std::max({a, b, c}); });
  }
  // Each average is nudged up by a relative 1e-6 (float rounding of a 3-term average is ≤ 2 ulp,
  // 2.4e-7), so the offset stays ≥ the maxima it averages.
  for (int pass = 0; pass < kHoldOffsetPasses; ++pass) {
    AlongEachAxis(dims, &offset, [](float a, float b, float c) { return 0.25f * (a + 2.0f * b + c) * 1.000001f; });
  }
  return offset;
}

}  // namespace

double HoldLabelledVoxelsInside(const std::vector<std::uint8_t>& inside, const Index3& dims, const Vec3& metric_spacing,
                                double depth_m, double margin_m, std::vector<float>* phi) {
  const CellTests tests(dims, metric_spacing, depth_m);
  const std::vector<float> offset = SmoothOffset(inside, dims, tests, margin_m, *phi);
  double largest = 0.0;
  for (std::size_t v = 0; v < phi->size(); ++v) {
    (*phi)[v] -= offset[v];
    largest = std::max(largest, static_cast<double>(offset[v]));
  }
  return largest;
}

}  // namespace hapnav::haptics
