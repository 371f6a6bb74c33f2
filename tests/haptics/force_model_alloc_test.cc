// The haptic path allocates nothing: every force model's update, over analytic and voxel fields,
// and marking or releasing a region, run with the global allocator instrumented.
// The allocation counter replaces the global operator new/delete, so this builds into its own
// executable.

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "haptics/force_model.h"
#include "haptics/region_library.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

using test::CountAllocations;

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

// Every model of `config` on every region: a sweep through approach, contact, thin-structure
// crossing and a fault allocates nothing.
void ExpectUpdatesAllocateNothing(const HapticsConfig& config, const std::string& layout) {
  for (bool voxelised : {false, true}) {
    for (RegionShape shape : {RegionShape::kCylinder, RegionShape::kGap, RegionShape::kCorner}) {
      RegionConfig o;
      o.shape = shape;
      o.voxelised = voxelised;
      const Region region = MakeRegion(o);
      for (ForceModelKind kind : AllForceModels()) {
        ForceModel model = MakeForceModel(kind, config);
        Pose X = Pose::Identity();
        long allocations = 0;
        {
          CountAllocations counter;
          for (int i = 0; i < 2000; ++i) {
            X.translation() = Vec3(0.3 * mm, 0.1 * mm, (4.0 - i * 0.004) * mm);
            const ForceResult r = model.Evaluate(X, *region.field);
            if (!r.force_W.allFinite()) ADD_FAILURE() << "non-finite force";
          }
          X.translation().x() = std::numeric_limits<double>::quiet_NaN();
          (void)model.Evaluate(X, *region.field);
          allocations = counter.count();
        }
        EXPECT_EQ(allocations, 0) << ToString(kind) << " (" << layout << ") on " << ToString(shape)
                                  << (voxelised ? " (voxels)" : "");
      }
    }
  }
}

TEST(HapticPathAllocations, EveryModelUpdateAllocatesNothing) { ExpectUpdatesAllocateNothing({}, "cube26"); }

TEST(HapticPathAllocations, ClusterCulledUpdatesAllocateNothing) {
  HapticsConfig config;  // 386 satellites: culled by clusters (ForceModel::kMinPointsForClusters)
  config.layout.kind = LayoutKind::kFibonacci;
  config.layout.count = 386;
  ExpectUpdatesAllocateNothing(config, "386 Fibonacci satellites");
}

TEST(HapticPathAllocations, MarkAndReleaseAllocateNothing) {
  RegionConfig o;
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
