// hapnav's exact EDT vs ITK's SignedMaurerDistanceMapImageFilter on the same sphere mask, one
// thread each (docs/design.md §9: "distance field build ≥ 2× faster than ITK's Maurer filter, same
// result within 1e-4 voxel").
//
// Like with like: on OUTSIDE voxels ITK's |value| (UseImageSpacing on, SquaredDistance off) is
// the distance to the nearest object voxel centre, i.e. sqrt(SquaredDistanceToFeatures(inside)).
// That equality is checked once per size (counter `max_diff_voxel`, must be ≤ 1e-4). The ratio
// is median(BM_ItkSignedMaurer) / median(BM_HapnavSquaredEdt) (and / BM_HapnavSignedField, which
// runs two EDTs: inside and outside, the full signed field).
// Needs hapnav_sim's link (ITK) — see bench/CMakeLists.txt.

// ITK 5.2 bundles an Eigen 3.3 under the system Eigen's include guards: use the system one.
#define ITK_USE_SYSTEM_EIGEN
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "haptics/distance_transform.h"
#include "itkImage.h"
#include "itkMultiThreaderBase.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

namespace hapnav::haptics {
namespace {

constexpr double kSpacingMm = 0.5;
using MaskImage = itk::Image<std::uint8_t, 3>;
using DistImage = itk::Image<float, 3>;
using Maurer = itk::SignedMaurerDistanceMapImageFilter<MaskImage, DistImage>;

struct Case {
  Index3 dims;
  std::vector<std::uint8_t> mask;  // x-fastest, 1 inside a ball of radius 0.45 n voxels
  MaskImage::Pointer image;        // the same mask for ITK, spacing in mm
  double max_diff_voxel = -1;
};

Case& GetCase(int n) {
  static std::map<int, Case> cases;
  auto [it, fresh] = cases.try_emplace(n);
  Case& c = it->second;
  if (!fresh) return c;
  c.dims = Index3(n, n, n);
  c.mask.resize(static_cast<std::size_t>(n) * n * n);
  const double centre = 0.5 * (n - 1) + 0.2, radius = 0.45 * n;
  std::size_t v = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++v) c.mask[v] = Vec3(i - centre, j - centre, k - centre).norm() <= radius ? 1 : 0;
  c.image = MaskImage::New();
  MaskImage::RegionType region;
  const auto un = static_cast<itk::SizeValueType>(n);
  region.SetSize({{un, un, un}});
  c.image->SetRegions(region);
  c.image->Allocate();
  std::copy(c.mask.begin(), c.mask.end(), c.image->GetBufferPointer());
  MaskImage::SpacingType spacing;
  spacing.Fill(kSpacingMm);
  c.image->SetSpacing(spacing);
  return c;
}

Maurer::Pointer MakeMaurer(const Case& c) {
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);  // also for the internal filters
  auto filter = Maurer::New();
  filter->SetInput(c.image);
  filter->SetUseImageSpacing(true);
  filter->SetSquaredDistance(false);
  filter->SetInsideIsPositive(false);
  filter->SetBackgroundValue(0);
  filter->SetNumberOfWorkUnits(1);
  return filter;
}

// max over outside voxels |ITK − sqrt(EDT(inside))| in voxels, computed once per size.
double Agreement(Case& c) {
  if (c.max_diff_voxel >= 0) return c.max_diff_voxel;
  auto filter = MakeMaurer(c);
  filter->Update();
  const float* itk = filter->GetOutput()->GetBufferPointer();
  const std::vector<double> d2 = SquaredDistanceToFeatures(c.mask, c.dims, Vec3::Constant(kSpacingMm * 1e-3));
  double worst = 0;
  for (std::size_t v = 0; v < c.mask.size(); ++v) {
    if (!c.mask[v]) worst = std::max(worst, std::abs(itk[v] - std::sqrt(d2[v]) * 1e3) / kSpacingMm);
  }
  return c.max_diff_voxel = worst;
}

void SetCounters(benchmark::State& state, Case& c) {
  state.counters["max_diff_voxel"] = Agreement(c);
  state.counters["voxels"] = static_cast<double>(c.mask.size());
}

// Purpose: hapnav's exact EDT of the inside mask, the like-for-like of ITK's Maurer map.
void BM_HapnavSquaredEdt(benchmark::State& state) {
  Case& c = GetCase(static_cast<int>(state.range(0)));
  const Vec3 spacing = Vec3::Constant(kSpacingMm * 1e-3);
  for (auto _ : state) benchmark::DoNotOptimize(SquaredDistanceToFeatures(c.mask, c.dims, spacing).data());
  SetCounters(state, c);
}

// Purpose: the full signed field (two EDTs, inside and outside, plus the sign and half-voxel shift).
void BM_HapnavSignedField(benchmark::State& state) {
  Case& c = GetCase(static_cast<int>(state.range(0)));
  const Vec3 spacing = Vec3::Constant(kSpacingMm * 1e-3);
  for (auto _ : state) benchmark::DoNotOptimize(SignedDistanceFromMask(c.mask, c.dims, spacing).data());
  SetCounters(state, c);
}

// Purpose: the reference, ITK's SignedMaurerDistanceMapImageFilter, one work unit, one thread.
void BM_ItkSignedMaurer(benchmark::State& state) {
  Case& c = GetCase(static_cast<int>(state.range(0)));
  auto filter = MakeMaurer(c);
  for (auto _ : state) {
    filter->Modified();
    filter->Update();
    benchmark::DoNotOptimize(filter->GetOutput()->GetBufferPointer());
  }
  SetCounters(state, c);
}

#define HAPNAV_EDT_BENCH(fn) \
  BENCHMARK(fn)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true)
HAPNAV_EDT_BENCH(BM_HapnavSquaredEdt);
HAPNAV_EDT_BENCH(BM_HapnavSignedField);
HAPNAV_EDT_BENCH(BM_ItkSignedMaurer);

}  // namespace
}  // namespace hapnav::haptics
