// Distance fields: build time, query time, and the cost of marking a region (docs/design.md §9).

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/untouchable_field.h"
#include "haptics/voxel_distance_field.h"

namespace hapnav::haptics {
namespace {

constexpr double kSpacing = 0.5e-3;

struct SphereVolume {
  LabelVolume volume;
  std::vector<std::uint8_t> mask;
  Vec3 centre;
  double radius;
};

// A ball of radius 0.45 n voxels centred in an n³ grid of 0.5 mm voxels (≈ 38 % of the grid
// inside, its bounding box 90 % of each axis).
SphereVolume MakeSphere(int n) {
  SphereVolume s{LabelVolume(Index3(n, n, n), Vec3::Zero(), Vec3::Constant(kSpacing)),
                 {},
                 Vec3::Constant(0.5 * (n - 1) * kSpacing + 0.1e-3),
                 0.45 * n * kSpacing};
  s.mask.resize(s.volume.voxel_count());
  std::size_t v = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++v) s.mask[v] = (s.volume.IndexToWorld(Vec3(i, j, k)) - s.centre).norm() <= s.radius;
  return s;
}

// Purpose: the build of one object's field (mask → sample box, two exact EDTs, interleaving
// φ and its gradient) against docs/design.md §9 "distance field build ≥ 2× faster than ITK's
// SignedMaurerDistanceMapImageFilter". Items = grid voxels; counters give the sample box.
void BM_BuildVoxelField(benchmark::State& state) {
  const SphereVolume s = MakeSphere(static_cast<int>(state.range(0)));
  std::size_t samples = 0, bytes = 0;
  for (auto _ : state) {
    const VoxelDistanceField field = VoxelDistanceField::FromMask(s.volume, s.mask);
    samples = static_cast<std::size_t>(field.sample_dims().prod());
    bytes = field.memory_bytes();
    benchmark::DoNotOptimize(field.sample_dims());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.volume.voxel_count()));
  state.counters["sample_voxels"] = static_cast<double>(samples);
  state.counters["field_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_BuildVoxelField)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

const VoxelDistanceField& Field128(Vec3* centre, double* radius) {
  static const SphereVolume s = MakeSphere(128);
  static const VoxelDistanceField field = VoxelDistanceField::FromMask(s.volume, s.mask);
  *centre = s.centre;
  *radius = s.radius;
  return field;
}

// Purpose: one query (trilinear φ + blended normal) at random points within ±2 voxels of the
// surface, the satellites' working zone; one query per iteration, so Time is ns per query.
void BM_EvaluateNearSurface(benchmark::State& state) {
  Vec3 c;
  double r;
  const VoxelDistanceField& field = Field128(&c, &r);
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> band(-2 * kSpacing, 2 * kSpacing);
  std::vector<Vec3> points(4096);
  for (Vec3& p : points) p = c + (r + band(rng)) * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.Evaluate(points[i]));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EvaluateNearSurface);

// Purpose: the lower-bound path outside the sample box (distance to the object's box), taken
// by every satellite far from an object; ns per query.
void BM_EvaluateOutsideSampleBox(benchmark::State& state) {
  Vec3 c;
  double r;
  const VoxelDistanceField& field = Field128(&c, &r);
  std::mt19937 rng(2);
  std::normal_distribution<double> gauss;
  std::vector<Vec3> points(4096);
  for (Vec3& p : points) p = c + 3 * r * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.Evaluate(points[i]));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EvaluateOutsideSampleBox);

// Purpose: docs/design.md §9 "mark/release a region ≤ 1 ms from click to the new force field": one
// Mark plus one Release of an UntouchableField with 32 objects (16 already marked), per
// iteration. Expected: nanoseconds, since both are O(1) array updates.
void BM_MarkRelease32(benchmark::State& state) {
  UntouchableField field;
  for (int i = 0; i < 32; ++i) field.AddObject(std::make_shared<SphereField>(Vec3(0.01 * i, 0, 0), 2e-3), "object");
  for (int i = 0; i < 32; i += 2) field.Mark(i);
  int i = 1;
  for (auto _ : state) {
    field.Mark(i);
    field.Release(i);
    benchmark::DoNotOptimize(field.marked_count());
    i = (i + 2) & 31;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MarkRelease32);

}  // namespace
}  // namespace hapnav::haptics
