// Force update cost per model and satellite count (for the surface models, points of the shell) (docs/design.md §9:
// max_normal at 26 satellites ≤ 1 µs; ≤ 10 ns per point at 10 000 points), over the voxelised 1 mm nerve (or its
// exact field), in contact and on the approach. Args: model, N, voxelised, contact; items/s counts satellites.

#include <benchmark/benchmark.h>

#include <cmath>

#include "bench/tool_sway.h"
#include "haptics/force_model.h"
#include "haptics/region_library.h"

namespace hapnav::haptics {
namespace {

const Region& Nerve(bool voxelised) {
  static const Region voxel = [] {
    RegionConfig o;
    o.shape = RegionShape::kCylinder;
    return MakeRegion(o);
  }();
  static const Region exact = [] {
    RegionConfig o;
    o.shape = RegionShape::kCylinder;
    o.voxelised = false;
    return MakeRegion(o);
  }();
  return voxelised ? voxel : exact;
}

void BM_ForceUpdate(benchmark::State& state) {
  const auto kind = static_cast<ForceModelKind>(state.range(0));
  const int count = static_cast<int>(state.range(1));
  const bool voxelised = state.range(2) != 0;
  HapticsConfig config;
  if (count != 26) {
    config.layout.kind = LayoutKind::kFibonacci;
    config.layout.count = count;
  }
  // The surface models' point shell: the spacing that puts `count` points on the tool.
  config.pointshell_spacing_m = std::sqrt(AuraProfile(config.tool, 0.0).area() / count) * (1.0 + 1e-12);
  ForceModel model = MakeForceModel(kind, config);
  const Region& nerve = Nerve(voxelised);
  Pose X = Pose::Identity();
  // Contact: the tip 0.5 mm above the nerve, aura 1.5 mm into it. Approach: the tip 3 mm above,
  // the aura 1 mm short of the nerve (what most ticks of a run look like).
  const bool contact = state.range(3) != 0;
  X.translation() = Vec3(0.1e-3, 0.05e-3, contact ? 0.5e-3 : 3e-3);
  ForceResult last;
  const double z0 = X.translation().z();
  long k = 0;
  for (auto _ : state) {
    X.translation().z() = z0 + bench::ToolSway(k++);
    last = model.Evaluate(X, *nerve.field);
    benchmark::DoNotOptimize(last);
  }
  state.counters["contacts"] = last.contacts;
  state.counters["field_queries"] = last.field_queries;
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(model.satellites().points.size()));
  state.SetLabel(std::string(ToString(kind)) + (voxelised ? " voxel" : " analytic") +
                 (contact ? " contact" : " approach"));
}

void Args(benchmark::internal::Benchmark* b) {
  for (ForceModelKind kind : AllForceModels()) {
    for (int n : {26, 386, 10000}) {
      if (kind == ForceModelKind::kTipProbe && n != 26) continue;  // always one point
      b->Args({static_cast<int>(kind), n, 1, 1});
    }
  }
  b->Args({static_cast<int>(ForceModelKind::kMaxNormal), 26, 0, 1});
  b->Args({static_cast<int>(ForceModelKind::kMaxNormal), 26, 1, 0});
  b->Args({static_cast<int>(ForceModelKind::kMaxNormal), 10000, 1, 0});
}

BENCHMARK(BM_ForceUpdate)->Apply(Args)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace hapnav::haptics
