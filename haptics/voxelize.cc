#include "haptics/voxelize.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"

namespace hapnav::haptics {
namespace {

// Fixed irrational ray offset in index units (deterministic, misses round coordinates).
const double kRayOffsetI = 1e-7 * std::sqrt(2.0);
const double kRayOffsetJ = 1e-7 * std::sqrt(3.0);

struct Point2 {
  double x, y;
};

bool LexLess(const Point2& a, const Point2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// Sign (+1, −1, 0) of the orientation of p against the directed edge a → b. Evaluated on the
// canonical (lexicographically ordered) endpoints so both triangles sharing an edge get exactly
// opposite answers; an exact zero is broken by simulation of simplicity with p perturbed by
// (δ, δ²): s(δ) = s − δ·(b.y − a.y) + δ²·(b.x − a.x). 0 only for an edge that projects to a point.
int EdgeSign(const Point2& a, const Point2& b, double px, double py, double* value) {
  const bool swap = LexLess(b, a);
  const Point2& u = swap ? b : a;
  const Point2& v = swap ? a : b;
  const double dx = v.x - u.x, dy = v.y - u.y;
  const double s = dx * (py - u.y) - dy * (px - u.x);
  int sign;
  if (s != 0.0) {
    sign = s > 0.0 ? 1 : -1;
  } else if (dy != 0.0) {
    sign = dy < 0.0 ? 1 : -1;
  } else {
    sign = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
  }
  *value = swap ? -s : s;
  return swap ? -sign : sign;
}

std::string FormatNumber(double x) {
  std::ostringstream out;
  out.precision(15);
  out << x;
  return out.str();
}

}  // namespace

MeshTopology VoxelizeMeshInto(const TriangleMesh& mesh_W, Label label, LabelVolume* volume) {
  if (volume == nullptr) throw std::invalid_argument("VoxelizeMeshInto: volume is null");
  if (label == 0) throw std::invalid_argument("VoxelizeMeshInto: label must be non-zero (0 is background)");
  ValidateMesh(mesh_W, "VoxelizeMeshInto");
  if (mesh_W.triangles.size() > UINT32_MAX) {
    throw std::invalid_argument("VoxelizeMeshInto: " + std::to_string(mesh_W.triangles.size()) +
                                " triangles, more than the 2^32 - 1 supported");
  }
  const MeshTopology topology = AnalyzeTopology(mesh_W);

  // Vertices in continuous index space, shifted so the ray of column (i, j) is at x = i, y = j.
  const Eigen::Matrix<double, 3, 4> affine = volume->WorldToIndexAffine();
  const std::size_t nv = mesh_W.vertices.size();
  std::vector<Point2> xy(nv);
  std::vector<double> z(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3 q = affine.leftCols<3>() * mesh_W.vertices[v] + affine.col(3);
    xy[v] = Point2{q.x() - kRayOffsetI, q.y() - kRayOffsetJ};
    z[v] = q.z();
  }

  const Index3 dims = volume->dims();
  const std::size_t nx = static_cast<std::size_t>(dims.x());
  const std::size_t ny = static_cast<std::size_t>(dims.y());
  const std::size_t columns = nx * ny;

  // Column range [i0, i1] × [j0, j1] of a triangle's footprint, clipped to the volume; false if empty.
  const auto footprint = [&](const Eigen::Vector3i& t, std::size_t r[4]) {
    const Point2 &a = xy[static_cast<std::size_t>(t[0])], &b = xy[static_cast<std::size_t>(t[1])],
                 &c = xy[static_cast<std::size_t>(t[2])];
    const double i0 = std::max(std::ceil(std::min({a.x, b.x, c.x})), 0.0);
    const double i1 = std::min(std::floor(std::max({a.x, b.x, c.x})), static_cast<double>(nx - 1));
    const double j0 = std::max(std::ceil(std::min({a.y, b.y, c.y})), 0.0);
    const double j1 = std::min(std::floor(std::max({a.y, b.y, c.y})), static_cast<double>(ny - 1));
    if (i0 > i1 || j0 > j1) return false;
    r[0] = static_cast<std::size_t>(i0);
    r[1] = static_cast<std::size_t>(i1);
    r[2] = static_cast<std::size_t>(j0);
    r[3] = static_cast<std::size_t>(j1);
    return true;
  };

  // Bin triangles by column (compressed rows: counting pass, prefix sum, filling pass).
  std::vector<std::size_t> start(columns + 1, 0);
  std::size_t r[4];
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    if (!footprint(t, r)) continue;
    for (std::size_t j = r[2]; j <= r[3]; ++j) {
      for (std::size_t i = r[0]; i <= r[1]; ++i) ++start[i + nx * j + 1];
    }
  }
  for (std::size_t c = 0; c < columns; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> binned(start[columns]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t ti = 0; ti < mesh_W.triangles.size(); ++ti) {
      if (!footprint(mesh_W.triangles[ti], r)) continue;
      for (std::size_t j = r[2]; j <= r[3]; ++j) {
        for (std::size_t i = r[0]; i <= r[1]; ++i) binned[fill[i + nx * j]++] = static_cast<std::uint32_t>(ti);
      }
    }
  }

