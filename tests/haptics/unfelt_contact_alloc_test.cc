// The unfelt-contact tally allocates nothing per tick (docs/design.md §10): what the study's closed loop
// adds to its 1 kHz path (sim/study/closed_loop.cc) — the tool-surface depth on the untouchable field
// and UnfeltContactCount::Add under every model's rule, with linear, saturating and table
// mappings — over an approach into a voxel nerve, contact and unfelt ticks included, and a
// non-finite pose. The allocation counter replaces the global operator new/delete, so this builds
// into its own executable (tests/CMakeLists.txt).

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/region_library.h"
#include "haptics/tool_surface_distance.h"
#include "haptics/unfelt_contact.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

using test::CountAllocations;

TEST(UnfeltContactAllocations, TheCounterSeesAnAllocation) {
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

TEST(UnfeltContactAllocations, DepthAndTallyAllocateNothing) {
  RegionConfig o;
  o.shape = RegionShape::kCylinder;
  o.voxelised = true;
  const Region region = MakeRegion(o);
  for (const MappingFunction& mapping : {MappingFunction(), MappingFunction::SaturatingLinear(350.0, 0.5),
                                         MappingFunction::Table({{1 * mm, 0.2}, {3 * mm, 1.5}, {6 * mm, 2.0}})}) {
    HapticsConfig config;
    config.mapping = mapping;
    const ToolSurfaceDistance surface(config.tool);
    // Every model's rule; a force of zero, half and the full owed force in turn, so the sweep has
    // felt and unfelt ticks.
    std::vector<UnfeltContactRule> rules;
    for (ForceModelKind kind : AllForceModels()) rules.push_back(UnfeltContactRule::For(MakeForceModel(kind, config)));
    std::vector<UnfeltContactCount> counts(rules.size());
    long allocations = 0;
    {
      CountAllocations counter;
      Pose X = Pose::Identity();
      for (int i = 0; i < 2000; ++i) {
        X.translation() = Vec3(0.3 * mm, 0.1 * mm, (4.0 - i * 0.004) * mm);
        const double depth = surface.Depth(X, *region.field);
        for (std::size_t m = 0; m < rules.size(); ++m) {
          counts[m].Add(rules[m], i * 1e-3, depth, 0.5 * (i % 3) * rules[m].OwedForce_N(depth));
        }
      }
      X.translation().x() = std::numeric_limits<double>::quiet_NaN();
      const double depth = surface.Depth(X, *region.field);
      for (std::size_t m = 0; m < rules.size(); ++m) counts[m].Add(rules[m], 2.0, depth, 0.0);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << mapping.Describe();
    // The sweep went into the nerve (the tip ends 4 mm below where it started) and had unfelt
    // ticks: a third of the contact ticks had zero force.
    for (const UnfeltContactCount& c : counts) {
      EXPECT_GT(c.contact_ticks, 0) << mapping.Describe();
      EXPECT_GT(c.unfelt_ticks, 0) << mapping.Describe();
      EXPECT_LT(c.unfelt_ticks, c.contact_ticks) << mapping.Describe();
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics
