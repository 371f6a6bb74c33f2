// The slave side of a scripted run allocates nothing per tick once warmed up: ArmTracker::Track
// (IK from the last solution, joint targets), ScenarioWorld::PlaceTissue (pulsation) and
// SlaveWorld::Step (joint control with gravity compensation, the Bullet step, tool and satellite
// placement, the contact monitor), over the whole trajectory of bundled scenarios — contact
// onsets included.
//
// Bullet allocates through btAlignedAlloc (malloc by default), which the replaced operator new
// would not see; it is routed through operator new below, so the count covers Bullet's own
// per-step allocations too. The counter replaces the global operator new/delete, so this builds
// into its own executable (tests/CMakeLists.txt).

#include <gtest/gtest.h>

#include <LinearMath/btAlignedAllocator.h>

#include <cmath>
#include <cstddef>
#include <new>
#include <string>

#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"
#include "sim/scenario/scenario_world.h"
#include "tests/support/allocation_counter.h"

namespace hapnav::sim {
namespace {

void* BulletAlloc(std::size_t size) { return ::operator new(size); }
void BulletFree(void* p) { ::operator delete(p); }
// Before any Bullet object exists (static initialisation of this executable). Memory Bullet took
// earlier from malloc is still freed correctly: the replaced operator delete calls free.
const bool kBulletHooked = (btAlignedAllocSetCustom(&BulletAlloc, &BulletFree), true);

using test::CountAllocations;

// Ticks run before counting: the first solves and steps size the kept buffers.
constexpr long kWarmUpTicks = 20;

struct TickCount {
  long ticks = 0;
  long allocations = 0;
  std::size_t contacts = 0;
};

// The scenario's loop as RunScenario runs it, without the per-tick records and force models.
TickCount CountScenarioTicks(const std::string& name) {
  const Scenario s = LoadScenario(std::string(HAPNAV_SOURCE_DIR) + "/scenarios/" + name);
  auto world = BuildScenarioWorld(s);
  const Vec3& axis = s.trajectory.tool_axis_W;
  ArmTracker arm(*world, TrajectoryTarget(s.trajectory, 0.0), axis, s.trajectory.at);
  // RunScenario's duration: run.duration, or the trajectory's end and 0.1 s more.
  const double duration = s.duration_s > 0 ? s.duration_s : TrajectoryEnd(s.trajectory) + 0.1;
  const long n = std::lround(duration / SlaveWorld::kStepS);
  TickCount out;
  double checksum = 0.0;
  auto tick = [&](long k) {
    const double t = static_cast<double>(k) * SlaveWorld::kStepS;
    checksum += arm.Track(TrajectoryTarget(s.trajectory, t), axis);
    world->PlaceTissue(t);
    world->slave->Step();
  };
  for (long k = 1; k <= kWarmUpTicks; ++k) tick(k);
  {
    CountAllocations counter;
    for (long k = kWarmUpTicks + 1; k <= n; ++k) tick(k);
    out.allocations = counter.count();
  }
  out.ticks = n - kWarmUpTicks;
  out.contacts = world->slave->contacts().size();
  EXPECT_TRUE(std::isfinite(checksum));
  return out;
}

TEST(SlaveTickAllocations, TheCounterSeesAnAllocationAndBulletsToo) {
  // Guards the test itself: without this the zeros below could come from a broken counter or an
  // unhooked Bullet.
  ASSERT_TRUE(kBulletHooked);
  long seen = 0, seen_bullet = 0;
  {
    CountAllocations counter;
    auto* p = new int(7);
    seen = counter.count();
    void* q = btAlignedAlloc(64, 16);
    seen_bullet = counter.count() - seen;
    btAlignedFree(q);
    delete p;
  }
  EXPECT_EQ(seen, 1);
  EXPECT_EQ(seen_bullet, 1);
}

TEST(SlaveTickAllocations, HeadOnApproachWithContactAllocatesNothing) {
  const TickCount c = CountScenarioTicks("facial_nerve_head_on.yaml");
  EXPECT_GT(c.ticks, 1000);
  EXPECT_GE(c.contacts, 1u);  // the contact onset happened inside the counted ticks
  EXPECT_EQ(c.allocations, 0);
}

TEST(SlaveTickAllocations, PulsatingTissueAllocatesNothing) {
  const TickCount c = CountScenarioTicks("pulsating_facial_nerve.yaml");
  EXPECT_GT(c.ticks, 1000);
  EXPECT_EQ(c.allocations, 0);
}

}  // namespace
}  // namespace hapnav::sim