  const double k_last = static_cast<double>(dims.z() - 1);
  std::vector<Label>& labels = volume->mutable_labels();
  std::vector<double> crossings;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t column = i + nx * j;
      if (start[column] == start[column + 1]) continue;
      const double px = static_cast<double>(i), py = static_cast<double>(j);
      crossings.clear();
      for (std::size_t b = start[column]; b < start[column + 1]; ++b) {
        const Eigen::Vector3i& t = mesh_W.triangles[binned[b]];
        const std::size_t v0 = static_cast<std::size_t>(t[0]), v1 = static_cast<std::size_t>(t[1]),
                          v2 = static_cast<std::size_t>(t[2]);
        // w_k: edge function of the edge opposite vertex k (twice a signed sub-area).
        double w0, w1, w2;
        const int s0 = EdgeSign(xy[v1], xy[v2], px, py, &w0);
        const int s1 = EdgeSign(xy[v2], xy[v0], px, py, &w1);
        const int s2 = EdgeSign(xy[v0], xy[v1], px, py, &w2);
        if (s0 == 0 || s0 != s1 || s1 != s2) continue;
        const double sum = w0 + w1 + w2;
        const double z_lo = std::min({z[v0], z[v1], z[v2]}), z_hi = std::max({z[v0], z[v1], z[v2]});
        const double zc = sum != 0.0 ? (w0 * z[v0] + w1 * z[v1] + w2 * z[v2]) / sum : (z[v0] + z[v1] + z[v2]) / 3.0;
        crossings.push_back(std::clamp(zc, z_lo, z_hi));
      }
      std::sort(crossings.begin(), crossings.end());
      // Centres k strictly inside (c[2m], c[2m+1]); an unpaired last crossing is ignored.
      for (std::size_t m = 0; m + 1 < crossings.size(); m += 2) {
        const double k0 = std::max(std::floor(crossings[m]) + 1.0, 0.0);
        const double k1 = std::min(std::ceil(crossings[m + 1]) - 1.0, k_last);
        for (double k = k0; k <= k1; k += 1.0) labels[column + columns * static_cast<std::size_t>(k)] = label;
      }
    }
  }
  return topology;
}

Vec3 VoxelizeLatticeDims(const Box3& bounds, double voxel_size_m, double padding_m) {
  // n centres at spacing h span (n − 1)·h ≥ the padded extent; centre them on the bounds.
  const Vec3 extent = bounds.hi - bounds.lo + Vec3::Constant(2.0 * padding_m);
  return ((extent / voxel_size_m).array().ceil() + 1.0).matrix();
}

void VoxelizeConfig::Validate() const {
  constexpr ConfigCheck Require("VoxelizeConfig");
  Require.Positive("voxel_size_m", voxel_size_m);
  Require.NonNegative("padding_m", padding_m);
  Require(label != 0, "label", "non-zero (0 is background)", label);
}

VoxelizeResult VoxelizeMesh(const TriangleMesh& mesh_W, const VoxelizeConfig& options) {
  options.Validate();
  if (mesh_W.triangles.empty()) throw std::invalid_argument("VoxelizeMesh: the mesh has no triangles");
  const Box3 bounds = MeshBounds(mesh_W);  // validates the mesh too

  const double h = options.voxel_size_m;
  const Vec3 n = VoxelizeLatticeDims(bounds, h, options.padding_m);
  const double total = n.x() * n.y() * n.z();
  if (!(total <= kMaxVoxelizeVoxels)) {
    throw std::invalid_argument("VoxelizeMesh: the volume would be " + FormatNumber(n.x()) + " x " +
                                FormatNumber(n.y()) + " x " + FormatNumber(n.z()) + " = " + FormatNumber(total) +
                                " voxels, more than 512^3 = 134217728 (voxel_size_m " + FormatNumber(h) +
                                ", padding_m " + FormatNumber(options.padding_m) + ")");
  }
  const Index3 dims = n.cast<int>();
  const Vec3 origin = 0.5 * (bounds.lo + bounds.hi) - 0.5 * h * (n - Vec3::Ones());
  VoxelizeResult result{LabelVolume(dims, origin, Vec3::Constant(h)), MeshTopology{}};
  result.topology = VoxelizeMeshInto(mesh_W, options.label, &result.volume);
  return result;
}

}  // namespace hapnav::haptics
