#include "sim/live/spsc_ring.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hapnav::sim {
namespace {

TEST(SpscRing, AFullRingRefusesAndKeepsOrder) {
  SpscRing<int> ring(3, 0);
  EXPECT_EQ(ring.capacity(), 3u);
  for (int i = 1; i <= 3; ++i) EXPECT_TRUE(ring.TryPush([i](int& slot) { slot = i; }));
  EXPECT_FALSE(ring.TryPush([](int& slot) { slot = 99; }));
  std::vector<int> got;
  while (ring.TryPop([&](const int& v) { got.push_back(v); })) {
  }
  EXPECT_EQ(got, (std::vector<int>{1, 2, 3}));
  EXPECT_THROW(SpscRing<int>(0, 0), std::invalid_argument);
}

TEST(SpscRing, SlotsKeepThePrototypesSizes) {
  SpscRing<std::vector<double>> ring(2, std::vector<double>(5, 0.0));
  ASSERT_TRUE(ring.TryPush([](std::vector<double>& slot) {
    EXPECT_EQ(slot.size(), 5u);
    slot[4] = 2.5;
  }));
  ASSERT_TRUE(ring.TryPop([](const std::vector<double>& slot) { EXPECT_EQ(slot[4], 2.5); }));
}

TEST(SpscRing, TwoThreadsHandOverEveryRecordInOrder) {
  // The producer never waits (as the real-time loop): what it cannot push it counts as dropped.
  // Every record the consumer sees is in increasing order, and seen + dropped = sent.
  constexpr std::int64_t kSent = 200000;
  SpscRing<std::int64_t> ring(64, 0);
  std::atomic<std::int64_t> dropped{0};
  std::thread producer([&] {
    for (std::int64_t i = 1; i <= kSent; ++i) {
      if (!ring.TryPush([i](std::int64_t& slot) { slot = i; })) ++dropped;
    }
  });
  std::int64_t seen = 0, last = 0;
  bool ordered = true;
  const auto pop = [&] {
    return ring.TryPop([&](const std::int64_t& v) {
      ordered = ordered && v > last;
      last = v;
      ++seen;
    });
  };
  while (last < kSent && seen + dropped < kSent) {
    if (!pop()) std::this_thread::yield();
  }
  producer.join();
  while (pop()) {
  }
  EXPECT_TRUE(ordered);
  EXPECT_EQ(seen + dropped, kSent);
  EXPECT_GT(seen, 0);
}

}  // namespace
}  // namespace hapnav::sim
