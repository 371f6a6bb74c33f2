#pragma once
// A single-producer single-consumer ring of preallocated slots: the lock-free hand-over from the
// real-time thread to the thread that records (docs/device.md "hapnav serve"). The producer fills
// a slot in place and publishes it; the consumer reads it in place and frees it. Neither waits nor
// allocates: a full ring refuses the push (the producer counts a dropped record).

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace hapnav::sim {

template <class T>
class SpscRing {
 public:
  /// `capacity` ≥ 1 slots, each a copy of `prototype` (so slots holding vectors keep their sizes
  /// and copies into them do not allocate).
  SpscRing(std::size_t capacity, const T& prototype) : slots_(capacity + 1, prototype) {
    if (capacity == 0) throw std::invalid_argument("SpscRing: capacity must be >= 1");
  }

  /// Producer: fill(slot) on a free slot and publish it; false (fill not called) when full.
  template <class Fill>
  bool TryPush(Fill&& fill) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = Next(head);
    if (next == tail_.load(std::memory_order_acquire)) return false;
    fill(slots_[head]);
    head_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer: consume(slot) on the oldest published slot and free it; false when empty.
  template <class Consume>
  bool TryPop(Consume&& consume) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    consume(static_cast<const T&>(slots_[tail]));
    tail_.store(Next(tail), std::memory_order_release);
    return true;
  }

  std::size_t capacity() const noexcept { return slots_.size() - 1; }

 private:
  std::size_t Next(std::size_t i) const noexcept { return i + 1 == slots_.size() ? 0 : i + 1; }

  std::vector<T> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot the producer fills
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot the consumer reads
};

}  // namespace hapnav::sim
