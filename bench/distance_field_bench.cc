// Distance fields: build time, query time, and the cost of marking a region (docs/design.md §9).

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/connected_objects.h"
#include "haptics/untouchable_field.h"
#include "haptics/voxel_distance_field.h"
#include "sim/common/parallel_builds.h"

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

// Purpose: docs/design.md §9 "a 512³ clinical label volume's fields ≤ 100 MB" and issue 15's
// field builds on both cores: a 512³ lattice of 0.45 mm voxels (a 230 mm head) holding a dozen
// objects of clinical size — two cerebellar hemispheres (ellipsoids 30 × 25 × 25 mm), the
// brainstem (12 × 12 × 25 mm), a tumour (r 15 mm), two small masses (r 5 mm), four nerves
// (r 1–1.5 mm, 30 mm long) and two vessels (r 2.5 mm, 60 mm), one label each — whose objects'
// fields are built as `hapnav run` builds the untouchable fields (padding 3 mm, one smoothing
// pass, FromObject on sim::BuildInParallel), on state.range(0) threads. Wall time (the volume and
// its objects are made once, outside the timing). Counters: the objects, the fields' bytes, and
// the dense 16-byte sample boxes they replace.
void BM_ClinicalVolumeFields(benchmark::State& state) {
  constexpr int n = 512;
  constexpr double h = 0.45e-3;
  LabelVolume volume(Index3(n, n, n), Vec3::Zero(), Vec3::Constant(h));
  const Vec3 c = Vec3::Constant(0.5 * n * h);
  struct Shape {
    Vec3 centre, radii;  // an ellipsoid, or a tube along x (radii.x = half length)
    bool tube;
  };
  const Shape shapes[] = {
      {c + Vec3(-35e-3, 30e-3, 0), Vec3(30e-3, 25e-3, 25e-3), false},
      {c + Vec3(35e-3, 30e-3, 0), Vec3(30e-3, 25e-3, 25e-3), false},
      {c + Vec3(0, 0, 0), Vec3(12e-3, 12e-3, 25e-3), false},
      {c + Vec3(30e-3, -20e-3, 10e-3), Vec3(15e-3, 15e-3, 15e-3), false},
      {c + Vec3(-30e-3, -30e-3, 20e-3), Vec3(5e-3, 5e-3, 5e-3), false},
      {c + Vec3(-10e-3, -40e-3, -30e-3), Vec3(5e-3, 5e-3, 5e-3), false},
      {c + Vec3(-25e-3, -5e-3, 5e-3), Vec3(15e-3, 1.5e-3, 1.5e-3), true},
      {c + Vec3(-25e-3, -5e-3, -5e-3), Vec3(15e-3, 1.2e-3, 1.2e-3), true},
      {c + Vec3(25e-3, -5e-3, 5e-3), Vec3(15e-3, 1.0e-3, 1.0e-3), true},
      {c + Vec3(25e-3, -5e-3, -8e-3), Vec3(15e-3, 1.0e-3, 1.0e-3), true},
      {c + Vec3(0, 20e-3, -40e-3), Vec3(30e-3, 2.5e-3, 2.5e-3), true},
      {c + Vec3(0, -20e-3, -40e-3), Vec3(30e-3, 2.5e-3, 2.5e-3), true},
  };
  Label label = 0;
  for (const Shape& shape : shapes) {
    ++label;
    const Index3 lo = volume.WorldToIndex(shape.centre - shape.radii).array().floor().cast<int>().max(0);
    const Index3 hi = volume.WorldToIndex(shape.centre + shape.radii).array().ceil().cast<int>().min(n - 1);
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) {
          const Vec3 d = (volume.IndexToWorld(Vec3(i, j, k)) - shape.centre).cwiseQuotient(shape.radii);
          const bool inside =
              shape.tube ? std::abs(d.x()) <= 1.0 && d.y() * d.y() + d.z() * d.z() <= 1.0 : d.squaredNorm() <= 1.0;
          if (inside) volume.set(Index3(i, j, k), label);
        }
  }
  const ObjectMap objects = FindObjects(volume);
  VoxelFieldConfig options;
  options.padding_m = 3e-3;
  options.smoothing_passes = 1;
  const int threads = static_cast<int>(state.range(0));
  const int count = static_cast<int>(objects.objects.size());
  double bytes = 0.0, dense = 0.0, band = 0.0;
  for (auto _ : state) {
    const std::vector<VoxelDistanceField> fields = sim::BuildInParallel<VoxelDistanceField>(
        count, [&](int i) { return VoxelDistanceField::FromObject(volume, objects, i + 1, options); }, threads);
    bytes = dense = band = 0.0;
    for (const VoxelDistanceField& field : fields) {
      bytes += static_cast<double>(field.memory_bytes());
      band += static_cast<double>(field.band_sample_count());
      dense += 16.0 * static_cast<double>(field.sample_dims().prod());
    }
  }
  state.counters["objects"] = count;
  state.counters["fields_MB"] = bytes / 1e6;
  state.counters["dense_16B_boxes_MB"] = dense / 1e6;
  state.counters["bytes_per_band_sample"] = bytes / band;
}
BENCHMARK(BM_ClinicalVolumeFields)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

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
