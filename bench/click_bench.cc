// Click → toggled untouchable field on a 640×480 view (docs/design.md §9: ≤ 1 ms). The view is synthetic
// so the benchmark needs no GPU context: a tissue plane at z = 0.1 m split into two labelled
// regions (left, right half), each backed by its own voxel slab of a label volume; the map is built
// once, and each iteration clicks the left region, toggling its object in an UntouchableField.
// Prints the median click time over 9 repetitions (the BM_ClickToggle_median row, ns per click).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>

#include "haptics/analytic_fields.h"
#include "haptics/connected_objects.h"
#include "haptics/label_volume.h"
#include "haptics/untouchable_field.h"
#include "perception/click_marker.h"
#include "perception/pinhole_camera.h"
#include "perception/region_map.h"
#include "perception/voxel_map.h"

namespace hapnav::perception {
namespace {

constexpr double kDepth_m = 0.1;
constexpr double kVoxel_m = 0.5e-3;

struct Setup {
  PinholeCamera camera;
  cv::Mat colour, depth;
  RegionMap regions;
  std::unique_ptr<haptics::LabelVolume> volume;
  haptics::ObjectMap objects;
  VoxelMap map;
  haptics::UntouchableField field;
  std::unordered_map<int, int> index_of_object;
};

std::unique_ptr<Setup> MakeSetup() {
  auto s = std::make_unique<Setup>();
  s->camera.intrinsics = {640, 480, 600.0, 600.0, 319.5, 239.5};
  s->colour = cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 120, 110));
  s->depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(kDepth_m));
  s->regions.labels = cv::Mat(480, 640, CV_32SC1, cv::Scalar(1));
  s->regions.labels(cv::Rect(320, 0, 320, 480)).setTo(2);
  s->regions.regions = ComputeRegionStats(s->regions.labels, s->colour, s->depth);

  // The plane's footprint at z = 0.1 m: ±0.0534 m × ±0.0400 m; slabs 2 mm thick behind it.
  const double half_x = 0.055, half_y = 0.041;
  const haptics::Index3 dims(static_cast<int>(2 * half_x / kVoxel_m) + 1, static_cast<int>(2 * half_y / kVoxel_m) + 1,
                             6);
  s->volume = std::make_unique<haptics::LabelVolume>(dims, Vec3(-half_x, -half_y, kDepth_m - kVoxel_m),
                                                     Vec3::Constant(kVoxel_m));
  for (int k = 1; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) s->volume->set({i, j, k}, i < dims.x() / 2 ? 1 : 2);
    }
  }
  s->objects = haptics::FindObjects(*s->volume);
  s->map = BuildVoxelMap(s->regions, s->depth, s->camera, *s->volume, s->objects);
  for (const haptics::VolumeObject& o : s->objects.objects) {
    s->index_of_object[o.id] = s->field.AddObject(
        std::make_shared<haptics::SphereField>(Vec3(o.label == 1 ? -0.02 : 0.02, 0.0, kDepth_m + 0.01), 0.01), "slab");
  }
  return s;
}

void BM_ClickToggle(benchmark::State& state) {
  auto s = MakeSetup();
  ClickMarker marker(s->map, s->field, s->index_of_object);
  int changed = 0;
  for (auto _ : state) {
    const ClickResult r = marker.Click(160, 240);
    changed += r.changed() ? 1 : 0;
    benchmark::DoNotOptimize(r.field_index);
  }
  if (changed != static_cast<int>(state.iterations())) state.SkipWithError("a click changed nothing");
}
BENCHMARK(BM_ClickToggle)->Repetitions(9)->ReportAggregatesOnly(true)->DisplayAggregatesOnly(true);

// The map build (not a target; context for the click figure).
void BM_BuildVoxelMap(benchmark::State& state) {
  auto s = MakeSetup();
  for (auto _ : state) {
    VoxelMap map = BuildVoxelMap(s->regions, s->depth, s->camera, *s->volume, s->objects);
    benchmark::DoNotOptimize(map.links.data());
  }
}
BENCHMARK(BM_BuildVoxelMap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hapnav::perception
