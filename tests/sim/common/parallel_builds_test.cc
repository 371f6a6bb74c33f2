// BuildInParallel: results in item order whatever the thread count, items taken in order by
// threads that run at once, and the first item's error after the running ones end.
#include "sim/common/parallel_builds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace hapnav::sim {
namespace {

// Uneven work, so that items finish out of order on several threads.
std::string Work(int i) {
  std::this_thread::sleep_for(std::chrono::microseconds(((i * 7919) % 13) * 200));
  return "item " + std::to_string(i);
}

TEST(BuildInParallel, ResultsAreInItemOrderAndItemsStartInOrder) {
  for (const int threads : {1, 2, 3, 8}) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    std::mutex mutex;
    std::vector<int> started;
    const std::vector<std::string> out = BuildInParallel<std::string>(
        20,
        [&](int i) {
          {
            const std::lock_guard<std::mutex> lock(mutex);
            started.push_back(i);
          }
          return Work(i);
        },
        threads);
    ASSERT_EQ(out.size(), 20u);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], Work(i));
    // Each item once; they are taken in index order, so on one thread they start in order.
    std::vector<int> sorted = started;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < 20; ++i) EXPECT_EQ(sorted[static_cast<std::size_t>(i)], i);
    if (threads == 1) {
      EXPECT_EQ(started, sorted);
    }
  }
}

TEST(BuildInParallel, SeveralThreadsWorkAtOnce) {
  // Two items that each wait for the other to start finish only if they run at the same time.
  std::atomic<int> running{0};
  const std::vector<int> out = BuildInParallel<int>(
      2,
      [&](int i) {
        ++running;
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (running.load() < 2 && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
        return running.load() >= 2 ? i : -1;
      },
      2);
  EXPECT_EQ(out, (std::vector<int>{0, 1}));
}

TEST(BuildInParallel, NoItemsGiveNoResultsAndNoCalls) {
  int calls = 0;
  const std::function<int(int)> build = [&](int i) {
    ++calls;
    return i;
  };
  const std::vector<int> out = BuildInParallel<int>(0, build, 4);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(calls, 0);
}

TEST(BuildInParallel, TheLowestFailingItemsErrorIsRethrownAndNoNewItemStartsAfterAFailure) {
  for (const int threads : {1, 2, 4}) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    std::atomic<int> started{0};
    auto build = [&](int i) -> int {
      ++started;
      if (i == 3 || i == 5) throw std::invalid_argument("bad item " + std::to_string(i));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      return i;
    };
    try {
      BuildInParallel<int>(100, build, threads);
      ADD_FAILURE() << "expected a throw";
    } catch (const std::invalid_argument& e) {
      // Item 5 can fail only if it started, which needs item 3 to have been started earlier.
      EXPECT_EQ(std::string(e.what()), "bad item 3");
    }
    // Items start in order; after item 3 fails each other thread finishes at most the item it has.
    EXPECT_LE(started.load(), 4 + threads);
  }
}

TEST(SetupBuildThreads, TheEnvironmentChoosesAWholeNumberInRangeElseTheMachine) {
  const int machine = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  ::setenv("HAPNAV_BUILD_THREADS", "3", 1);
  EXPECT_EQ(SetupBuildThreads(), 3);
  for (const char* bad : {"0", "65", "two", "2x", ""}) {
    ::setenv("HAPNAV_BUILD_THREADS", bad, 1);
    EXPECT_EQ(SetupBuildThreads(), machine) << "'" << bad << "'";
  }
  ::unsetenv("HAPNAV_BUILD_THREADS");
  EXPECT_EQ(SetupBuildThreads(), machine);
}

}  // namespace
}  // namespace hapnav::sim
