#include "haptics/culling_clusters.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

void Split(const SatelliteSet& set, std::size_t max_size, std::size_t lo, std::size_t hi, CullingClusters* out) {
  std::vector<std::size_t>& idx = out->order;
  Eigen::AlignedBox3d box;
  for (std::size_t k = lo; k < hi; ++k) box.extend(set.points[idx[k]].p_T);
  if (hi - lo > max_size) {
    int axis = 0;
    box.sizes().maxCoeff(&axis);
    const std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(idx.begin() + static_cast<std::ptrdiff_t>(lo), idx.begin() + static_cast<std::ptrdiff_t>(mid),
                     idx.begin() + static_cast<std::ptrdiff_t>(hi), [&](std::size_t a, std::size_t b) {
                       const double pa = set.points[a].p_T[axis], pb = set.points[b].p_T[axis];
                       return pa < pb || (pa == pb && a < b);
                     });
    Split(set, max_size, lo, mid, out);
    Split(set, max_size, mid, hi, out);
    return;
  }
  Eigen::AlignedBox3d stalks;
  for (std::size_t k = lo; k < hi; ++k) {
    stalks.extend(set.points[idx[k]].p_T);
    stalks.extend(set.points[idx[k]].root_T);
  }
  const Vec3 centre = stalks.center();
  double radius = 0.0;
  for (std::size_t k = lo; k < hi; ++k) {
    const Satellite& s = set.points[idx[k]];
    radius = std::max({radius, (s.p_T - centre).norm(), (s.root_T - centre).norm()});
  }
  out->centres_T.push_back(centre);
  out->radii_m.push_back(radius);
  out->begin.push_back(hi);
}

}  // namespace

CullingClusters CullingClusters::Build(const SatelliteSet& set, std::size_t max_size) {
  if (max_size < 1) throw std::invalid_argument("CullingClusters::Build: max_size must be >= 1");
  CullingClusters out;
  out.order.resize(set.points.size());
  std::iota(out.order.begin(), out.order.end(), std::size_t{0});
  out.begin.push_back(0);
  if (!set.points.empty()) Split(set, max_size, 0, set.points.size(), &out);
  return out;
}

}  // namespace hapnav::haptics
