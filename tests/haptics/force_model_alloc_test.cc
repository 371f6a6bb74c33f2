// The haptic path allocates nothing: every force model's update, over analytic and voxel fields,
// and marking or releasing a region, run with the global allocator instrumented.
// This file replaces the global operator new/delete, so it builds into its own executable.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "haptics/force_model.h"
#include "haptics/region_library.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// These replace the global allocator with malloc/free; GCC cannot tell that the pairing is ours.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

class CountAllocations {
 public:
  CountAllocations() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountAllocations() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

TEST(HapticPathAllocations, TheCounterSeesAnAllocation) {
  // Guards the test itself: without this the zero below could come from a broken counter.
  long seen = 0;
  {
    CountAllocations counter;
    auto* p = new int(7);
    seen = counter.count();
    delete p;
  }
  EXPECT_EQ(seen, 1);
}

TEST(HapticPathAllocations, EveryModelUpdateAllocatesNothing) {
  HapticsConfig config;
  for (bool voxelised : {false, true}) {
    for (RegionShape shape : {RegionShape::kCylinder, RegionShape::kGap, RegionShape::kCorner}) {
      RegionOptions o;
      o.shape = shape;
      o.voxelised = voxelised;
      const Region region = MakeRegion(o);
      for (ForceModelKind kind : AllForceModels()) {
        ForceModel model = MakeForceModel(kind, config);
        Pose X = Pose::Identity();
        long allocations = 0;
        {
          CountAllocations counter;
          // Sweep through the region: approach, contact, thin-structure crossing and faults.
          for (int i = 0; i < 2000; ++i) {
            X.translation() = Vec3(0.3 * mm, 0.1 * mm, (4.0 - i * 0.004) * mm);
            const ForceResult r = model.Evaluate(X, *region.field);
            if (!r.force_W.allFinite()) ADD_FAILURE() << "non-finite force";
          }
          X.translation().x() = std::numeric_limits<double>::quiet_NaN();
          (void)model.Evaluate(X, *region.field);
          allocations = counter.count();
        }
        EXPECT_EQ(allocations, 0) << ToString(kind) << " on " << ToString(shape) << (voxelised ? " (voxels)" : "");
      }
    }
  }
}

TEST(HapticPathAllocations, MarkAndReleaseAllocateNothing) {
  RegionOptions o;
  o.shape = RegionShape::kGap;  // two objects
  const Region region = MakeRegion(o);
  UntouchableField& field = *region.field;
  long allocations = 0;
  {
    CountAllocations counter;
    for (int i = 0; i < 1000; ++i) {
      field.Release(i % 2);
      field.Mark(i % 2);
      field.Toggle(1 - i % 2);
      field.Toggle(1 - i % 2);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(field.marked_count(), 2);
}

}  // namespace
}  // namespace hapnav::haptics
