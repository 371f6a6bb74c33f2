#pragma once
// Setup work that splits into independent items — the distance fields of a volume's objects —
// run on the machine's cores. Each item's result depends only on its own inputs, so the results
// (kept in item order) are the same bytes whatever the number of threads or the order they
// finish in.
#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

namespace hapnav::sim {

/// Threads for setup builds: HAPNAV_BUILD_THREADS when set to a whole number in 1..64, else the
/// machine's hardware threads (at least 1).
int SetupBuildThreads();

/// build(i) for every i in [0, count), on up to `threads` threads (the calling thread waits),
/// the results in index order. Items start in index order. When builds throw, no new item is
/// started and, once the running ones end, the exception of the lowest index is rethrown.
/// `build` must be safe to call from several threads at once on different items (it may report
/// its step: ReportSetupStep is).
template <typename T>
std::vector<T> BuildInParallel(int count, const std::function<T(int)>& build, int threads) {
  std::vector<std::optional<T>> results(static_cast<std::size_t>(std::max(count, 0)));
  std::vector<std::exception_ptr> errors(results.size());
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  auto worker = [&] {
    while (!failed) {
      const int i = next++;
      if (i >= count) break;
      try {
        results[static_cast<std::size_t>(i)].emplace(build(i));
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        failed = true;
      }
    }
  };
  const int workers = std::clamp(threads, 1, std::max(count, 1));
  if (workers == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < workers; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  std::vector<T> out;
  out.reserve(results.size());
  for (std::optional<T>& r : results) out.push_back(std::move(*r));
  return out;
}

}  // namespace hapnav::sim
