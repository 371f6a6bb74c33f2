#include "sim/live/latest_slot.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <thread>
#include <vector>

namespace hapnav::sim {
namespace {

TEST(LatestSlot, TakesTheNewestPublishedOnceAndNothingBefore) {
  LatestSlot<int> slot(0);
  int seen = -1;
  const auto take = [&](const int& v) { seen = v; };
  EXPECT_FALSE(slot.Take(take));
  slot.Publish([](int& v) { v = 1; });
  slot.Publish([](int& v) { v = 2; });
  slot.Publish([](int& v) { v = 3; });
  ASSERT_TRUE(slot.Take(take));
  EXPECT_EQ(seen, 3);  // the newest; 1 and 2 were replaced, not queued
  EXPECT_FALSE(slot.Take(take));
  slot.Publish([](int& v) { v = 4; });
  ASSERT_TRUE(slot.Take(take));
  EXPECT_EQ(seen, 4);
}

TEST(LatestSlot, BetweenTwoThreadsAValueIsNeverTornNorOlderThanTheLastTaken) {
  // Each value is 64 copies of one counter: a slot the producer wrote while the consumer read it
  // would show two counters.
  using Value = std::array<std::int64_t, 64>;
  Value zero{};
  LatestSlot<Value> slot(zero);
  constexpr std::int64_t kCount = 200000;
  std::thread producer([&] {
    for (std::int64_t i = 1; i <= kCount; ++i) slot.Publish([i](Value& v) { v.fill(i); });
  });
  std::int64_t last = 0, takes = 0;
  bool torn = false, backwards = false;
  while (last < kCount) {
    slot.Take([&](const Value& v) {
      for (std::int64_t x : v) torn = torn || x != v[0];
      backwards = backwards || v[0] <= last;
      last = v[0];
      ++takes;
    });
  }
  producer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, kCount);  // the last published is always taken
  EXPECT_GE(takes, 1);
}

}  // namespace
}  // namespace hapnav::sim
