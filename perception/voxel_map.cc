#include "perception/voxel_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "haptics/config_check.h"

namespace hapnav::perception {
namespace {

using haptics::Index3;
using haptics::Mat3;

std::string SizeText(const cv::Mat& m) { return std::to_string(m.cols) + "×" + std::to_string(m.rows); }

}  // namespace

void VoxelMapConfig::Validate() const {
  haptics::ConfigCheck("VoxelMapConfig").NonNegative("search_radius_voxel_diagonals", search_radius_voxel_diagonals);
}

const RegionLink& VoxelMap::link(int region_id) const {
  if (region_id < 1 || region_id > static_cast<int>(links.size())) {
    throw std::out_of_range("VoxelMap::link: region id " + std::to_string(region_id) + " outside [1, " +
                            std::to_string(links.size()) + "]");
  }
  return links[static_cast<std::size_t>(region_id - 1)];
}

VoxelMap BuildVoxelMap(const RegionMap& regions, const cv::Mat& depth_m, const PinholeCamera& camera,
                       const haptics::LabelVolume& volume, const haptics::ObjectMap& objects,
                       const VoxelMapConfig& config) {
  config.Validate();
  camera.Validate();
  const cv::Mat& labels = regions.labels;
  if (labels.empty() || labels.type() != CV_32SC1) {
    throw std::invalid_argument("BuildVoxelMap: region labels must be a non-empty CV_32SC1 image");
  }
  if (depth_m.type() != CV_32FC1 || depth_m.size() != labels.size()) {
    throw std::invalid_argument("BuildVoxelMap: depth must be CV_32FC1 of the labels' size " + SizeText(labels) +
                                ", got type " + std::to_string(depth_m.type()) + " size " + SizeText(depth_m));
  }
  if (camera.intrinsics.width != labels.cols || camera.intrinsics.height != labels.rows) {
    throw std::invalid_argument("BuildVoxelMap: camera image size " + std::to_string(camera.intrinsics.width) + "×" +
                                std::to_string(camera.intrinsics.height) + " differs from the labels' " +
                                SizeText(labels));
  }
  for (int l = 0; l < objects.layer_count(); ++l) {
    if (objects.layer_objects(l).size() != volume.voxel_count()) {
      throw std::invalid_argument("BuildVoxelMap: object map layer " + std::to_string(l) + " has " +
                                  std::to_string(objects.layer_objects(l).size()) + " voxels, the volume " +
                                  std::to_string(volume.voxel_count()));
    }
  }
  const int object_count = static_cast<int>(objects.objects.size());
  const int region_count = regions.region_count();

  VoxelMap map;
  map.regions = regions;
  map.object_count = object_count;
  map.links.resize(static_cast<std::size_t>(region_count));
  for (int r = 0; r < region_count; ++r) map.links[static_cast<std::size_t>(r)].region_id = r + 1;

  // Support counts, dense: region × (object 0..M), column 0 = empty space.
  const std::size_t stride = static_cast<std::size_t>(object_count) + 1;
  std::vector<int> counts(static_cast<std::size_t>(region_count) * stride, 0);

  const Eigen::Matrix<double, 3, 4> affine = volume.WorldToIndexAffine();
  const Mat3 A = affine.leftCols<3>();
  const Vec3 b = affine.col(3);
  const Mat3 M = A.inverse();  // index → world, linear part
  const Index3& dims = volume.dims();
  const double radius_m = config.search_radius_voxel_diagonals * volume.spacing().norm();
  const double radius2 = radius_m * radius_m;
  // |Δi_a| = |row a of A · Δp| ≤ |row a of A| · radius.
  Index3 reach;
  for (int a = 0; a < 3; ++a) reach[a] = static_cast<int>(std::ceil(A.row(a).norm() * radius_m));
  const auto linear = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(dims.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(k));
  };
  const auto object_at = [&](std::size_t index) {
    const int id = objects.FirstObjectAt(index);  // overlapping segments: the lowest layer's
    if (id < 0 || id > object_count) {
      throw std::invalid_argument("BuildVoxelMap: object map holds id " + std::to_string(id) + " outside [0, " +
                                  std::to_string(object_count) + "]");
    }
    return id;
  };

  // The object a world point meets, 0 = empty space (see the header).
  const auto meet = [&](const Vec3& p_W) -> int {
    const Vec3 c = A * p_W + b;
    // Far outside the volume (or not finite): nothing within reach, and lround would overflow.
    for (int a = 0; a < 3; ++a) {
      if (!(c[a] > -1.0 - reach[a] && c[a] < dims[a] + reach[a])) return 0;
    }
    const Index3 nearest(static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())),
                         static_cast<int>(std::lround(c.z())));
    if (volume.Contains(nearest)) {
      const int id = object_at(linear(nearest.x(), nearest.y(), nearest.z()));
      if (id != 0) return id;
    }
    Index3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::max(0.0, std::ceil(c[a] - reach[a])));
      hi[a] = static_cast<int>(std::min(dims[a] - 1.0, std::floor(c[a] + reach[a])));
      if (lo[a] > hi[a]) return 0;
    }
    int best = 0;
    double best2 = radius2;
    for (int k = lo.z(); k <= hi.z(); ++k) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        for (int i = lo.x(); i <= hi.x(); ++i) {
          const int id = object_at(linear(i, j, k));
          if (id == 0) continue;
          const double d2 = (M * (Vec3(i, j, k) - c)).squaredNorm();
          if (d2 < best2 || (d2 == best2 && best != 0 && id < best)) {
            best2 = d2;
            best = id;
          }
        }
      }
    }
    return best;
  };

  for (int v = 0; v < labels.rows; ++v) {
    const int* label_row = labels.ptr<int>(v);
    const float* depth_row = depth_m.ptr<float>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const int region = label_row[u];
      if (region == 0) continue;
      if (region < 0 || region > region_count) {
        throw std::invalid_argument("BuildVoxelMap: label " + std::to_string(region) + " at pixel (" +
                                    std::to_string(u) + ", " + std::to_string(v) + ") outside [0, " +
                                    std::to_string(region_count) + "]");
      }
      RegionLink& link = map.links[static_cast<std::size_t>(region - 1)];
      ++link.pixel_count;
      const float z = depth_row[u];
      if (!HasSurface(z)) {
        ++link.no_depth_pixels;
        continue;
      }
      const int id = meet(BackProjectPixel(camera, u, v, z));
      ++counts[static_cast<std::size_t>(region - 1) * stride + static_cast<std::size_t>(id)];
    }
  }

  for (int r = 0; r < region_count; ++r) {
    RegionLink& link = map.links[static_cast<std::size_t>(r)];
    const int* row = counts.data() + static_cast<std::size_t>(r) * stride;
    link.empty_space_pixels = row[0];
    for (int id = 1; id <= object_count; ++id) {
      if (row[id] == 0) continue;
      link.objects.push_back({id, row[id]});
      link.object_pixels += row[id];
    }
    std::stable_sort(link.objects.begin(), link.objects.end(),
                     [](const ObjectSupport& a, const ObjectSupport& b) { return a.pixel_count > b.pixel_count; });
  }
  return map;
}

}  // namespace hapnav::perception
